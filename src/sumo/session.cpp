// One implementation of sumo::Session, compiled once per SUMO library: as is for libsumo
// (in-process), with JAMLAB_SUMO_VIA_TRACI for libtraci (sumo-gui over a socket). The two
// copies differ only in how SUMO is started and closed and in how collisions are counted.
#include "sumo/session.hpp"

#include <fmt/format.h>

#ifdef JAMLAB_SUMO_VIA_TRACI
#include <libsumo/libtraci.h>
#else
#include <libsumo/libsumo.h>
#endif

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <limits>
#include <unordered_map>
#include <utility>

#include "common/errors.hpp"
#include "sumo/libraries.hpp"

#ifdef JAMLAB_SUMO_VIA_TRACI
#include "sumo/gui_process.hpp"
#endif

#ifndef JAMLAB_SUMO_HOME
#error "JAMLAB_SUMO_HOME must name SUMO's data directory"
#endif

#ifdef JAMLAB_SUMO_VIA_TRACI
namespace api = libtraci;
#define JAMLAB_SUMO_LIBRARY over_traci
#else
namespace api = libsumo;
#define JAMLAB_SUMO_LIBRARY in_process
#endif

namespace jamlab::sumo::JAMLAB_SUMO_LIBRARY {
namespace {

// Runs a call into SUMO and turns whatever it throws into a SimulationError.
template <class Call>
auto guarded(std::string_view what, Call&& call) {
  try {
    return std::forward<Call>(call)();
  } catch (const std::exception& error) {
    throw SimulationError(fmt::format("SUMO failed to {}: {}", what, error.what()));
  }
}

// SUMO's warnings would go to the terminal whatever --log says; what they report that
// matters (collisions, teleports) is counted through the API instead. The network is
// checked against its schema (netconvert declares it; SUMO has it locally) because SUMO
// 1.15 crashes on some malformed networks it would otherwise half-load; so are routes that
// declare theirs (the circuit's, when its vType carries free sumo.parameters attributes,
// so that a misspelt one is an error rather than ignored).
std::vector<std::string> sumoArguments(const SessionOptions& options) {
  return {"-c", options.configuration.string(), "--log", options.log.string(), "--no-step-log", "true",
          "--duration-log.disable", "true", "--no-warnings", "true", "--xml-validation.net", "auto",
          "--xml-validation.routes", "auto"};
}

class LibrarySession final : public Session {
 public:
  explicit LibrarySession(const SessionOptions& options);
  ~LibrarySession() override;
  LibrarySession(const LibrarySession&) = delete;
  LibrarySession& operator=(const LibrarySession&) = delete;

  double time() const override;
  std::size_t robots() const override { return vehicles_.size(); }
  double edgeLength(int edge) const override;
  void readMotion(std::vector<double>& lane_positions, std::vector<double>& speeds) const override;
  RobotPlace place(std::size_t robot) const override;
  RobotDetail detail(std::size_t robot) const override;
  void command(const double* speeds) override;
  void takeControl(std::size_t robot) override;
  void step() override;
  int collisions() const override;
  int teleports() const override;
  double odometer(std::size_t robot) const override;
  void readRouteStates(std::vector<RouteState>& states) const override;
  StoppingPlace stoppingPlace(const std::string& id) const override;
  double laneLength(const std::string& edge) const override;
  void setRoute(std::size_t robot, const std::vector<std::string>& edges) override;
  std::vector<std::string> route(std::size_t robot) const override;
  int routeIndex(std::size_t robot) const override;
  void addStop(std::size_t robot, const std::string& stopping_place, double duration) override;
  void resume(std::size_t robot) override;
  void remove(std::size_t robot) override;
  void insert(std::size_t robot, const std::string& route, const std::string& type, int edge,
              double lane_position) override;
  bool active(std::size_t robot) const override { return active_[robot]; }
  void close() override;

 private:
  void start(const SessionOptions& options);
  void closeQuietly() noexcept;

