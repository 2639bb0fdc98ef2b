#pragma once
// The one narrow interface every law implements: jamlab's built-in laws, a user's plugin and
// a user's Python class alike. Per step the run hands a law the observations of the vehicles
// it drives and takes back their commanded speeds; the run loop never knows which law it drives.

#include <memory>
#include <span>
#include <string>

#include "control/control_law.hpp"

namespace jamlab::control {

class SpeedLaw {
 public:
  virtual ~SpeedLaw() = default;

  // Decides every vehicle of `observations` (entry k of every array is vehicle k of the
  // vehicles this law drives). `decisions` arrives sized to them with command NaN, mode 0,
  // damper -1 and stickiness 0 (the trajectory shows no mode, damper or D); a law must set
  // every command [m/s] and may set the other three to show what it did.
  virtual void decide(const Observations& observations, Decisions& decisions) = 0;

  // How the experiment names the law: "acc1", "plugin:<file>", "python:<file>:<class>".
  virtual std::string name() const = 0;
};

// One of the paper's three controls behind the interface.
class BuiltinLaw final : public SpeedLaw {
 public:
  explicit BuiltinLaw(ControlLaw law) : law_(std::move(law)) {}

  void decide(const Observations& observations, Decisions& decisions) override { law_.decide(observations, decisions); }
  std::string name() const override { return std::string(lawName(law_.law())); }
  const ControlLaw& law() const { return law_; }

 private:
  ControlLaw law_;
};

// Prepares `decisions` as SpeedLaw::decide promises, lets `law` decide, and checks that every
// command is a finite speed of at least 0; throws SimulationError naming the law, the
// robot (as the trajectory numbers it: `robots[k]` for the law's vehicle k, or k itself
// when `robots` is empty, the law driving every robot) and the value otherwise.
void decideWith(SpeedLaw& law, const Observations& observations, Decisions& decisions,
                std::span<const Eigen::Index> robots = {});

}  // namespace jamlab::control
