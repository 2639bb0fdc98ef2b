#pragma once
// The circuit (IV-B) as a scenario of the stepping kernel (sim/run.hpp): N robots circulate a
// closed one-lane loop until every robot has completed its laps. It places the robots, writes
// and opens their SUMO files, follows each robot along the loop (circuit::LoopTracker) and
// senses gaps and leaders on it (circuit::Ring).

#include <nlohmann/json.hpp>

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "circuit/loop_tracker.hpp"
#include "circuit/ring.hpp"
#include "config/experiment.hpp"
#include "config/law_context.hpp"
#include "sim/law_groups.hpp"
#include "sim/scenario.hpp"

namespace jamlab::sim {

constexpr double kOscillationStep = 0.05;     // of robot.speed_limit
constexpr double kOscillationWarning = 0.05;  // of robot-steps

struct CircuitResults {
  // s, when the last robot completed its laps (a failed run: when it failed); none for a
  // run its duration cut short of its laps
  std::optional<double> circulating_time;
  double cut_at = 0.0;            // s, the duration that cut the run short of its laps (else 0)
  double mean_velocity = 0.0;     // m/s, all robots' distance / (robots × simulated time)
  double stopped_fraction = 0.0;  // of robot-steps driven below damper.stopped_speed
  long long stop_events = 0;      // a robot coming to a stop
  long long collisions = 0;       // as SUMO reports them, summed over steps
  long long teleports = 0;
  long long steps = 0;
  int min_laps = 0;
  int max_laps = 0;
  // Robot-steps in a step-to-step oscillation: the speed changed by at least
  // kOscillationStep of robot.speed_limit and went back to within a tenth of that change
  // the next step (v, v + d, v, ...), a sign that Δt is too coarse for the law's gains.
  long long oscillating_robot_steps = 0;
  double oscillating_fraction = 0.0;  // of robot-steps
  // Per [[fleet]] group, in declaration order (empty without fleets).
  struct Group {
    std::string name;
    int vehicles = 0;
    double mean_velocity = 0.0;     // m/s, its vehicles' distance / (vehicles × circulating time)
    double stopped_fraction = 0.0;  // of its vehicle-steps
    long long stop_events = 0;
    int min_laps = 0;
    int max_laps = 0;
  };
  std::vector<Group> groups;

  // What a reader of the results must know: a step-to-step oscillation in more than
  // kOscillationWarning of robot-steps.
  std::vector<std::string> warnings(double step_length) const;

  nlohmann::ordered_json toJson() const;
};

class CircuitScenario final : public Scenario {
 public:
  explicit CircuitScenario(const config::Experiment& experiment);

  Eigen::Index vehicles() const override { return experiment_.robots; }
  void open(const std::filesystem::path& directory, const sumo::LiveView& live_view, bool take_control) override;
  sumo::Session& session() override { return *session_; }
  const sumo::Session& session() const { return *session_; }
  void sense(const StepContext& step) override;
  void observe(StepContext& step) override;
  Whereabouts whereabouts(std::size_t vehicle) const override;
  bool finished(const StepContext& step) const override;
  std::string shortOfGoal() const override;
  Progress progress(const StepContext& step) const override;
  void finish(const StepContext& step) override;
  nlohmann::ordered_json results(const StepContext& step) const override { return circuitResults(step).toJson(); }
  std::vector<std::string> warnings(const StepContext& step) const override;
  std::optional<double> loopPerimeter() const override { return experiment_.loop.perimeter; }

  CircuitResults circuitResults(const StepContext& step) const;
  const circuit::Ring& ring() const { return *ring_; }

 private:
  void checkLoopMatchesNet(const std::vector<double>& intended_positions);
  void insertNext(double time);
  void failIfNeverEntering(Eigen::Index waiting, double time) const;
  void extendRoutes();

  const config::Experiment& experiment_;
  // The experiment's car parameters and robot length as its law reads distances: the insert
  // placement measures the room at the insert point so.
  config::LawContext law_context_;
  VehicleTypes types_;
  std::unique_ptr<sumo::Session> session_;
  std::optional<circuit::LoopTracker> loop_;
  std::vector<double> lane_positions_;  // m, as last read
  std::vector<double> speeds_;          // m/s, as last read
  Eigen::ArrayXd positions_;
  std::optional<circuit::Ring> ring_;

  long long stopped_robot_steps_ = 0;
  long long stop_events_ = 0;
  Eigen::ArrayXd sensed_speed_;  // m/s, each robot's speed at the sense before
  Eigen::ArrayXd speed_change_;  // m/s, each robot's change of speed over the last step
  long long oscillating_robot_steps_ = 0;
  std::vector<long long> stopped_steps_of_;  // per vehicle
  std::vector<long long> stop_events_of_;    // per vehicle
  // The insert placement: per robot, the lap count at which its route is next checked, and
  // its route's length in edges as last handed to SUMO.
  std::vector<int> next_route_check_;
  std::vector<int> route_length_;
};

}  // namespace jamlab::sim