  std::vector<std::string> vehicles_;
  std::vector<bool> active_;
  std::vector<std::string> edges_;
  std::unordered_map<std::string, int> edge_index_;
  std::vector<double> commanded_;  // m/s, last speed sent per robot; NaN before the first
  bool take_control_ = true;
#ifdef JAMLAB_SUMO_VIA_TRACI
  GuiProcess gui_;
#endif
  bool open_ = false;
};

LibrarySession::LibrarySession(const SessionOptions& options)
    : vehicles_(options.vehicles),
      active_(options.vehicles.size(), false),
      edges_(options.edges),
      commanded_(options.vehicles.size(), std::numeric_limits<double>::quiet_NaN()),
      take_control_(options.take_control) {
  const std::size_t departing = std::min(options.departing, vehicles_.size());
  std::fill(active_.begin(), active_.begin() + static_cast<std::ptrdiff_t>(departing), true);
  for (std::size_t k = 0; k < edges_.size(); ++k) edge_index_.emplace(edges_[k], static_cast<int>(k));
  // SUMO finds its XML schemas (for the network check) under SUMO_HOME; without it it
  // would try to fetch them from the web. Default to the installation CMake found.
  setenv("SUMO_HOME", JAMLAB_SUMO_HOME, 0);
  start(options);
  open_ = true;
  // No destructor runs for a constructor that throws, so SUMO is closed here on the way out.
  try {
    step();
    const int present = guarded("count robots", [] { return api::Vehicle::getIDCount(); });
    if (present != static_cast<int>(departing)) {
      throw SimulationError(fmt::format("SUMO inserted {} of {} robots at the start (see {})", present, departing,
                                        options.log.string()));
    }
    if (options.take_control) {
      guarded("take over the robots' speed", [&] {
        for (std::size_t i = 0; i < departing; ++i) api::Vehicle::setSpeedMode(vehicles_[i], 0);
      });
    }
  } catch (const SimulationError&) {
    closeQuietly();
    throw;
  }
}

#ifdef JAMLAB_SUMO_VIA_TRACI
void LibrarySession::start(const SessionOptions& options) {
  gui_.start(options.log, sumoArguments(options), options.live_view);
}
#else
// SUMO's error as one reason and the file it is in: an XML error reads "<reason>\n In file
// '<file>'\n At line/column ..."; others are one line ("Process Error", after SUMO printed
// its reasons on stderr).
LoadError loadError(const std::string& text) {
  constexpr std::string_view kInFile = "\n In file '";
  const std::string reason = text.substr(0, text.find('\n'));
  const auto in_file = text.find(kInFile);
  if (in_file == std::string::npos) return LoadError(reason, {});
  const auto start = in_file + kInFile.size();
  const auto end = text.find('\'', start);
  return LoadError(reason, end == std::string::npos ? std::string() : text.substr(start, end - start));
}

void LibrarySession::start(const SessionOptions& options) {
  try {
    api::Simulation::load(sumoArguments(options));
  } catch (const std::exception& error) {
    throw loadError(error.what());
  }
}
#endif

LibrarySession::~LibrarySession() { closeQuietly(); }

void LibrarySession::closeQuietly() noexcept {
  try {
    close();
  } catch (const std::exception&) {
    // Closing while unwinding from an error: that error is the one to report.
  }
}

double LibrarySession::time() const {
  return guarded("report the time", [] { return api::Simulation::getTime(); });
}

double LibrarySession::edgeLength(int edge) const {
  return guarded("report an edge length",
                 [&] { return api::Lane::getLength(edges_.at(static_cast<std::size_t>(edge)) + "_0"); });
}

void LibrarySession::readMotion(std::vector<double>& lane_positions, std::vector<double>& speeds) const {
  lane_positions.resize(vehicles_.size());
  speeds.resize(vehicles_.size());
  guarded("read the robots", [&] {
    for (std::size_t i = 0; i < vehicles_.size(); ++i) {
      if (!active_[i]) continue;
      lane_positions[i] = api::Vehicle::getLanePosition(vehicles_[i]);
      speeds[i] = api::Vehicle::getSpeed(vehicles_[i]);
    }
  });
}

RobotPlace LibrarySession::place(std::size_t robot) const {
  return guarded("locate a robot", [&] {
    const std::string& id = vehicles_.at(robot);
    RobotPlace r;
    const auto edge = edge_index_.find(api::Vehicle::getRoadID(id));
    r.edge = edge == edge_index_.end() ? -1 : edge->second;
    r.lane_position = api::Vehicle::getLanePosition(id);
    return r;
  });
}

RobotDetail LibrarySession::detail(std::size_t robot) const {
  return guarded("read a robot's details", [&] {
    const std::string& id = vehicles_.at(robot);
    const libsumo::TraCIPosition p = api::Vehicle::getPosition(id);
    return RobotDetail{api::Vehicle::getAcceleration(id), p.x, p.y};
  });
}

void LibrarySession::command(const double* speeds) {
  guarded("set the robots' speeds", [&] {
    for (std::size_t i = 0; i < vehicles_.size(); ++i) {
      const bool release = std::isnan(speeds[i]);  // back to SUMO's own model: setSpeed -1
      if (!active_[i] || (release ? std::isnan(commanded_[i]) : speeds[i] == commanded_[i])) continue;
      api::Vehicle::setSpeed(vehicles_[i], release ? -1.0 : speeds[i]);
      commanded_[i] = speeds[i];
    }
  });
}

void LibrarySession::step() {
  guarded("advance the simulation", [] { api::Simulation::step(); });
}

#ifdef JAMLAB_SUMO_VIA_TRACI
// libtraci 1.15 answers getCollisions() with an empty list, so a live view counts the
// robots SUMO reports in a collision instead: another number than in-process (22 against
// 75 collisions in one test run), but zero exactly when there is none.
int LibrarySession::collisions() const {
  return guarded("count collisions", [] { return api::Simulation::getCollidingVehiclesNumber(); });
}
#else
int LibrarySession::collisions() const {
  return guarded("count collisions", [] { return static_cast<int>(api::Simulation::getCollisions().size()); });
}
#endif

int LibrarySession::teleports() const {
  return guarded("count teleports", [] { return api::Simulation::getStartingTeleportNumber(); });
}

double LibrarySession::odometer(std::size_t robot) const {
  return guarded("read an odometer", [&] { return api::Vehicle::getDistance(vehicles_.at(robot)); });
}

void LibrarySession::readRouteStates(std::vector<RouteState>& states) const {
  states.resize(vehicles_.size());
  guarded("read the robots' routes", [&] {
    for (std::size_t i = 0; i < vehicles_.size(); ++i) {
      if (!active_[i]) continue;
      const std::string& id = vehicles_[i];
      states[i].route_index = api::Vehicle::getRouteIndex(id);
      states[i].stopped = (api::Vehicle::getStopState(id) & 1) != 0;
      states[i].odometer = api::Vehicle::getDistance(id);
    }
  });
}

StoppingPlace LibrarySession::stoppingPlace(const std::string& id) const {
  return guarded(fmt::format("find the stopping place '{}'", id), [&] {
    const std::string lane = api::BusStop::getLaneID(id);
    return StoppingPlace{lane.substr(0, lane.rfind('_')), api::BusStop::getStartPos(id), api::BusStop::getEndPos(id)};
  });
}

double LibrarySession::laneLength(const std::string& edge) const {
  return guarded(fmt::format("report the length of edge '{}'", edge), [&] { return api::Lane::getLength(edge + "_0"); });
}

void LibrarySession::setRoute(std::size_t robot, const std::vector<std::string>& edges) {
  guarded(fmt::format("route robot {}", robot), [&] { api::Vehicle::setRoute(vehicles_.at(robot), edges); });
}

std::vector<std::string> LibrarySession::route(std::size_t robot) const {
  return guarded(fmt::format("report robot {}'s route", robot), [&] { return api::Vehicle::getRoute(vehicles_.at(robot)); });
}

int LibrarySession::routeIndex(std::size_t robot) const {
  return guarded(fmt::format("report robot {}'s route index", robot),
                 [&] { return api::Vehicle::getRouteIndex(vehicles_.at(robot)); });
}

void LibrarySession::addStop(std::size_t robot, const std::string& stopping_place, double duration) {
  guarded(fmt::format("add a stop at '{}' for robot {}", stopping_place, robot), [&] {
    const double end = api::BusStop::getEndPos(stopping_place);
    api::Vehicle::setStop(vehicles_.at(robot), stopping_place, end, 0, duration, libsumo::STOP_BUS_STOP);
  });
}

void LibrarySession::resume(std::size_t robot) {
  guarded(fmt::format("resume robot {}", robot), [&] { api::Vehicle::resume(vehicles_.at(robot)); });
}

void LibrarySession::takeControl(std::size_t robot) {
  guarded("take over a robot's speed", [&] { api::Vehicle::setSpeedMode(vehicles_[robot], 0); });
}

void LibrarySession::remove(std::size_t robot) {
  guarded(fmt::format("remove robot {}", robot), [&] { api::Vehicle::remove(vehicles_.at(robot)); });
  active_[robot] = false;
}

void LibrarySession::insert(std::size_t robot, const std::string& route, const std::string& type, int edge,
                            double lane_position) {
  const std::string& id = vehicles_.at(robot);
  guarded(fmt::format("insert robot {}", robot), [&] {
    // Added, then moved onto its lane at once: moveTo puts a vehicle that has not departed on
    // the road where it is told, without SUMO's insertion checks, so it is there before the
    // next step, exactly where asked.
    api::Vehicle::add(id, route, type, "now", "first", fmt::format("{:.6f}", lane_position), "0");
    api::Vehicle::moveTo(id, edges_.at(static_cast<std::size_t>(edge)) + "_0", lane_position);
    if (take_control_) api::Vehicle::setSpeedMode(id, 0);
  });
  active_[robot] = true;
}

void LibrarySession::close() {
  if (!open_) return;
  open_ = false;
  guarded("close", [] { api::Simulation::close(); });
#ifdef JAMLAB_SUMO_VIA_TRACI
  gui_.waitForExit();
#endif
}

}  // namespace

std::unique_ptr<Session> open(const SessionOptions& options) { return std::make_unique<LibrarySession>(options); }

#ifndef JAMLAB_SUMO_VIA_TRACI
std::string version() {
  return guarded("report its version", [] { return api::Simulation::getVersion().second; });
}
#endif

}  // namespace jamlab::sumo::JAMLAB_SUMO_LIBRARY
