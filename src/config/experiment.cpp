#include "config/experiment.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iterator>
#include <map>
#include <optional>
#include <string_view>
#include <system_error>

#include <toml++/toml.h>

#include "common/errors.hpp"
#include "config/file_digest.hpp"
#include "config/toml_input.hpp"

#ifndef JAMLAB_DATA_DIR
#error "JAMLAB_DATA_DIR must name the directory holding net/"
#endif

namespace jamlab::config {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kSumoParameterPrefix = "sumo.parameters.";
constexpr std::string_view kLawParameterPrefix = "law.";
constexpr std::string_view kFleetPrefix = "fleet.";

constexpr double kPlantMainLoop = 120.0;  // m, the plant's main lane (IV-A)

// SUMO's standard outputs an experiment may switch on (output.sumo), by the name of their
// option without "-output". fcd has output.fcd; the plant writes stop-output itself.
struct SumoOutput {
  std::string_view name;
  const char* option;
};
constexpr SumoOutput kSumoOutputs[] = {
    {"summary", "summary-output"},     {"tripinfo", "tripinfo-output"},   {"vehroute", "vehroute-output"},
    {"emission", "emission-output"},   {"netstate", "netstate-dump"},     {"full", "full-output"},
    {"queue", "queue-output"},         {"amitran", "amitran-output"},     {"lanechange", "lanechange-output"},
    {"collision", "collision-output"}, {"statistic", "statistic-output"}, {"link", "link-output"},
    {"edgedata", "edgedata-output"},   {"lanedata", "lanedata-output"},   {"battery", "battery-output"},
};

// Where a value came from: the experiment file or an override of it.
struct Origin {
  std::string where;  // printed first in every error
  fs::path base;      // relative paths resolve against this directory
};

class Value;
void requirePositive(const Value& v, double x);
void requireNonNegative(const Value& v, double x);

// One value being read, with everything an error message needs.
class Value {
 public:
  Value(const toml::node& node, const Origin& origin, std::string_view key) : node_(node), origin_(origin), key_(key) {}

  [[noreturn]] void fail(std::string_view problem) const {
    throw InputError(fmt::format("{}: {}: {}", origin_.where, key_, problem));
  }

  double real() const {
    std::optional<double> value;
    if (const auto* f = node_.as_floating_point()) value = f->get();
    if (const auto* i = node_.as_integer()) value = static_cast<double>(i->get());
    if (!value) fail(fmt::format("expected a number, got {}", typeName()));
    if (std::isnan(*value)) fail("expected a number, got nan");
    return *value;
  }

  std::int64_t integer() const {
    const auto* i = node_.as_integer();
    if (!i) fail(fmt::format("expected an integer, got {}", typeName()));
    return i->get();
  }

  bool boolean() const {
    const auto* b = node_.as_boolean();
    if (!b) fail(fmt::format("expected true or false, got {}", typeName()));
    return b->get();
  }

  std::string text() const {
    const auto* s = node_.as_string();
    if (!s) fail(fmt::format("expected a string, got {}", typeName()));
    return s->get();
  }

  // The directory a relative path in this value resolves against.
  const fs::path& base() const { return origin_.base; }

  fs::path path() const { return fs::absolute(origin_.base / text()).lexically_normal(); }

  // check, if given, runs on each element so an error names it (key[k]).
  std::vector<double> reals(void (*check)(const Value&, double) = nullptr) const {
    std::vector<double> values;
    forEachElement([&](const Value& element) {
      values.push_back(element.real());
      if (check) check(element, values.back());
    });
    return values;
  }

  std::vector<int> integers() const {
    std::vector<int> values;
    forEachElement([&](const Value& element) {
      const std::int64_t x = element.integer();
      if (x < std::numeric_limits<int>::min() || x > std::numeric_limits<int>::max()) element.fail("is out of range");
      values.push_back(static_cast<int>(x));
    });
    return values;
  }

  std::vector<std::string> texts() const {
    std::vector<std::string> values;
    forEachElement([&](const Value& element) { values.push_back(element.text()); });
    return values;
  }

  bool isNumber() const { return node_.is_integer() || node_.is_floating_point(); }

  std::string_view typeName() const {
    switch (node_.type()) {
      case toml::node_type::table: return "a table";
      case toml::node_type::array: return "an array";
      case toml::node_type::string: return "a string";
      case toml::node_type::integer: return "an integer";
      case toml::node_type::floating_point: return "a number";
      case toml::node_type::boolean: return "a boolean";
      default: return "a date or time";
    }
  }

 private:
  void forEachElement(const std::function<void(const Value&)>& visit) const {
    const auto* array = node_.as_array();
    if (!array) fail(fmt::format("expected an array, got {}", typeName()));
    for (std::size_t k = 0; k < array->size(); ++k) {
      const std::string element_key = fmt::format("{}[{}]", key_, k);
      visit(Value((*array)[k], origin_, element_key));
    }
  }

  const toml::node& node_;
  const Origin& origin_;
  std::string_view key_;
};

// --- checks on one value --------------------------------------------------------------

void requireFinite(const Value& v, double x) {
  if (!std::isfinite(x)) v.fail(fmt::format("must be finite, got {}", x));
}
void requirePositive(const Value& v, double x) {
  requireFinite(v, x);
  if (!(x > 0.0)) v.fail(fmt::format("must be positive, got {}", x));
}
void requireNonNegative(const Value& v, double x) {
  requireFinite(v, x);
  if (x < 0.0) v.fail(fmt::format("must not be negative, got {}", x));
}
int requireInt(const Value& v, std::int64_t x, std::int64_t minimum) {
  if (x < minimum) v.fail(fmt::format("must be at least {}, got {}", minimum, x));
  if (x > std::numeric_limits<int>::max()) v.fail(fmt::format("is too large, got {}", x));
  return static_cast<int>(x);
}

// --- the one table of keys ------------------------------------------------------------

nlohmann::ordered_json toJson(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}
nlohmann::ordered_json toJson(const std::vector<double>& xs) {
  auto array = nlohmann::ordered_json::array();
  for (double x : xs) array.push_back(toJson(x));
  return array;
}
template <class T>
nlohmann::ordered_json toJson(const T& x) {
  return x;
}
nlohmann::ordered_json toJson(const fs::path& p) { return p.string(); }
nlohmann::ordered_json toJson(control::ModeTwo mode) { return std::string(control::modeTwoName(mode)); }
nlohmann::ordered_json toJson(control::InterRobotDistance reading) {
  return std::string(control::interRobotDistanceName(reading));
}
nlohmann::ordered_json toJson(control::DamperTrigger trigger) { return std::string(control::damperTriggerName(trigger)); }
nlohmann::ordered_json toJson(control::StoppedReference reference) {
  return std::string(control::stoppedReferenceName(reference));
}
nlohmann::ordered_json toJson(control::ObjectiveArea area) { return std::string(control::objectiveAreaName(area)); }
nlohmann::ordered_json toJson(control::ProtectiveStop stop) { return std::string(control::protectiveStopName(stop)); }

std::string_view placementName(Placement p) {
  switch (p) {
    case Placement::even: return "even";
    case Placement::queue: return "queue";
    case Placement::list: return "list";
    case Placement::insert: return "insert";
  }
  return "?";
}
nlohmann::ordered_json toJson(Placement p) { return std::string(placementName(p)); }
nlohmann::ordered_json toJson(ScenarioKind kind) { return std::string(scenarioName(kind)); }
nlohmann::ordered_json toJson(const plant::DwellRange& r) { return {r.min, r.max}; }
std::string_view assignmentName(plant::AssignmentRule rule) {
  return rule == plant::AssignmentRule::even ? "even" : "fifo";
}
nlohmann::ordered_json toJson(plant::AssignmentRule rule) { return std::string(assignmentName(rule)); }

plant::DwellRange dwellRange(const Value& v) {
  const std::vector<double> xs = v.reals();
  if (xs.size() != 2) v.fail(fmt::format("expected [min, max] in s, got {} numbers", xs.size()));
  if (xs[0] < 0.0 || xs[1] < xs[0] || !std::isfinite(xs[1])) {
    v.fail(fmt::format("needs 0 <= min <= max, got [{}, {}]", xs[0], xs[1]));
  }
  return {xs[0], xs[1]};
}

struct Binding {
  std::string_view key;
  std::function<void(const Value&, Experiment&)> read;
  std::function<nlohmann::ordered_json(const Experiment&)> write;
};

// access: a generic lambda returning a reference to the field of an Experiment;
// read: converts and checks a Value into the field's type.
template <class Access, class Read>
Binding bind(std::string_view key, Access access, Read read) {
  return {key, [access, read](const Value& v, Experiment& e) { access(e) = read(v); },
          [access](const Experiment& e) { return toJson(access(e)); }};
}

double positiveReal(const Value& v) {
  const double x = v.real();
  requirePositive(v, x);
  return x;
}
double nonNegativeReal(const Value& v) {
  const double x = v.real();
  requireNonNegative(v, x);
  return x;
}
// A probability in [0, 1], or in [0, 1) where 1 would mean "never" for good.
double probability(const Value& v) {
  const double x = v.real();
  if (!(x >= 0.0 && x <= 1.0)) v.fail(fmt::format("must lie in [0, 1], got {}", x));
  return x;
}
double probabilityBelowOne(const Value& v) {
  const double x = v.real();
  if (!(x >= 0.0 && x < 1.0)) v.fail(fmt::format("must lie in [0, 1), got {} (1 would hold a standing robot for good)", x));
  return x;
}

// A reading of the law: one of the names parse knows, listed in the error otherwise.
template <class Reading>
auto reading(bool (*parse)(std::string_view, Reading&), const char* known) {
  return [parse, known](const Value& v) {
    const std::string s = v.text();
    Reading r{};
    if (!parse(s, r)) v.fail(fmt::format("unknown reading '{}' (known: {})", s, known));
    return r;
  };
}

// A user law's file (plugin library or Python script; parseLawChoice resolved it against the
// value's origin) must be there when the experiment is loaded, and its SHA-256 is taken: the
// resolved configuration records it, so a sweep never reuses a run of another version of the
// law. The law itself (ABI, class, parameters) is checked when it is made (laws::makeLaw).
void digestUserLaw(const Value& v, LawChoice& choice) {
  if (choice.kind != LawChoice::Kind::plugin && choice.kind != LawChoice::Kind::python) return;
  const bool plugin = choice.kind == LawChoice::Kind::plugin;
  const fs::path& file = plugin ? choice.library : choice.python_script;
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    v.fail(plugin ? fmt::format("plugin {}: no such law library (build it first: docs/laws.md)", file.string())
                  : fmt::format("python law script {}: no such readable file", file.string()));
  }
  (plugin ? choice.library_sha256 : choice.python_script_sha256) = sha256OfFile(file);
}

