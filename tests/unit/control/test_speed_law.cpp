// The law interface: what a law is handed, what it must give back, and that the built-in
// laws behind it decide exactly as ControlLaw does.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "common/errors.hpp"
#include "control/speed_law.hpp"

namespace jamlab::control {
namespace {

// A law whose decision is the lambda it is built with.
class LambdaLaw final : public SpeedLaw {
 public:
  explicit LambdaLaw(std::function<void(const Observations&, Decisions&)> decide) : decide_(std::move(decide)) {}
  void decide(const Observations& o, Decisions& d) override { decide_(o, d); }
  std::string name() const override { return "lambda"; }

 private:
  std::function<void(const Observations&, Decisions&)> decide_;
};

Observations twoVehicles() {
  Observations o;
  o.resize(2);
  o.time = 12.0;
  o.step_length = 0.5;
  o.speed << 1.0, 2.0;
  o.gap << 4.0, kNoLeader;
  o.leader_speed << 2.0, 0.0;
  o.destination.setConstant(kNoDestination);
  o.leader << 1, -1;
  return o;
}

TEST(SpeedLaw, DecisionsArriveSizedAndShowingNothing) {
  Decisions d;
  LambdaLaw law([](const Observations& o, Decisions& out) {
    EXPECT_EQ(out.command.size(), 2);
    EXPECT_TRUE(std::isnan(out.command[0]));
    EXPECT_EQ(out.mode[1], 0);
    EXPECT_EQ(out.damper[0], -1);
    EXPECT_EQ(out.stickiness[1], 0.0);
    EXPECT_EQ(o.leader[0], 1);
    out.command = o.speed + o.step_length;  // 1.5, 2.5
  });
  decideWith(law, twoVehicles(), d);
  EXPECT_DOUBLE_EQ(d.command[0], 1.5);
  EXPECT_DOUBLE_EQ(d.command[1], 2.5);
  EXPECT_EQ(d.mode[0], 0);
}

TEST(SpeedLaw, ACommandLeftUnsetIsAnErrorNamingTheLawAndVehicle) {
  Decisions d;
  LambdaLaw law([](const Observations&, Decisions& out) { out.command[0] = 1.0; });
  try {
    decideWith(law, twoVehicles(), d);
    FAIL() << "expected a SimulationError";
  } catch (const SimulationError& error) {
    EXPECT_NE(std::string(error.what()).find("law lambda commanded nan m/s to robot 1 at t = 12"),
              std::string::npos)
        << error.what();
  }
}

TEST(SpeedLaw, ANegativeCommandIsAnError) {
  Decisions d;
  LambdaLaw law([](const Observations&, Decisions& out) { out.command << 1.0, -0.5; });
  EXPECT_THROW(decideWith(law, twoVehicles(), d), SimulationError);
}

TEST(SpeedLaw, BuiltinLawDecidesAsControlLaw) {
  const ControlLaw direct(Law::acc2, ControlParameters{}, 0.5, 0.5);  // 0.5 m robots, Δt = 0.5 s
  BuiltinLaw wrapped(direct);
  EXPECT_EQ(wrapped.name(), "acc2");
  Observations o = twoVehicles();
  o.speed[0] = 1.5;  // faster than its 1 m/s leader 12 m ahead: ACC (II)'s moving damper, eq. (2)
  o.gap[0] = 12.0;
  o.leader_speed[0] = 1.0;
  Decisions expected;
  direct.decide(o, expected);
  Decisions d;
  decideWith(wrapped, o, d);
  for (Eigen::Index k = 0; k < 2; ++k) {
    EXPECT_EQ(d.command[k], expected.command[k]);
    EXPECT_EQ(d.mode[k], expected.mode[k]);
    EXPECT_EQ(d.damper[k], expected.damper[k]);
    EXPECT_EQ(d.stickiness[k], expected.stickiness[k]);
  }
  EXPECT_EQ(d.damper[0], static_cast<int>(Damper::moving));
  EXPECT_EQ(d.damper[1], static_cast<int>(Damper::none));
}

}  // namespace
}  // namespace jamlab::control
