#pragma once
// The one thin layer over SUMO. Everything jamlab asks of the simulator goes through here:
// start, step, read each robot's raw state, command speeds, count collisions and
// teleports, close. Any error SUMO raises comes out as a jamlab::SimulationError.
//
// Two libraries answer the same calls: libsumo runs SUMO inside jamlab (the default, and
// the fast one); libtraci talks to a sumo-gui it starts, for watching a run live. Debian's
// libtraci header is libsumo's with the namespace renamed by a macro, so session.cpp is
// compiled once per library and each copy implements this interface.
//
// Robots are addressed by index into the vehicle ids given at start; their ids are kept
// as strings once, so no id is built per step. Every libsumo call looks its vehicle up by
// id, so the per-step calls are kept to the fewest the control needs: two reads (motion)
// and one speed command, skipped when the speed is unchanged.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "common/errors.hpp"

namespace jamlab::sumo {

// SUMO refused the scenario while loading it: why, in one line, and the file at fault if
// SUMO named one. For some errors (a malformed net) SUMO prints its reasons on stderr
// itself, whatever --log says, and the reason is only "Process Error".
class LoadError : public SimulationError {
 public:
  LoadError(const std::string& reason, std::filesystem::path file)
      : SimulationError(reason), file_(std::move(file)) {}
  const std::filesystem::path& file() const { return file_; }  // empty if SUMO named none

 private:
  std::filesystem::path file_;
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

// Watching a run in sumo-gui instead of running SUMO in-process. The simulation is the
// same; only the library and the process SUMO runs in differ.
struct LiveView {
  bool enabled = false;
  int delay = 20;                       // ms sumo-gui waits after each step, so that a jam can be watched forming
  std::filesystem::path view_settings;  // sumo-gui's --gui-settings-file; empty: its defaults
};

struct SessionOptions {
  std::filesystem::path configuration;  // the .sumocfg
  std::filesystem::path log;            // SUMO's messages go here, not to the terminal
  std::vector<std::string> vehicles;    // robot ids; the first `departing` depart at the first step
  std::vector<std::string> edges;       // edges whose names a reading resolves to indices
  bool take_control = true;             // false: SUMO's own model drives (no speed mode 0)
  LiveView live_view;
  std::size_t departing = static_cast<std::size_t>(-1);  // the rest enter later through insert(); default all
};

class Session {
 public:
  virtual ~Session() = default;

  virtual double time() const = 0;  // s, SUMO's clock
  virtual std::size_t robots() const = 0;
  virtual double edgeLength(int edge) const = 0;  // m, length of the edge's first lane

  // All the control needs each step, two look-ups a robot: lane positions [m from the start
  // of the edge to the front bumper; negative off the road] and speeds [m/s].
  virtual void readMotion(std::vector<double>& lane_positions, std::vector<double>& speeds) const = 0;
  virtual RobotPlace place(std::size_t robot) const = 0;
  virtual RobotDetail detail(std::size_t robot) const = 0;
  // Speeds to hold during the next step, one per robot [m/s]; NaN hands the robot back to
  // SUMO's own model (setSpeed -1). SUMO holds a commanded speed until told otherwise, so
  // only changed speeds are sent.
  virtual void command(const double* speeds) = 0;
  // Hands one robot's speed to the client as take_control does for all (speed mode 0), for
  // a vehicle SUMO drove until now (a [[fleet]] group switching to a jamlab law).
  virtual void takeControl(std::size_t robot) = 0;
  virtual void step() = 0;

  // Since the last step. Collisions in-process; in a live view the robots in one (see
  // session.cpp): zero in both exactly when there is none.
  virtual int collisions() const = 0;
  virtual int teleports() const = 0;

  // SUMO's own odometer for a robot [m], to check ours against.
  virtual double odometer(std::size_t robot) const = 0;

  // Routes and stops, for scenarios whose robots stop at stations. Robots taken out with
  // remove() are skipped by readMotion(), readRouteStates() and command() from then on.
  virtual void readRouteStates(std::vector<RouteState>& states) const = 0;
  virtual StoppingPlace stoppingPlace(const std::string& id) const = 0;
  virtual double laneLength(const std::string& edge) const = 0;  // m, of the edge's first lane
  virtual void setRoute(std::size_t robot, const std::vector<std::string>& edges) = 0;
  virtual std::vector<std::string> route(std::size_t robot) const = 0;  // as SUMO holds it, driven edges included
  virtual int routeIndex(std::size_t robot) const = 0;
  // Adds a stop at a stopping place, held `duration` s once reached.
  virtual void addStop(std::size_t robot, const std::string& stopping_place, double duration) = 0;
  virtual void resume(std::size_t robot) = 0;  // ends the stop the robot stands at
  virtual void remove(std::size_t robot) = 0;
  // Puts a robot that has not entered yet (beyond `departing`) on the road at once, at rest,
  // `lane_position` [m] along `edge` (an index into the edges given at start) on route
  // `route` with vehicle type `type`, bypassing SUMO's insertion checks (the caller has
  // checked the room), and, with take_control, hands its speed over (speed mode 0).
  virtual void insert(std::size_t robot, const std::string& route, const std::string& type, int edge,
                      double lane_position) = 0;
  // The robot is on the road: it has entered and has not been removed.
  virtual bool active(std::size_t robot) const = 0;

  virtual void close() = 0;
};

// Loads the scenario (LoadError if SUMO refuses it), runs the first step so every robot
// is inserted at rest, and, with take_control, hands their speed to the client: speed
// mode 0 turns off all of SUMO's own checks (safe speed, acceleration and deceleration
// bounds), so the commanded speed is the speed driven and safety is the control law's
// alone (modes 1 and 2). In-process through libsumo, or in sumo-gui through libtraci when
// live_view is enabled.
std::unique_ptr<Session> openSession(const SessionOptions& options);

// Throws InputError naming the reason if a live view cannot be opened here: no display,
// or no sumo-gui.
void checkLiveViewPossible();

// SUMO's version, as the linked libsumo reports it.
std::string version();

}  // namespace jamlab::sumo