// What a user law was made from, into the resolved configuration `json` (summary.json).
void recordUserLaw(const LawChoice& choice, nlohmann::ordered_json& json) {
  if (choice.kind == LawChoice::Kind::plugin) {
    json["law_library"] = {{"path", choice.library.string()}, {"sha256", choice.library_sha256}};
  } else if (choice.kind == LawChoice::Kind::python) {
    json["python_law"] = {
        {"script", choice.python_script.string()}, {"class", choice.python_class}, {"sha256", choice.python_script_sha256}};
  }
}

#define JAMLAB_FIELD(member) [](auto& e) -> auto& { return e.member; }

const std::vector<Binding>& bindings() {
  static const std::vector<Binding> table = {
      bind("scenario", JAMLAB_FIELD(run.scenario),
           [](const Value& v) {
             const std::string s = v.text();
             for (auto kind : {ScenarioKind::circuit, ScenarioKind::plant}) {
               if (s == scenarioName(kind)) return kind;
             }
             v.fail(fmt::format("unknown scenario '{}' (known: circuit, plant)", s));
           }),
      Binding{"control",
              [](const Value& v, Experiment& e) {
                if (const auto problem = parseLawChoice(v.text(), e.run.control, v.base())) v.fail(*problem);
                digestUserLaw(v, e.run.control);
              },
              [](const Experiment& e) -> nlohmann::ordered_json { return controlName(e.run); }},
      bind("sumo.sigma", JAMLAB_FIELD(run.sumo_sigma),
           [](const Value& v) {
             const double x = v.real();
             if (!(x >= 0.0 && x <= 1.0)) v.fail(fmt::format("must lie in [0, 1], got {}", x));
             return x;
           }),
      bind("seed", JAMLAB_FIELD(run.seed),
           [](const Value& v) {
             const std::int64_t x = v.integer();
             if (x < 0) v.fail(fmt::format("must not be negative, got {}", x));
             return static_cast<std::uint64_t>(x);
           }),
      bind("step_length", JAMLAB_FIELD(run.step_length),
           [](const Value& v) {
             const double x = positiveReal(v);
             // SUMO's clock counts milliseconds and trajectories.csv writes time to 0.01 s.
             if (std::abs(x * 100.0 - std::round(x * 100.0)) > 1e-6) v.fail(fmt::format("must be a multiple of 0.01 s, got {}", x));
             return x;
           }),
      bind("max_time", JAMLAB_FIELD(run.max_time), positiveReal),
      bind("stall_time", JAMLAB_FIELD(run.stall_time), positiveReal),
      bind("allow_collisions", JAMLAB_FIELD(run.allow_collisions), [](const Value& v) { return v.boolean(); }),
      bind("allow_teleports", JAMLAB_FIELD(run.allow_teleports), [](const Value& v) { return v.boolean(); }),
      bind("duration", JAMLAB_FIELD(run.duration), positiveReal),

      bind("circuit.robots", JAMLAB_FIELD(circuit.robots), [](const Value& v) { return requireInt(v, v.integer(), 1); }),
      bind("circuit.laps", JAMLAB_FIELD(circuit.laps), [](const Value& v) { return requireInt(v, v.integer(), 1); }),
      bind("circuit.net", JAMLAB_FIELD(circuit.net), [](const Value& v) { return v.path(); }),
      bind("circuit.edges", JAMLAB_FIELD(circuit.edges),
           [](const Value& v) {
             auto edges = v.texts();
             if (edges.empty()) v.fail("must list at least one edge");
             return edges;
           }),
      // Read into stated_perimeter; written as the net's loop length it was checked against.
      Binding{"circuit.perimeter",
              [](const Value& v, Experiment& e) { e.circuit.stated_perimeter = positiveReal(v); },
              // to 1e-9 m: the sum of the net's lengths (whole cm) carries float noise (343.85999999999996)
              [](const Experiment& e) -> nlohmann::ordered_json { return std::round(e.circuit.perimeter * 1e9) / 1e9; }},
      bind("circuit.placement", JAMLAB_FIELD(circuit.placement),
           [](const Value& v) {
             const std::string s = v.text();
             for (Placement p : {Placement::even, Placement::queue, Placement::list, Placement::insert}) {
               if (s == placementName(p)) return p;
             }
             v.fail(fmt::format("unknown placement '{}' (known: even, queue, list, insert)", s));
           }),
      bind("circuit.placement_jitter", JAMLAB_FIELD(circuit.placement_jitter), nonNegativeReal),
      bind("circuit.queue_head", JAMLAB_FIELD(circuit.queue_head), nonNegativeReal),
      bind("circuit.queue_gap", JAMLAB_FIELD(circuit.queue_gap), nonNegativeReal),
      bind("circuit.positions", JAMLAB_FIELD(circuit.positions),
           [](const Value& v) {
             return v.reals(requireNonNegative);
           }),
      bind("circuit.insert_interval", JAMLAB_FIELD(circuit.insert_interval), nonNegativeReal),
      // Read as written; written as the gap used (d_min when not given).
      Binding{"circuit.insert_gap", [](const Value& v, Experiment& e) { e.circuit.insert_gap = positiveReal(v); },
              [](const Experiment& e) { return toJson(insertGap(e)); }},
      bind("circuit.insert_position", JAMLAB_FIELD(circuit.insert_position), nonNegativeReal),

      bind("plant.robots", JAMLAB_FIELD(plant.robots), [](const Value& v) { return requireInt(v, v.integer(), 1); }),
      bind("plant.net", JAMLAB_FIELD(plant.net), [](const Value& v) { return v.path(); }),
      bind("plant.stations_file", JAMLAB_FIELD(plant.stations), [](const Value& v) { return v.path(); }),
      bind("plant.products", JAMLAB_FIELD(plant.tasks.products), [](const Value& v) { return requireInt(v, v.integer(), 1); }),
      bind("plant.probability", JAMLAB_FIELD(plant.tasks.probability),
           [](const Value& v) {
             const double p = v.real();
             if (!(p >= 0.0 && p <= 1.0)) v.fail(fmt::format("must lie in [0, 1], got {}", p));
             return p;
           }),
      bind("plant.station_dwell", JAMLAB_FIELD(plant.tasks.station_dwell), dwellRange),
      bind("plant.discharge_dwell", JAMLAB_FIELD(plant.tasks.discharge_dwell), dwellRange),
      bind("plant.initial_dwell", JAMLAB_FIELD(plant.tasks.initial_dwell), dwellRange),
      bind("plant.stations", JAMLAB_FIELD(plant.tasks.stations),
           [](const Value& v) {
             std::vector<int> stations = v.integers();
             for (int station : stations) {
               if (station < 1 || station > plant::kStations) {
                 v.fail(fmt::format("unknown station {} (stations are 1 to {})", station, plant::kStations));
               }
               if (std::count(stations.begin(), stations.end(), station) > 1) {
                 v.fail(fmt::format("lists station {} twice", station));
               }
             }
             return stations;
           }),
      bind("plant.assignment", JAMLAB_FIELD(plant.assignment),
           [](const Value& v) {
             const std::string s = v.text();
             for (auto rule : {plant::AssignmentRule::even, plant::AssignmentRule::fifo}) {
               if (s == assignmentName(rule)) return rule;
             }
             v.fail(fmt::format("unknown assignment '{}' (known: even, fifo)", s));
           }),
      bind("plant.passing_lanes", JAMLAB_FIELD(plant.passing_lanes), [](const Value& v) { return v.boolean(); }),

      bind("robot.length", JAMLAB_FIELD(robot.length), positiveReal),
      bind("robot.sensing_delay", JAMLAB_FIELD(robot.sensing_delay), nonNegativeReal),
      bind("robot.max_deceleration", JAMLAB_FIELD(robot.max_deceleration),
           [](const Value& v) {
             const double x = v.real();
             if (!(x > 0.0)) v.fail(fmt::format("must be positive (inf: as the law commands), got {}", x));
             return x;
           }),
      bind("robot.sensing_range", JAMLAB_FIELD(control.sensing_range),
           [](const Value& v) {
             const double x = v.real();
             if (!(x > 0.0)) v.fail(fmt::format("must be positive (inf: any distance), got {}", x));
             return x;
           }),
      bind("robot.min_safety_distance", JAMLAB_FIELD(control.min_safety_distance), positiveReal),
      bind("robot.response_time", JAMLAB_FIELD(control.response_time), nonNegativeReal),
      bind("robot.braking_rate", JAMLAB_FIELD(control.braking_rate), positiveReal),
      bind("robot.speed_limit", JAMLAB_FIELD(control.speed_limit), positiveReal),
      bind("robot.mode_two", JAMLAB_FIELD(control.mode_two),
           [](const Value& v) {
             const std::string s = v.text();
             control::ModeTwo mode{};
             if (!control::parseModeTwo(s, mode)) v.fail(fmt::format("unknown mode-2 reading '{}' (known: stop_short, brake)", s));
             return mode;
           }),
      bind("robot.inter_robot_distance", JAMLAB_FIELD(control.inter_robot_distance),
           reading(control::parseInterRobotDistance, "bumper, centre")),
      bind("robot.restart_wait", JAMLAB_FIELD(behaviour.restart_wait), nonNegativeReal),
      bind("robot.restart_probability", JAMLAB_FIELD(behaviour.restart_probability), probabilityBelowOne),
      bind("robot.restart_at_start", JAMLAB_FIELD(behaviour.restart_at_start), [](const Value& v) { return v.boolean(); }),
      bind("robot.release_delay", JAMLAB_FIELD(behaviour.release_delay), nonNegativeReal),
      bind("robot.protective_stop_dwell", JAMLAB_FIELD(behaviour.protective_stop_dwell), nonNegativeReal),
      bind("robot.protective_stop", JAMLAB_FIELD(behaviour.protective_stop),
           reading(control::parseProtectiveStop, "safety_modes, mode_one")),
      bind("robot.protective_stop_dwell_spread", JAMLAB_FIELD(behaviour.protective_stop_dwell_spread),
           [](const Value& v) {
             const double x = v.real();
             if (!(x >= 0.0 && x < 1.0)) v.fail(fmt::format("must lie in [0, 1) (a fraction of the dwell), got {}", x));
             return x;
           }),
      bind("robot.actuation_delay", JAMLAB_FIELD(behaviour.actuation_delay), nonNegativeReal),
      bind("robot.acceleration_band_speeds", JAMLAB_FIELD(control.acceleration.band_speeds),
           [](const Value& v) {
             auto xs = v.reals(requirePositive);
             if (!std::is_sorted(xs.begin(), xs.end(), std::less_equal<>())) v.fail("must be strictly increasing");
             return xs;
           }),
      bind("robot.accelerations", JAMLAB_FIELD(control.acceleration.accelerations),
           [](const Value& v) {
             auto xs = v.reals(requirePositive);
             if (xs.empty()) v.fail("must list at least one acceleration");
             return xs;
           }),

      bind("damper.stopped_gain", JAMLAB_FIELD(control.stopped_damper_gain), nonNegativeReal),
      bind("damper.moving", JAMLAB_FIELD(control.moving_damper), nonNegativeReal),
      bind("damper.stopped_speed", JAMLAB_FIELD(control.stopped_speed), nonNegativeReal),
      bind("damper.trigger", JAMLAB_FIELD(control.trigger),
           reading(control::parseDamperTrigger, "stopped_leader, stopped_ahead, congested_leader, braking_leader")),
      bind("damper.braking_deceleration", JAMLAB_FIELD(control.braking_deceleration), positiveReal),
      bind("damper.stopped_reference", JAMLAB_FIELD(control.stopped_reference),
           reading(control::parseStoppedReference, "gap, room")),
      bind("damper.objective_area", JAMLAB_FIELD(control.objective_area), reading(control::parseObjectiveArea, "kept, removed")),

      bind("perturbation.robot", JAMLAB_FIELD(perturbation.robot), [](const Value& v) { return requireInt(v, v.integer(), 0); }),
      bind("perturbation.start", JAMLAB_FIELD(perturbation.start), nonNegativeReal),
      bind("perturbation.duration", JAMLAB_FIELD(perturbation.duration), nonNegativeReal),

      bind("noise.sigma", JAMLAB_FIELD(noise.sigma), nonNegativeReal),
      bind("noise.braking_probability", JAMLAB_FIELD(behaviour.braking_probability), probability),
      bind("noise.braking_step", JAMLAB_FIELD(behaviour.braking_step), nonNegativeReal),
      bind("noise.braking_min_speed", JAMLAB_FIELD(behaviour.braking_min_speed), nonNegativeReal),
      bind("noise.braking_range", JAMLAB_FIELD(behaviour.braking_range),
           [](const Value& v) {
             const double x = v.real();
             if (!(x > 0.0)) v.fail(fmt::format("must be positive (inf: any distance), got {}", x));
             return x;
           }),
      bind("noise.braking_area_factor", JAMLAB_FIELD(behaviour.braking_area_factor),
           [](const Value& v) {
             const double x = v.real();
             if (!(x > 0.0)) v.fail(fmt::format("must be positive (inf: no limit), got {}", x));
             return x;
           }),
      bind("noise.braking_from", JAMLAB_FIELD(behaviour.braking_from), nonNegativeReal),

      bind("jam.slow_speed", JAMLAB_FIELD(jam.slow_speed), positiveReal),
      bind("jam.cluster_gap", JAMLAB_FIELD(jam.cluster_gap), positiveReal),
      bind("jam.min_size", JAMLAB_FIELD(jam.min_size), [](const Value& v) { return requireInt(v, v.integer(), 1); }),
      bind("jam.min_duration", JAMLAB_FIELD(jam.min_duration), nonNegativeReal),
      bind("jam.stop_speed", JAMLAB_FIELD(jam.stop_speed), positiveReal),
      bind("jam.braking", JAMLAB_FIELD(jam.braking), positiveReal),

      bind("output.trajectory", JAMLAB_FIELD(output.trajectory), [](const Value& v) { return v.boolean(); }),
      bind("output.fcd", JAMLAB_FIELD(output.fcd), [](const Value& v) { return v.boolean(); }),
      bind("output.sumo", JAMLAB_FIELD(output.sumo),
           [](const Value& v) {
             std::vector<std::string> names = v.texts();
             for (std::size_t k = 0; k < names.size(); ++k) {
               if (names[k] == "fcd") v.fail("fcd has its own key: set output.fcd = true");
               if (!sumoOutputOption(names[k])) {
                 v.fail(fmt::format("unknown SUMO output '{}' (known: {})", names[k], fmt::join(sumoOutputNames(), ", ")));
               }
               if (std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(k), names[k]) !=
                   names.begin() + static_cast<std::ptrdiff_t>(k)) {
                 v.fail(fmt::format("lists '{}' twice", names[k]));
               }
             }
             return names;
           }),
      bind("output.trajectory_from", JAMLAB_FIELD(output.trajectory_from), nonNegativeReal),
      bind("output.trajectory_until", JAMLAB_FIELD(output.trajectory_until),
           [](const Value& v) {
             const double x = v.real();
             if (x < 0.0) v.fail(fmt::format("must not be negative, got {}", x));
             return x;
           }),
  };
  return table;
}

