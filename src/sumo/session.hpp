#pragma once
// The one thin layer over SUMO. Everything jamlab asks of the simulator goes through here:
// start, step, read each robot's raw state, command speeds, count collisions and
// teleports, close. Any error SUMO raises comes out as a jamlab::SimulationError.
//
// Robots are addressed by index into the vehicle ids given at start; their ids are kept
// as strings once, so no id is built per step. Every libsumo call looks its vehicle up by
// id, so the per-step calls are kept to the fewest the control needs: two reads (motion)
// and one speed command, skipped when the speed is unchanged.

#include <filesystem>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/errors.hpp"

namespace jamlab::sumo {

// SUMO refused the scenario while loading it, most likely a malformed network. SUMO
// prints its reasons on stderr itself (whatever --log says); its exception only says
// "Process Error".
class LoadError : public SimulationError {
 public:
  using SimulationError::SimulationError;
};

// Where a robot is on the net, as SUMO says (two look-ups and a string): for checks.
struct RobotPlace {
  int edge = -1;               // index into the edges given at start; -1 off them
  double lane_position = 0.0;  // m from the start of the edge to the front bumper
};

// What only a trajectory row needs (two look-ups).
struct RobotDetail {
  double acceleration = 0.0;  // m/s², over the last step
  double x = 0.0;             // m, network coordinates of the front bumper
  double y = 0.0;
};

// Where a robot is along its route and whether it stands at a stop.
struct RouteState {
  int route_index = 0;    // index of the current edge in the robot's route
  bool stopped = false;   // SUMO holds it at a stop
  double odometer = 0.0;  // m driven since insertion (SUMO's getDistance)
};

// A SUMO stopping place (busStop): its edge and extent [m from the edge start].
struct StoppingPlace {
  std::string edge;
  double start = 0.0;
  double end = 0.0;
};

struct SessionOptions {
  std::filesystem::path configuration;  // the .sumocfg
  std::filesystem::path log;            // SUMO's messages go here, not to the terminal
  std::vector<std::string> vehicles;    // robot ids, all departing at the first step
  std::vector<std::string> edges;       // edges whose names a reading resolves to indices
  bool take_control = true;             // false: SUMO's own model drives (no speed mode 0)
};

class Session {
 public:
  // Loads the scenario (LoadError if SUMO refuses it), runs the first step so every robot
  // is inserted at rest, and hands
  // their speed to the client: speed mode 0 turns off all of SUMO's own checks (safe
  // speed, acceleration and deceleration bounds), so the commanded speed is the speed
  // driven and safety is the control law's alone (modes 1 and 2).
  explicit Session(const SessionOptions& options);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  static std::string version();

  double time() const;  // s, SUMO's clock
  std::size_t robots() const { return vehicles_.size(); }
  double edgeLength(int edge) const;  // m, length of the edge's first lane

  // All the control needs each step, two look-ups a robot: lane positions [m from the start
  // of the edge to the front bumper; negative off the road] and speeds [m/s].
  void readMotion(std::vector<double>& lane_positions, std::vector<double>& speeds) const;
  RobotPlace place(std::size_t robot) const;
  RobotDetail detail(std::size_t robot) const;
  // Speeds to hold during the next step, one per robot [m/s]. SUMO holds a commanded speed
  // until told otherwise, so only changed speeds are sent.
  void command(const double* speeds);
  void step();

  // Since the last step.
  int collisions() const;
  int teleports() const;

  // SUMO's own odometer for a robot [m], to check ours against.
  double odometer(std::size_t robot) const;

  // Routes and stops, for scenarios whose robots stop at stations. Robots taken out with
  // remove() are skipped by read(), readRouteStates() and command() from then on.
  void readRouteStates(std::vector<RouteState>& states) const;
  StoppingPlace stoppingPlace(const std::string& id) const;
  double laneLength(const std::string& edge) const;  // m, of the edge's first lane
  void setRoute(std::size_t robot, const std::vector<std::string>& edges);
  std::vector<std::string> route(std::size_t robot) const;  // as SUMO holds it, driven edges included
  int routeIndex(std::size_t robot) const;
  // Adds a stop at a stopping place, held `duration` s once reached.
  void addStop(std::size_t robot, const std::string& stopping_place, double duration);
  void resume(std::size_t robot);  // ends the stop the robot stands at
  void remove(std::size_t robot);
  bool active(std::size_t robot) const { return active_[robot]; }

  void close();

 private:
  void closeQuietly() noexcept;

  std::vector<std::string> vehicles_;
  std::vector<bool> active_;
  std::vector<std::string> edges_;
  std::unordered_map<std::string, int> edge_index_;
  std::vector<double> commanded_;  // m/s, last speed sent per robot; NaN before the first
  bool open_ = false;
};

}  // namespace jamlab::sumo
