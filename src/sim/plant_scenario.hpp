#pragma once
// The manufacturing-transportation plant (IV-A, IV-C) as a scenario of the stepping kernel
// (sim/run.hpp): robots queue at the initial station, take tasks, visit their stations in
// order on the main lane (bypassing sides without stations on the passing lane), discharge
// and come back, until every product is discharged. SUMO holds each robot at its stops
// (busStops with the dwell as duration); the law drives everywhere else, braking to stop on
// each station. After each step the stop events (arrivals, departures, assignments) that the
// new state brings are handled.

#include <nlohmann/json.hpp>

#include <deque>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "config/experiment.hpp"
#include "plant/layout.hpp"
#include "plant/tasks.hpp"
#include "sim/scenario.hpp"

namespace jamlab::sim {

struct StationStatistics {
  int visits = 0;
  double busy_time = 0.0;      // s a robot stood at the station
  double queueing_time = 0.0;  // s robots stood still elsewhere while it was their next stop
};

struct PlantResults {
  double operation_time = 0.0;    // s, when the last product was discharged
  double mean_velocity = 0.0;     // m/s, distance driven / time spent in the plant, all robots
  double products_per_hour = 0.0;
  int products = 0;
  long long stop_events = 0;             // a robot coming to a standstill, anywhere
  long long congestion_stop_events = 0;  // ... not at one of its stops
  long long collisions = 0;
  long long teleports = 0;
  long long steps = 0;
  std::map<std::string, StationStatistics> stations;
  // Per [[fleet]] group, in declaration order (empty without fleets).
  struct Group {
    std::string name;
    int vehicles = 0;
    double mean_velocity = 0.0;  // m/s, its robots' distance / their time in the plant
    int products = 0;            // discharged by its robots
    long long stop_events = 0;
    long long congestion_stop_events = 0;
  };
  std::vector<Group> groups;

  nlohmann::ordered_json toJson() const;
};

class PlantScenario final : public Scenario {
 public:
  explicit PlantScenario(const config::Experiment& experiment);

  Eigen::Index vehicles() const override { return experiment_.robots; }
  void open(const std::filesystem::path& directory, const sumo::LiveView& live_view, bool take_control) override;
  sumo::Session& session() override { return *session_; }
  void sense(const StepContext& step) override;
  void afterStep(const StepContext& step) override;
  void observe(StepContext& step) override;
  bool heldOnPurpose(std::size_t vehicle) const override { return !robots_[vehicle].standing_at.empty(); }
  Whereabouts whereabouts(std::size_t vehicle) const override;
  bool finished(const StepContext& step) const override;
  std::string shortOfGoal() const override;
  Progress progress(const StepContext& step) const override;
  void finish(const StepContext& step) override;
  nlohmann::ordered_json results(const StepContext& step) const override { return plantResults(step).toJson(); }

  PlantResults plantResults(const StepContext& step) const;
  int productsDone() const { return products_done_; }  // discharged so far

 private:
  struct Place {
    int edge = -1;        // index into plantEdges()
    double target = 0.0;  // m from the edge start: the front of a robot standing centred on it
  };
  struct PlannedStop {
    std::string place;
    double duration = 0.0;  // s; the initial station's dwell is ended by us instead
  };
  struct Robot {
    std::vector<int> route;            // plant edge indices, as handed to SUMO
    std::vector<double> route_offset;  // m from the route's start to each edge's start
    std::deque<PlannedStop> plan;      // stops after the next one
    std::string next_place;            // the stop SUMO holds next; empty if none
    int next_route_index = -1;
    std::string standing_at;           // the stop it stands at; empty while driving
    double arrived_at = 0.0;
    double resume_at = 0.0;            // end of the initial dwell
    int task = -1;  // id of the task it carries; -1 none
    int products = 0;
    bool was_standing = false;  // stood still last step (for stop events)
    long long stop_events = 0;  // its share of the totals, for its [[fleet]] group's results
    long long congestion_stop_events = 0;
    long long steps_present = 0;  // steps it spent in the plant
  };

  void startRobots();
  void setRoute(std::size_t robot, const std::vector<std::string>& edges);
  void adoptRoute(std::size_t robot);  // our copy of the route SUMO holds
  void setNextStop(std::size_t robot);
  void readState();
  void arrive(std::size_t robot, double time);
  void depart(std::size_t robot, double time);

  int currentEdge(std::size_t robot) const;
  double positionOnRoute(std::size_t robot) const;
  double distanceToNextStop(std::size_t robot) const;
  // The nearest robot ahead within `range` along the robot's route, including robots on
  // other lanes that will merge into it, projected by their distance to the merge.
  void senseLeader(std::size_t robot, double range, int& leader, double& gap) const;

  const config::Experiment& experiment_;
  std::unique_ptr<sumo::Session> session_;
  std::map<std::string, Place> places_;
  std::vector<double> edge_length_;  // m, per plant edge
  std::vector<Robot> robots_;
  std::vector<double> lane_positions_;  // m from the start of the current edge
  std::vector<double> speeds_;          // m/s
  std::vector<sumo::RouteState> route_states_;
  std::filesystem::path directory_;
  plant::TaskPool pool_;
  struct TaskRecord {
    plant::Task task;
    std::size_t robot = 0;
    double assigned_at = 0.0;    // s
    double discharged_at = -1.0; // s; negative until discharged
  };
  std::vector<TaskRecord> task_records_;  // by task id

  int products_done_ = 0;
  double operation_time_ = 0.0;
  double robot_time_ = 0.0;  // s summed over robots present
  PlantResults totals_;
};

}  // namespace jamlab::sim