#undef JAMLAB_FIELD

// --- unknown keys -----------------------------------------------------------------------

std::size_t editDistance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

const Binding& findBinding(std::string_view key, const Origin& origin) {
  const Binding* nearest = nullptr;
  std::size_t nearest_distance = std::numeric_limits<std::size_t>::max();
  for (const Binding& b : bindings()) {
    if (b.key == key) return b;
    const std::size_t d = editDistance(key, b.key);
    if (d < nearest_distance) {
      nearest_distance = d;
      nearest = &b;
    }
  }
  const bool close = nearest && nearest_distance <= std::max<std::size_t>(2, key.size() / 4);
  throw InputError(close ? fmt::format("{}: unknown key '{}' (did you mean '{}'?)", origin.where, key, nearest->key)
                         : fmt::format("{}: unknown key '{}'", origin.where, key));
}

// Where each key set so far was last set, so that a check across keys names the override
// that set a key rather than the file.
using Origins = std::map<std::string, std::string, std::less<>>;

// Where a key was set, as Origin::where writes it: an override (`--set`, a sweep's axis or [set]).
bool byOverride(std::string_view where) { return where.find(" (--set ") != std::string_view::npos; }

// A control that takes no [law] table: jamlab's built-in laws and SUMO's models.
bool takesNoParameters(const LawChoice& control) {
  return control.kind == LawChoice::Kind::builtin || control.drivenBySumo();
}

