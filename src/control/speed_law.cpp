#include "control/speed_law.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "common/errors.hpp"
#include "common/format_time.hpp"

namespace jamlab::control {

void decideWith(SpeedLaw& law, const Observations& observations, Decisions& decisions,
                std::span<const Eigen::Index> robots) {
  const Eigen::Index vehicles = observations.speed.size();
  decisions.resize(vehicles);
  decisions.command.setConstant(std::numeric_limits<double>::quiet_NaN());
  decisions.mode.setZero();
  decisions.damper.setConstant(-1);
  decisions.stickiness.setZero();
  law.decide(observations, decisions);
  if (decisions.command.size() != vehicles) {
    throw SimulationError("law " + law.name() + " resized its decisions to " +
                             std::to_string(decisions.command.size()) + " vehicles, it drives " +
                             std::to_string(vehicles));
  }
  for (Eigen::Index k = 0; k < vehicles; ++k) {
    const double command = decisions.command[k];
    if (!std::isfinite(command) || command < 0.0) {
      const Eigen::Index robot = robots.empty() ? k : robots[static_cast<std::size_t>(k)];
      throw SimulationError("law " + law.name() + " commanded " + formatNumber(command) + " m/s to robot " +
                            std::to_string(robot) + (robot != k ? " (its vehicle " + std::to_string(k) + ")" : "") +
                            " at t = " + formatNumber(observations.time) + " s (a command must be a finite speed >= 0)");
    }
  }
}

}  // namespace jamlab::control