// An override named a control that takes no [law] table, which the files gave for theirs:
// the table goes with the files' control, and is left out (with a warning) rather than refused.
void leaveOutLawTable(LawChoice& control) {
  for (const auto& [name, value] : control.parameters) control.left_out.push_back(name);
  control.parameters.clear();
}

// Applies every leaf of a TOML table, tables flattened to dotted keys.
// One key: a bound parameter, or a free vType attribute of a SUMO model.
void applyKey(const std::string& key, const Value& value, const Origin& origin, Experiment& e) {
  if (key.rfind(kSumoParameterPrefix, 0) == 0) {
    const std::string attribute = key.substr(kSumoParameterPrefix.size());
    const bool name_ok = !attribute.empty() && std::all_of(attribute.begin(), attribute.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    });
    if (!name_ok) value.fail("is not a vType attribute name");
    // The vType attributes jamlab writes itself, from the robot's parameters (sumo_files.cpp):
    // SUMO refuses a vType that names one twice.
    static const std::map<std::string_view, std::string_view> kSetByJamlab = {
        {"id", "it is always 'robot'"},
        {"length", "set robot.length"},
        {"width", "jamlab draws robots 0.4 m wide"},
        {"minGap", "set robot.min_safety_distance"},
        {"maxSpeed", "set robot.speed_limit"},
        {"accel", "set robot.accelerations"},
        {"decel", "set robot.braking_rate"},
        {"emergencyDecel", "it is robot.braking_rate"},
        {"tau", "set robot.response_time"},
        {"sigma", "set sumo.sigma"},
        {"speedFactor", "robots drive at robot.speed_limit exactly"},
        {"speedDev", "robots drive at robot.speed_limit exactly"},
        {"carFollowModel", "set control = \"sumo:<model>\""},
    };
    if (const auto taken = kSetByJamlab.find(attribute); taken != kSetByJamlab.end()) {
      value.fail(fmt::format("jamlab sets this vType attribute itself ({})", taken->second));
    }
    e.run.sumo_parameters[attribute] = value.real();
    return;
  }
  if (key.rfind(kLawParameterPrefix, 0) == 0) {
    if (e.run.control.kind == LawChoice::Kind::plugin && !value.isNumber()) {
      value.fail(fmt::format("expected a number, got {} (a parameter of {})", value.typeName(), controlName(e.run)));
    }
    e.run.control.parameters[key.substr(kLawParameterPrefix.size())] = value.real();
    return;
  }
  findBinding(key, origin).read(value, e);
}

void applyTable(const toml::table& table, const std::string& prefix, const Origin& origin, Experiment& e,
                Origins& origins) {
  for (const auto& [name, node] : table) {
    const std::string key = prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
    if (const auto* sub = node.as_table()) {
      applyTable(*sub, key, origin, e, origins);
      continue;
    }
    applyKey(key, Value(node, origin, key), origin, e);
    origins[key] = origin.where;
  }
}

// Applies a file's `include` (one file or a list; paths relative to the file naming them)
// first, then the file's own keys, so the file's keys override what it includes. `chain`
// holds the files being read, to refuse an include cycle.
// The [[fleet]] tables as read (each with where it came from), and `--set fleet.<name>.<key>`
// overrides; turned into FleetSettings once every other key is known (readFleets).
struct FleetInput {
  std::vector<std::pair<toml::table, Origin>> tables;
  struct Override {
    std::string fleet;  // its name
    std::string key;    // within the fleet: "control", "robot.length", ...
    toml::table value;  // holding the value under "v"
    Origin origin;
  };
  std::vector<Override> overrides;
};

void applyFile(const toml::table& table, const Origin& origin, Experiment& e, Origins& origins,
               std::vector<fs::path>& chain, FleetInput& fleets) {
  if (const toml::node* include = table.get("include")) {
    const Value value(*include, origin, "include");
    const std::vector<std::string> names = include->is_array() ? value.texts() : std::vector<std::string>{value.text()};
    for (const std::string& name : names) {
      const fs::path file = fs::absolute(origin.base / name).lexically_normal();
      if (std::find(chain.begin(), chain.end(), file) != chain.end()) {
        value.fail(fmt::format("{} includes itself", file.string()));
      }
      std::error_code ec;
      if (!fs::is_regular_file(file, ec)) value.fail(fmt::format("no such file {}", file.string()));
      std::ifstream in(file, std::ios::binary);
      const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
      if (!in && !in.eof()) value.fail(fmt::format("cannot read the file {}", file.string()));
      chain.push_back(file);
      applyFile(parseToml(text, file), Origin{file.string(), file.parent_path()}, e, origins, chain, fleets);
      chain.pop_back();
    }
  }
  for (const auto& [name, node] : table) {
    if (name.str() == "include") continue;
    const std::string key(name.str());
    if (key == "fleet") {
      // A file's fleets replace those of the files it includes, as its keys do.
      const auto* array = node.as_array();
      if (!array || !array->is_array_of_tables()) Value(node, origin, key).fail("expected [[fleet]] tables");
      fleets.tables.clear();
      for (const toml::node& fleet : *array) fleets.tables.emplace_back(*fleet.as_table(), origin);
      origins[key] = origin.where;
      continue;
    }
    if (const auto* sub = node.as_table()) {
      applyTable(*sub, key, origin, e, origins);
      continue;
    }
    applyKey(key, Value(node, origin, key), origin, e);
    origins[key] = origin.where;
  }
}

toml::table parseOverride(const std::string& assignment, const Origin& origin) {
  const auto equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw InputError(fmt::format("{}: expected key=value", origin.where));
  }
  const std::string key = assignment.substr(0, equals);
  const std::string value = assignment.substr(equals + 1);
  toml::table wrapped;
  try {
    toml::table parsed = toml::parse("v = " + value);
    wrapped.insert("v", *parsed.get("v"));
  } catch (const toml::parse_error&) {
    wrapped.insert("v", value);  // a bare word: take it as a string
  }
  toml::table result;
  result.insert(key, *wrapped.get("v"));  // a dotted key stays one key, split below
  return result;
}

// --- [[fleet]] ---------------------------------------------------------------------------

// The experiment keys a fleet may set for itself: its vehicle type and its law's car
// parameters (damper.trigger decides what the whole run senses, so it is the experiment's).
bool fleetMaySet(std::string_view key) {
  static constexpr std::string_view kRobotKeys[] = {
      "robot.length",        "robot.speed_limit",          "robot.accelerations",   "robot.acceleration_band_speeds",
      "robot.braking_rate",  "robot.min_safety_distance",  "robot.response_time", "robot.max_deceleration"};
  if (std::find(std::begin(kRobotKeys), std::end(kRobotKeys), key) != std::end(kRobotKeys)) return true;
  if (key == "sumo.sigma" || key.rfind(kSumoParameterPrefix, 0) == 0 || key.rfind(kLawParameterPrefix, 0) == 0) return true;
  return key.rfind("damper.", 0) == 0 && key != "damper.trigger";
}

// One key of a fleet, `value` naming it as fleet[k].<key> in errors.
void applyFleetKey(const std::string& key, const Value& value, const Origin& origin, FleetSettings& fleet,
                   Experiment& settings) {
  if (key == "name") {
    fleet.name = value.text();
    const bool name_ok = !fleet.name.empty() && std::all_of(fleet.name.begin(), fleet.name.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
    });
    if (!name_ok) value.fail(fmt::format("'{}' is not a group name (letters, digits, '_' and '-')", fleet.name));
  } else if (key == "count") {
    fleet.count = requireInt(value, value.integer(), 1);
  } else if (key == "control") {
    findBinding(key, origin).read(value, settings);  // as the experiment's control (a plugin's library resolved)
  } else if (key == "human_until") {
    fleet.human_until = positiveReal(value);
  } else if (key == "human_model") {
    if (const auto problem = parseLawChoice(value.text(), fleet.human_model)) value.fail(*problem);
    if (!fleet.human_model.drivenBySumo()) value.fail("must name a SUMO model (sumo:<model>), the driver before human_until");
  } else if (key == "indices") {
    fleet.indices = value.integers();
  } else if (fleetMaySet(key)) {
    applyKey(key, value, origin, settings);
  } else {
    value.fail("is not a fleet setting (name, count, control, human_until, human_model, indices, robot.length, "
               "robot.speed_limit, robot.accelerations, robot.acceleration_band_speeds, robot.braking_rate, "
               "robot.min_safety_distance, robot.response_time, robot.max_deceleration, damper.* but damper.trigger, sumo.sigma, "
               "sumo.parameters.*, law.*)");
  }
}

// Every leaf of a table as (dotted key, node).
void leaves(const toml::table& table, const std::string& prefix,
            std::vector<std::pair<std::string, const toml::node*>>& out) {
  for (const auto& [name, node] : table) {
    const std::string key = prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
    if (const auto* sub = node.as_table()) {
      leaves(*sub, key, out);
    } else {
      out.emplace_back(key, &node);
    }
  }
}

// Each [[fleet]] table, then the overrides of it, over a copy of the experiment's settings.
void readFleets(const FleetInput& input, Experiment& e) {
  for (std::size_t k = 0; k < input.tables.size(); ++k) {
    const toml::table& table = input.tables[k].first;
    const Origin& origin = input.tables[k].second;  // not a structured binding: the lambdas below capture it
    FleetSettings fleet;
    Experiment settings = e;
    settings.run.control.parameters.clear();  // a fleet's [law] table is its own
    std::vector<std::pair<std::string, const toml::node*>> keys;
    leaves(table, "", keys);
    for (const auto& [key, node] : keys) {
      const std::string named = fmt::format("fleet[{}].{}", k, key);
      applyFleetKey(key, Value(*node, origin, named), origin, fleet, settings);
    }
    if (fleet.name.empty()) throw InputError(fmt::format("{}: fleet[{}].name: is missing", origin.where, k));
    bool control_by_override = false;
    bool law_by_override = false;
    for (const FleetInput::Override& o : input.overrides) {
      if (o.fleet != fleet.name) continue;
      const std::string named = fmt::format("fleet.{}.{}", o.fleet, o.key);
      applyFleetKey(o.key, Value(*o.value.get("v"), o.origin, named), o.origin, fleet, settings);
      control_by_override = control_by_override || o.key == "control";
      law_by_override = law_by_override || o.key.rfind(kLawParameterPrefix, 0) == 0;
    }
    if (fleet.count == 0) throw InputError(fmt::format("{}: fleet[{}].count: is missing", origin.where, k));
    for (std::size_t j = 0; j < e.fleets.size(); ++j) {
      if (e.fleets[j].name == fleet.name) {
        throw InputError(fmt::format("{}: fleet[{}].name: '{}' names fleet[{}] already", origin.where, k, fleet.name, j));
      }
    }
    const auto fail = [&](std::string_view key, const std::string& problem) {
      throw InputError(fmt::format("{}: fleet[{}].{}: {}", origin.where, k, key, problem));
    };
    fleet.control = settings.run.control;
    if ((fleet.human_until > 0.0) != fleet.human_model.drivenBySumo()) {
      fail(fleet.human_until > 0.0 ? "human_model" : "human_until",
           "human_until and human_model go together (SUMO's human_model drives the group until human_until)");
    }
    if (fleet.human_until > 0.0 && fleet.human_model.sumo_model == "EIDM") {
      fail("human_model", "SUMO's EIDM cannot hand its vehicles to a law: SUMO 1.15 aborts (an assertion in "
                          "MSCFModel::applyStartupDelay) once a law has set the speed of a vehicle it drove; drive the "
                          "group by another model until human_until (sumo:IDM)");
    }
    if (fleet.human_until > 0.0 && fleet.control.drivenBySumo()) {
      fail("human_until", fmt::format("switches to a jamlab law, but control = \"{}\" is SUMO's", fleet.control.name()));
    }
    if (!fleet.control.parameters.empty() && takesNoParameters(fleet.control)) {
      if (control_by_override && !law_by_override) {
        leaveOutLawTable(fleet.control);
      } else {
        fail("law." + fleet.control.parameters.begin()->first,
             fmt::format("the control {} takes no [law] parameters (only a user law does)", fleet.control.name()));
      }
    }
    const auto& acceleration = settings.control.acceleration;
    if (acceleration.accelerations.size() != acceleration.band_speeds.size() + 1) {
      fail("robot.accelerations", fmt::format("needs one more entry than robot.acceleration_band_speeds ({}), got {}",
                                              acceleration.band_speeds.size(), acceleration.accelerations.size()));
    }
    if (!acceleration.band_speeds.empty() && acceleration.band_speeds.back() >= settings.control.speed_limit) {
      fail("robot.acceleration_band_speeds", "must all lie below robot.speed_limit");
    }
    if (!fleet.indices.empty() && static_cast<int>(fleet.indices.size()) != fleet.count) {
      fail("indices", fmt::format("lists {} vehicles for count = {}", fleet.indices.size(), fleet.count));
    }
    fleet.robot = settings.robot;
    fleet.parameters = settings.control;
    fleet.parameters.robot_length = fleet.robot.length;
    fleet.sumo_sigma = settings.run.sumo_sigma;
    fleet.sumo_parameters = settings.run.sumo_parameters;
    e.fleets.push_back(std::move(fleet));
  }
  for (const FleetInput::Override& o : input.overrides) {
    const bool known = std::any_of(e.fleets.begin(), e.fleets.end(), [&](const FleetSettings& f) { return f.name == o.fleet; });
    if (!known) throw InputError(fmt::format("{}: fleet.{}.{}: there is no fleet named '{}'", o.origin.where, o.fleet, o.key, o.fleet));
  }
}

// --- checks across keys ------------------------------------------------------------------
// Each takes `fail(key, problem)`, which names where the key was set (file or override).

// Robots queued at rest, d_min apart, must fit on a loop of `loop` m.
template <class Fail>
void requireRobotsFit(const Experiment& e, Fail fail, std::string_view key, int robots, double loop) {
  const double slot = e.robot.length + e.control.min_safety_distance;  // m each robot needs at rest
  if (static_cast<double>(robots) * slot > loop + 1e-9) {
    fail(key, fmt::format("{} robots of {} m do not fit on the {} m loop at d_min = {} m (at most {})", robots,
                          e.robot.length, loop, e.control.min_safety_distance,
                          static_cast<int>(std::floor(loop / slot + 1e-9))));
  }
}

template <class Fail>
void requireReadable(Fail fail, std::string_view key, const fs::path& file) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) fail(key, fmt::format("no such file {}", file.string()));
  std::ifstream in(file);
  if (!in) fail(key, fmt::format("cannot read the file {}", file.string()));
}

// Reads the loop from the net (its edges in driving order, each edge's length, the
// junction-internal lanes between them) and derives the perimeter from it, so that any
// closed loop a user has runs as it is: no such file, not a SUMO network, an edge missing,
// consecutive edges not linked, or (edges not given) a net that is not one loop are errors.
// Without circuit.edges the loop is top, right, bottom, left where the net has that loop
// (the circuit's nets: the loop position keeps its origin), else the net's one loop of edges.
template <class Fail>
void resolveLoop(Experiment& e, const Origins& origins, Fail fail) {
  auto& c = e.circuit;
  try {
    if (origins.count("circuit.edges") > 0) {
      c.loop = network::readLoop(c.net, c.edges);
    } else {
      try {
        c.loop = network::readLoop(c.net, c.edges);
      } catch (const network::LoopError&) {
        c.loop = network::readLoop(c.net, {});
      }
    }
  } catch (const network::LoopError& error) {
    fail("circuit.edges", error.what());
  } catch (const network::NetworkError& error) {
    fail("circuit.net", error.what());
  }
  c.edges = c.loop.edges;
  c.perimeter = c.loop.perimeter;
  // netconvert writes lengths to 0.01 m, so their sum is exact to far below a millimetre.
  if (c.stated_perimeter && std::abs(*c.stated_perimeter - c.perimeter) > 1e-6) {
    fail("circuit.perimeter",
         fmt::format("is {} m, but the loop of {} is {} m long ({} edges{})", *c.stated_perimeter, c.net.string(),
                     c.perimeter, c.edges.size(),
                     c.loop.internal_lanes ? fmt::format(" and {} junction lanes", c.loop.segments.size() - c.edges.size())
                                           : ""));
  }
  // One speed rule for jamlab's laws and SUMO's models, on every lane of the loop (junction-
  // internal ones included): robot.speed_limit, which SUMO's models would not reach on a
  // slower lane while jamlab's laws ignore lanes. netconvert's default turning speed makes
  // junction lanes slow (3.9-4.2 m/s on a ring of 60-100 m edges).
  auto refuseSlowLanes = [&](double limit, const std::string& key) {
    const std::initializer_list<std::string_view> deciding = {"robot.speed_limit"};
    for (const network::Segment& segment : c.loop.segments) {
      if (segment.speed >= limit) continue;
      if (!segment.internal) {
        fail("circuit.net", fmt::format("edge '{}' of {} allows {} m/s, less than {} = {} m/s: SUMO's models would "
                                        "keep to the lane and jamlab's laws would not; give the lanes at least {} "
                                        "(scripts/make-ring --speed)",
                                        segment.id, c.net.string(), segment.speed, key, limit, key),
             deciding);
      }
      fail("circuit.net", fmt::format("junction lane '{}' of {} allows {} m/s, less than {} = {} m/s: SUMO's models "
                                      "would keep to the lane and jamlab's laws would not; build the net with "
                                      "netconvert --junctions.limit-turn-speed -1 (or give its lanes at least {})",
                                      segment.lane, c.net.string(), segment.speed, key, limit, key),
           deciding);
    }
  };
  refuseSlowLanes(e.control.speed_limit, "robot.speed_limit");
  for (std::size_t k = 0; k < e.fleets.size(); ++k) {
    refuseSlowLanes(e.fleets[k].parameters.speed_limit, fmt::format("fleet[{}].robot.speed_limit", k));
  }
}

// The fleets against the run: the circuit only, their counts against circuit.robots, which
// vehicles each holds (indices, else the next free ones in declaration order).
template <class Fail>
void validateFleets(Experiment& e, const Origins& origins, Fail fail) {
  if (e.fleets.empty()) return;
  if (e.run.scenario == ScenarioKind::plant) {
    fail("fleet", "the plant holds one type of robot: where a robot stands at a station, where the queue at the initial "
                  "station starts and how far apart robots merge all follow robot.length and d_min of the experiment");
  }
  int total = 0;
  for (const FleetSettings& f : e.fleets) total += f.count;
  if (origins.count("circuit.robots") > 0 && e.circuit.robots != total) {
    fail("circuit.robots", fmt::format("is {}, but the fleets' counts sum to {} (leave circuit.robots out with [[fleet]])",
                                       e.circuit.robots, total));
  }
  e.circuit.robots = total;
  if (e.circuit.placement == Placement::queue) {
    fail("circuit.placement", "queue does not take [[fleet]] groups; place them even or as a list");
  }
  std::vector<int> owner(static_cast<std::size_t>(total), -1);
  for (std::size_t k = 0; k < e.fleets.size(); ++k) {
    for (int index : e.fleets[k].indices) {
      if (index < 0 || index >= total) {
        fail(fmt::format("fleet[{}].indices", k),
             fmt::format("vehicle {} is not among the fleets' {} vehicles (they count from 0)", index, total));
      }
      int& taken = owner[static_cast<std::size_t>(index)];
      if (taken >= 0) fail(fmt::format("fleet[{}].indices", k), fmt::format("vehicle {} is in fleet[{}] already", index, taken));
      taken = static_cast<int>(k);
    }
  }
  std::size_t next = 0;
  for (std::size_t k = 0; k < e.fleets.size(); ++k) {
    if (!e.fleets[k].indices.empty()) continue;
    for (int n = 0; n < e.fleets[k].count; ++n) {
      while (owner[next] >= 0) ++next;
      owner[next] = static_cast<int>(k);
    }
  }
  for (auto& fleet : e.fleets) fleet.members.clear();
  for (std::size_t i = 0; i < owner.size(); ++i) e.fleets[static_cast<std::size_t>(owner[i])].members.push_back(static_cast<int>(i));
}

// With fleets, vehicles differ in length and d_min: each must stand at least its own d_min
// behind the back of the vehicle ahead at the start.
template <class Fail>
void checkFleetsFit(const Experiment& e, Fail fail) {
  const auto& c = e.circuit;
  std::vector<double> length(static_cast<std::size_t>(c.robots)), d_min(length.size());
  double needed = 0.0;
  for (const FleetSettings& f : e.fleets) {
    for (int i : f.members) {
      length[static_cast<std::size_t>(i)] = f.robot.length;
      d_min[static_cast<std::size_t>(i)] = f.parameters.min_safety_distance;
      needed += f.robot.length + f.parameters.min_safety_distance;
    }
  }
  if (needed > c.perimeter + 1e-9) {
    fail("fleet", fmt::format("the fleets' {} vehicles need {} m at rest (each its robot.length + "
                              "robot.min_safety_distance), more than the {} m loop",
                              c.robots, needed, c.perimeter));
  }
  const auto n = length.size();
  if (n < 2) return;
  if (c.placement == Placement::even) {
    const double spacing = c.perimeter / static_cast<double>(n) - 2.0 * c.placement_jitter;
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t ahead = (k + 1) % n;  // the even placement puts vehicle k + 1 ahead of k
      if (spacing - length[ahead] < d_min[k] - 1e-9) {
        fail("circuit.robots", fmt::format("evenly placed, vehicle {} stands {} m behind vehicle {} ({} m long), less "
                                           "than its d_min = {} m",
                                           k, spacing - length[ahead], ahead, length[ahead], d_min[k]));
      }
    }
  } else {
    std::vector<std::size_t> order(n);
    for (std::size_t k = 0; k < n; ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return c.positions[a] < c.positions[b]; });
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t self = order[k], ahead = order[(k + 1) % n];
      const double gap = std::fmod(c.positions[ahead] - c.positions[self] + c.perimeter, c.perimeter) - length[ahead];
      if (gap < d_min[self] - 1e-9) {
        fail("circuit.positions", fmt::format("vehicle {} at {} m stands {} m behind vehicle {}, less than its d_min = {} m",
                                              self, c.positions[self], gap, ahead, d_min[self]));
      }
    }
  }
}

// The perturbation brakes one of the scenario's `robots`, within the run.
template <class Fail>
void validatePerturbation(const Experiment& e, int robots, Fail fail) {
  if (e.perturbation.duration > 0.0 && e.perturbation.robot >= robots) {
    fail("perturbation.robot", fmt::format("there is no robot {} among {} (robots count from 0)", e.perturbation.robot, robots));
  }
  if (e.perturbation.duration >= e.run.stall_time) {
    fail("stall_time", fmt::format("must be longer than perturbation.duration = {} s, or the braking reads as a deadlock",
                                   e.perturbation.duration));
  }
  if (e.perturbation.duration > 0.0 && e.perturbation.start >= e.run.max_time) {
    fail("perturbation.start", fmt::format("{} s is not before max_time = {} s", e.perturbation.start, e.run.max_time));
  }
}

template <class Fail>
void validateCircuit(Experiment& e, const Origins& origins, Fail fail) {
  const auto& c = e.circuit;
  const double d_min = e.control.min_safety_distance;
  for (std::size_t k = 0; k < c.edges.size(); ++k) {
    for (std::size_t j = 0; j < k; ++j) {
      if (c.edges[j] == c.edges[k]) fail("circuit.edges", fmt::format("lists edge '{}' twice", c.edges[k]));
    }
  }
  resolveLoop(e, origins, fail);
  if (e.fleets.empty()) requireRobotsFit(e, fail, "circuit.robots", c.robots, c.perimeter);
  if (c.placement_jitter > 0.0 && c.placement != Placement::even) {
    fail("circuit.placement_jitter", fmt::format("applies to the even placement only, not to '{}'", placementName(c.placement)));
  }
  switch (c.placement) {
    case Placement::even: {
      // Two neighbours displaced towards each other by the full jitter must still stand d_min apart.
      const double closest = c.perimeter / static_cast<double>(c.robots) - e.robot.length - 2.0 * c.placement_jitter;
      if (e.fleets.empty() && c.robots > 1 && c.placement_jitter > 0.0 && closest < d_min - 1e-9) {
        fail("circuit.placement_jitter", fmt::format("{} m could bring two of {} robots to a gap of {} m, less than "
                                                     "d_min = {} m",
                                                     c.placement_jitter, c.robots, closest, d_min));
      }
      break;
    }
    case Placement::queue: {
      if (c.queue_gap < d_min) fail("circuit.queue_gap", fmt::format("must be at least d_min = {} m, got {}", d_min, c.queue_gap));
      if (c.queue_head >= c.perimeter) fail("circuit.queue_head", fmt::format("must lie on the loop [0, {})", c.perimeter));
      // The queue's tail must not reach round the loop to within d_min of its head.
      const double tail_to_head = c.perimeter - static_cast<double>(c.robots) * (e.robot.length + c.queue_gap) + c.queue_gap;
      if (c.robots > 1 && tail_to_head < d_min - 1e-9) {
        fail("circuit.queue_gap", fmt::format("a queue of {} robots at {} m gaps leaves {} m from its tail round to its "
                                              "head, less than d_min = {} m",
                                              c.robots, c.queue_gap, tail_to_head, d_min));
      }
      break;
    }
    case Placement::insert: {
      if (!e.fleets.empty()) fail("circuit.placement", "insert does not take [[fleet]] groups; place them even or as a list");
      if (c.insert_position >= c.perimeter) {
        fail("circuit.insert_position", fmt::format("must lie on the loop [0, {})", c.perimeter));
      }
      const double gap = insertGap(e);
      if (gap < d_min - 1e-9) fail("circuit.insert_gap", fmt::format("must be at least d_min = {} m, got {}", d_min, gap));
      // The last robot enters with the gap free on both sides: every robot then holds its
      // length and the gap's bumper part.
      const double bumper_gap = e.control.inter_robot_distance == control::InterRobotDistance::centre ? gap - e.robot.length : gap;
      const double needs = static_cast<double>(c.robots) * (e.robot.length + bumper_gap);
      if (c.robots > 1 && needs > c.perimeter + 1e-9) {
        fail("circuit.insert_gap", fmt::format("{} robots of {} m entering {} m apart need {} m, more than the {} m loop",
                                               c.robots, e.robot.length, gap, needs, c.perimeter));
      }
      break;
    }
    case Placement::list: {
      if (static_cast<int>(c.positions.size()) != c.robots) {
        fail("circuit.positions", fmt::format("lists {} positions for {} robots", c.positions.size(), c.robots));
      }
      for (double s : c.positions) {
        if (s >= c.perimeter) fail("circuit.positions", fmt::format("position {} lies off the loop [0, {})", s, c.perimeter));
      }
      std::vector<double> sorted = c.positions;
      std::sort(sorted.begin(), sorted.end());
      for (std::size_t k = 0; k < sorted.size() && sorted.size() > 1 && e.fleets.empty(); ++k) {
        const double ahead = k + 1 < sorted.size() ? sorted[k + 1] - sorted[k] : sorted[0] + c.perimeter - sorted[k];
        if (ahead - e.robot.length < d_min - 1e-9) {
          fail("circuit.positions", fmt::format("robots at {} m and {} m are closer than d_min = {} m", sorted[k],
                                                k + 1 < sorted.size() ? sorted[k + 1] : sorted[0], d_min));
        }
      }
      break;
    }
  }
  if (!e.fleets.empty()) checkFleetsFit(e, fail);
  validatePerturbation(e, c.robots, fail);
}

// SUMO's models drive by themselves; the perturbation takes a robot over through libsumo
// for its duration and hands it back. Speed noise belongs to jamlab's free-driving mode,
// which SUMO's models do not have.
template <class Fail>
void validateSumoModel(const Experiment& e, Fail fail) {
  if (e.run.scenario == ScenarioKind::plant) {
    fail("control", "the plant's merges are jamlab's own (its net has no junction logic), so SUMO's models would drive "
                    "through them, and its stations need a law that brakes to stop on them");
  }
  if (e.noise.sigma > 0.0) {
    fail("noise.sigma", "applies to jamlab's controls only (their free-driving mode 3); for SUMO's Krauss model use "
                        "sumo.sigma, or seed a jam in any model with [perturbation]");
  }
  if (e.robot.sensing_delay > 0.0) fail("robot.sensing_delay", "applies to jamlab's controls only");
  if (!std::isinf(e.robot.max_deceleration)) fail("robot.max_deceleration", "applies to jamlab's controls only");
  if (!std::isinf(e.control.sensing_range)) fail("robot.sensing_range", "applies to jamlab's controls only");
  const control::RobotBehaviourParameters& b = e.behaviour;
  const std::pair<std::string_view, bool> behaviours[] = {
      {"robot.restart_wait", b.restart_wait > 0.0},         {"robot.restart_probability", b.restart_probability > 0.0},
      {"noise.braking_probability", b.braking_probability > 0.0}, {"robot.release_delay", b.release_delay > 0.0},
      {"robot.protective_stop_dwell", b.protective_stop_dwell > 0.0}, {"robot.actuation_delay", b.actuation_delay > 0.0}};
  for (const auto& [key, on] : behaviours) {
    if (on) fail(key, "applies to jamlab's controls only");
  }
}

template <class Fail>
void validatePlant(const Experiment& e, Fail fail) {
  if (e.circuit.placement == Placement::insert) {
    fail("circuit.placement", "insert is for the circuit; the plant's robots start queued at the initial station and "
                              "leave it one by one with their tasks");
  }
  requireRobotsFit(e, fail, "plant.robots", e.plant.robots, kPlantMainLoop);
  validatePerturbation(e, e.plant.robots, fail);
  if (e.control.trigger == control::DamperTrigger::stopped_ahead) {
    fail("damper.trigger", "stopped_ahead is for the circuit only (the plant senses no path to the first stopped robot ahead)");
  }
  requireReadable(fail, "plant.net", e.plant.net);
  requireReadable(fail, "plant.stations_file", e.plant.stations);
}

void validate(Experiment& e, const Origins& origins) {
  // A check across keys names where the deciding one was set: a `--set` of `key` or of a
  // `related` key (the last word, so the likelier cause) before the file that set `key`.
  auto fail = [&](std::string_view key, const std::string& problem,
                  std::initializer_list<std::string_view> related = {}) {
    const auto set_at = origins.find(key);
    std::string where = set_at != origins.end() ? set_at->second : e.source.string();
    for (std::string_view other : related) {
      const auto other_at = origins.find(other);
      if (where.find(" (--set ") == std::string::npos && other_at != origins.end() &&
          other_at->second.find(" (--set ") != std::string::npos) {
        where = other_at->second;
      }
    }
    throw InputError(fmt::format("{}: {}: {}", where, key, problem));
  };
  if (e.control.acceleration.accelerations.size() != e.control.acceleration.band_speeds.size() + 1) {
    fail("robot.accelerations", fmt::format("needs one more entry than robot.acceleration_band_speeds ({}), got {}",
                                            e.control.acceleration.band_speeds.size(),
                                            e.control.acceleration.accelerations.size()));
  }
  if (!e.control.acceleration.band_speeds.empty() && e.control.acceleration.band_speeds.back() >= e.control.speed_limit) {
    fail("robot.acceleration_band_speeds", "must all lie below robot.speed_limit", {"robot.speed_limit"});
  }
  if (e.output.trajectory_until < e.output.trajectory_from) {
    fail("output.trajectory_until", "must not come before output.trajectory_from", {"output.trajectory_from"});
  }
  if (e.output.trajectory && e.output.trajectory_from > e.run.max_time) {
    fail("output.trajectory_from",
         fmt::format("{} s lies after max_time = {} s, so no row would be written", e.output.trajectory_from, e.run.max_time),
         {"max_time"});
  }
  const std::pair<std::string_view, double> durations_in_steps[] = {{"robot.sensing_delay", e.robot.sensing_delay},
                                                                     {"robot.restart_wait", e.behaviour.restart_wait},
                                                                     {"robot.release_delay", e.behaviour.release_delay},
                                                                     {"robot.protective_stop_dwell",
                                                                      e.behaviour.protective_stop_dwell},
                                                                     {"robot.actuation_delay", e.behaviour.actuation_delay}};
  for (const auto& [key, seconds] : durations_in_steps) {
    const double steps = seconds / e.run.step_length;
    if (std::abs(steps - std::round(steps)) > 1e-9) {
      fail(key, fmt::format("must be a whole number of steps of {} s, got {}", e.run.step_length, seconds),
           {"step_length"});
    }
  }
  // The dwell's reading and spread shape a dwell; without one they would be silently inert.
  if (e.behaviour.protective_stop_dwell == 0.0) {
    if (e.behaviour.protective_stop != control::ProtectiveStop::safety_modes) {
      fail("robot.protective_stop", "needs robot.protective_stop_dwell > 0 (there is no dwell to assign)");
    }
    if (e.behaviour.protective_stop_dwell_spread > 0.0) {
      fail("robot.protective_stop_dwell_spread", "needs robot.protective_stop_dwell > 0 (there is no dwell to spread)");
    }
  }
  if (e.control.inter_robot_distance == control::InterRobotDistance::centre &&
      !(e.robot.length < e.control.min_safety_distance)) {
    fail("robot.inter_robot_distance",
         fmt::format("centre needs robot.length ({} m) below robot.min_safety_distance ({} m), or robots could touch "
                     "before mode 1 brakes",
                     e.robot.length, e.control.min_safety_distance),
         {"robot.length", "robot.min_safety_distance"});
  }
  if (!std::isinf(e.control.sensing_range)) {
    if (e.control.sensing_range < e.control.min_safety_distance) {
      fail("robot.sensing_range", fmt::format("{} m lies below robot.min_safety_distance ({} m): mode 1 could never see "
                                              "the robot it must brake for",
                                              e.control.sensing_range, e.control.min_safety_distance));
    }
    // Only the built-in laws read it; a user law gets the observations as sensed.
    const auto user_law = [](const LawChoice& c) {
      return c.kind == LawChoice::Kind::plugin || c.kind == LawChoice::Kind::python;
    };
    const bool any_user_law = e.fleets.empty() ? user_law(e.run.control)
                                               : std::any_of(e.fleets.begin(), e.fleets.end(),
                                                             [&](const FleetSettings& f) { return user_law(f.control); });
    if (any_user_law) fail("robot.sensing_range", "applies to jamlab's built-in laws (previous, acc1, acc2) only");
  }
  if (!e.run.control.parameters.empty() && takesNoParameters(e.run.control)) {
    const auto control_at = origins.find("control");
    const bool law_by_override = std::any_of(origins.begin(), origins.end(), [](const auto& origin) {
      return origin.first.rfind(kLawParameterPrefix, 0) == 0 && byOverride(origin.second);
    });
    if (control_at != origins.end() && byOverride(control_at->second) && !law_by_override) {
      leaveOutLawTable(e.run.control);
    } else {
      fail("law." + e.run.control.parameters.begin()->first,
           fmt::format("the control {} takes no [law] parameters (only a user law does)", controlName(e.run)));
    }
  }
  validateFleets(e, origins, fail);
  // SUMO's models alone: the settings of jamlab's laws would do nothing.
  const bool law_driven = e.fleets.empty() ? !e.run.control.drivenBySumo()
                                           : std::any_of(e.fleets.begin(), e.fleets.end(),
                                                         [](const FleetSettings& f) { return f.lawDriven(); });
  if (!law_driven) validateSumoModel(e, fail);
  if (e.run.scenario == ScenarioKind::plant) {
    validatePlant(e, fail);
  } else {
    validateCircuit(e, origins, fail);
  }
}

}  // namespace

Experiment loadExperiment(const fs::path& file, const std::vector<std::string>& overrides, const fs::path& override_base) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) {
    throw InputError(fmt::format("{}: no such experiment file", file.string()));
  }
  std::ifstream in(file, std::ios::binary);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  if (!in && !in.eof()) throw InputError(fmt::format("{}: cannot read the experiment file", file.string()));
  return loadExperimentText(text, file, overrides, override_base);
}

Experiment loadExperimentText(std::string_view text, const fs::path& file, const std::vector<std::string>& overrides,
                              const fs::path& override_base) {
  Experiment e;
  e.source = file;
  e.name = file.stem().string();
  e.circuit.net = fs::path(JAMLAB_DATA_DIR) / "net" / "circuit.net.xml";
  e.plant.net = fs::path(JAMLAB_DATA_DIR) / "net" / "plant.net.xml";
  e.plant.stations = fs::path(JAMLAB_DATA_DIR) / "additional" / "plant.add.xml";

  const toml::table table = parseToml(text, file);
  const Origin from_file{file.string(), file.parent_path()};
  Origins origins;
  std::vector<fs::path> chain{fs::absolute(file).lexically_normal()};
  FleetInput fleets;
  applyFile(table, from_file, e, origins, chain, fleets);

  for (const std::string& assignment : overrides) {
    const Origin from_override{fmt::format("{} (--set {})", file.string(), assignment),
                               override_base.empty() ? fs::current_path() : fs::absolute(override_base)};
    const toml::table override_table = parseOverride(assignment, from_override);
    for (const auto& [key, node] : override_table) {
      const std::string name(key.str());
      if (node.is_table()) {
        throw InputError(fmt::format("{}: {}: a table cannot be set", from_override.where, name));
      }
      if (name.rfind(kFleetPrefix, 0) == 0) {
        const std::string rest = name.substr(kFleetPrefix.size());
        const auto dot = rest.find('.');
        if (dot == std::string::npos || dot == 0 || dot + 1 == rest.size()) {
          throw InputError(fmt::format("{}: {}: expected fleet.<name>.<key>", from_override.where, name));
        }
        toml::table value;
        value.insert("v", node);
        fleets.overrides.push_back({rest.substr(0, dot), rest.substr(dot + 1), std::move(value), from_override});
        continue;
      }
      applyKey(name, Value(node, from_override, name), from_override, e);
      origins[name] = from_override.where;
    }
  }
  e.control.robot_length = e.robot.length;  // the law's centre-to-centre reading needs it
  readFleets(fleets, e);
  validate(e, origins);
  return e;
}

const char* sumoOutputOption(std::string_view name) {
  for (const SumoOutput& output : kSumoOutputs) {
    if (output.name == name) return output.option;
  }
  return nullptr;
}

std::vector<std::string_view> sumoOutputNames() {
  std::vector<std::string_view> names;
  for (const SumoOutput& output : kSumoOutputs) names.push_back(output.name);
  return names;
}

std::string_view scenarioName(ScenarioKind kind) { return kind == ScenarioKind::plant ? "plant" : "circuit"; }

std::string controlName(const RunSettings& run) {
  return run.control.name();
}

// "law.v_des, law.max_accel left out: control acc1, named by an override, takes no [law] parameters"
std::string leftOutWarning(const LawChoice& control) {
  std::vector<std::string> keys;
  for (const std::string& name : control.left_out) keys.push_back(std::string(kLawParameterPrefix) + name);
  return fmt::format("{} left out: control {}, named by an override, takes no [law] parameters (the file's are for "
                     "its own control)",
                     fmt::join(keys, ", "), control.name());
}

std::vector<std::string> ineffectiveSettings(const Experiment& e) {
  std::vector<std::string> warnings;
  if (e.fleets.empty() && !e.run.control.left_out.empty()) warnings.push_back(leftOutWarning(e.run.control));
  for (const FleetSettings& f : e.fleets) {
    if (!f.control.left_out.empty()) warnings.push_back(fmt::format("fleet {}: {}", f.name, leftOutWarning(f.control)));
  }
  // A top-level sumo.sigma is every fleet's default: it does nothing only if no fleet that
  // takes it is driven by Krauss. A fleet's own sumo.sigma is its alone.
  bool top_level_sigma_used = false;
  for (const FleetSettings& f : e.fleets) {
    const LawChoice* model = f.sumoModelAtStart();
    const bool krauss = model && model->sumo_model == "Krauss";
    if (f.sumo_sigma == e.run.sumo_sigma) {
      top_level_sigma_used = top_level_sigma_used || krauss;
    } else if (f.sumo_sigma > 0.0 && !krauss) {
      warnings.push_back(fmt::format("fleet {}: sumo.sigma = {} does nothing: {} (only SUMO's Krauss uses sigma)", f.name,
                                     f.sumo_sigma, model ? "its SUMO model is " + model->sumo_model : "a jamlab law drives it"));
    }
  }
  if (!e.fleets.empty()) {
    if (e.run.sumo_sigma > 0.0 && !top_level_sigma_used) {
      warnings.push_back(fmt::format("sumo.sigma = {} does nothing: no fleet that takes it is driven by SUMO's Krauss "
                                     "(only Krauss uses sigma)",
                                     e.run.sumo_sigma));
    }
    return warnings;
  }
  // Of the models jamlab offers, only Krauss has SUMO's driver imperfection.
  if (e.run.sumo_sigma > 0.0 && e.run.control.sumo_model != "Krauss") {
    warnings.push_back(!e.run.control.drivenBySumo()
                           ? fmt::format("sumo.sigma = {} does nothing: jamlab's law {} drives, not SUMO's model "
                                         "(noise.sigma is the laws' speed noise)",
                                         e.run.sumo_sigma, controlName(e.run))
                           : fmt::format("sumo.sigma = {} does nothing: SUMO's {} model has no driver imperfection "
                                         "(only Krauss uses sigma); the run is noise-free",
                                         e.run.sumo_sigma, e.run.control.sumo_model));
  }
  return warnings;
}

nlohmann::ordered_json resolvedConfiguration(const Experiment& experiment) {
  nlohmann::ordered_json json;
  for (const Binding& b : bindings()) {
    nlohmann::ordered_json* target = &json;
    std::string_view rest = b.key;
    for (auto dot = rest.find('.'); dot != std::string_view::npos; dot = rest.find('.')) {
      target = &(*target)[std::string(rest.substr(0, dot))];
      rest.remove_prefix(dot + 1);
    }
    (*target)[std::string(rest)] = b.write(experiment);
  }
  json["sumo"]["parameters"] = experiment.run.sumo_parameters;
  if (!experiment.fleets.empty()) {
    // What drove each group is its fleet's control; the top-level one drives nothing.
    json.erase("control");
  } else {
    for (const auto& [name, value] : experiment.run.control.parameters) json["law"][name] = toJson(value);  // inf as "inf"
    recordUserLaw(experiment.run.control, json);
  }
  for (const FleetSettings& f : experiment.fleets) {
    nlohmann::ordered_json fleet;
    fleet["name"] = f.name;
    fleet["count"] = f.count;
    fleet["control"] = f.control.name();
    if (f.human_until > 0.0) {
      fleet["human_until"] = f.human_until;
      fleet["human_model"] = f.human_model.name();
    }
    fleet["indices"] = f.members;
    // Its vehicle and law settings as the experiment's keys write them.
    const Experiment settings = fleetExperiment(experiment, f);
    const nlohmann::ordered_json all = resolvedConfiguration([&] {
      Experiment bare = settings;
      bare.fleets.clear();
      return bare;
    }());
    for (const Binding& b : bindings()) {
      if (b.key == "sumo.sigma" || (fleetMaySet(b.key) && b.key.rfind("sumo.", 0) != 0)) {
        const auto dot = b.key.find('.');
        fleet[std::string(b.key.substr(0, dot))][std::string(b.key.substr(dot + 1))] =
            all[std::string(b.key.substr(0, dot))][std::string(b.key.substr(dot + 1))];
      }
    }
    fleet["sumo"]["parameters"] = f.sumo_parameters;
    for (const auto& [name, value] : f.control.parameters) fleet["law"][name] = toJson(value);
    recordUserLaw(f.control, fleet);
    json["fleet"].push_back(std::move(fleet));
  }
  return json;
}

Experiment fleetExperiment(const Experiment& experiment, const FleetSettings& fleet) {
  Experiment settings = experiment;
  settings.run.control = fleet.control;
  settings.run.sumo_sigma = fleet.sumo_sigma;
  settings.run.sumo_parameters = fleet.sumo_parameters;
  settings.robot = fleet.robot;
  settings.control = fleet.parameters;
  return settings;
}

const LawChoice* FleetSettings::sumoModelAtStart() const {
  if (human_until > 0.0) return &human_model;
  return control.drivenBySumo() ? &control : nullptr;
}

}  // namespace jamlab::config
