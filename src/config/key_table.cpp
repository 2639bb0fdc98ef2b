#include "config/key_table.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <system_error>

#include "common/errors.hpp"
#include "config/sumo_vocabulary.hpp"
#include "plant/geometry.hpp"

namespace jamlab::config {
namespace fs = std::filesystem;

nlohmann::ordered_json toJson(double x) {
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  return x;
}

std::string_view placementName(Placement p) {
  switch (p) {
    case Placement::even: return "even";
    case Placement::queue: return "queue";
    case Placement::list: return "list";
    case Placement::insert: return "insert";
  }
  return "?";
}

std::string_view insertRoomBehindName(InsertRoomBehind r) { return r == InsertRoomBehind::braking ? "braking" : "gap"; }

void recordUserLaw(const ResolvedLaw& law, nlohmann::ordered_json& json) {
  if (law.kind == LawChoice::Kind::plugin) {
    json["law_library"] = {{"path", law.library.string()}, {"sha256", law.sha256}};
  } else if (law.kind == LawChoice::Kind::python) {
    json["python_law"] = {{"script", law.python_script.string()}, {"class", law.python_class}, {"sha256", law.sha256}};
  }
}

namespace {

bool onCircuit(const Experiment& e) { return e.run.scenario == ScenarioKind::circuit; }

using config::toJson;  // the number's, beside the overloads below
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
nlohmann::ordered_json toJson(control::MovingDamperModes modes) {
  return std::string(control::movingDamperModesName(modes));
}
nlohmann::ordered_json toJson(control::ProtectiveStop stop) { return std::string(control::protectiveStopName(stop)); }
nlohmann::ordered_json toJson(control::DwellFrom from) { return std::string(control::dwellFromName(from)); }
nlohmann::ordered_json toJson(Placement p) { return std::string(placementName(p)); }
nlohmann::ordered_json toJson(InsertRoomBehind r) { return std::string(insertRoomBehindName(r)); }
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

// access: a generic lambda returning a reference to the field, of what the user wrote (read)
// or of the resolved experiment (write); read: converts and checks a Value into its type.
template <class Access, class Read>
Binding bind(std::string_view key, Access access, Read read) {
  return {key, [access, read](const Value& v, ExperimentSpec& e) { access(e) = read(v); },
          [access](const Experiment& e) { return toJson(access(e)); }};
}

// A user law's file (plugin library or Python script; parseLawChoice resolved it against the
// value's origin) must be there when the experiment is loaded; the resolve stage takes its
// digest (ResolvedLaw::sha256). The law itself (ABI, class, parameters) is checked when it is
// made (laws::makeLaw).
void requireUserLawFile(const Value& v, const LawChoice& choice) {
  if (!choice.userLaw()) return;
  const bool plugin = choice.kind == LawChoice::Kind::plugin;
  std::error_code ec;
  if (!fs::is_regular_file(choice.userLawFile(), ec)) {
    v.fail(plugin ? fmt::format("plugin {}: no such law library (build it first: docs/laws.md)", choice.library.string())
                  : fmt::format("python law script {}: no such readable file", choice.python_script.string()));
  }
}

// For "did you mean": the number of one-letter edits from a to b.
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

}  // namespace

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
              [](const Value& v, ExperimentSpec& e) {
                if (const auto problem = parseLawChoice(v.text(), e.run.control, v.base())) v.fail(*problem);
                requireUserLawFile(v, e.run.control);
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

      // Written as the vehicles the circuit holds: with [[fleet]] groups, their counts summed.
      Binding{"circuit.robots",
              [](const Value& v, ExperimentSpec& e) { e.circuit.robots = requireInt(v, v.integer(), 1); },
              [](const Experiment& e) { return toJson(e.fleets.empty() || !onCircuit(e) ? e.circuit.robots : e.robots); }},
      bind("circuit.laps", JAMLAB_FIELD(circuit.laps), [](const Value& v) { return requireInt(v, v.integer(), 1); }),
      bind("circuit.net", JAMLAB_FIELD(circuit.net), [](const Value& v) { return v.path(); }),
      // Written as the loop's edges found in the net, in driving order (on the plant, which
      // reads no circuit net, as written).
      Binding{"circuit.edges",
              [](const Value& v, ExperimentSpec& e) {
                auto edges = v.texts();
                if (edges.empty()) v.fail("must list at least one edge");
                e.circuit.edges = std::move(edges);
              },
              [](const Experiment& e) { return toJson(onCircuit(e) ? e.loop.edges : e.circuit.edges); }},
      // Written as the net's loop length it was checked against (on the plant, its main loop's).
      Binding{"circuit.perimeter", [](const Value& v, ExperimentSpec& e) { e.circuit.perimeter = positiveReal(v); },
              // to 1e-9 m: the sum of the net's lengths (whole cm) carries float noise (343.85999999999996)
              [](const Experiment& e) -> nlohmann::ordered_json {
                return std::round((onCircuit(e) ? e.loop.perimeter : plant::kMainLoopLength) * 1e9) / 1e9;
              }},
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
      Binding{"circuit.insert_gap", [](const Value& v, ExperimentSpec& e) { e.circuit.insert_gap = positiveReal(v); },
              [](const Experiment& e) { return toJson(insertGap(e)); }},
      bind("circuit.insert_position", JAMLAB_FIELD(circuit.insert_position), nonNegativeReal),
      bind("circuit.insert_room_behind", JAMLAB_FIELD(circuit.insert_room_behind),
           [](const Value& v) {
             const std::string s = v.text();
             for (InsertRoomBehind r : {InsertRoomBehind::gap, InsertRoomBehind::braking}) {
               if (s == insertRoomBehindName(r)) return r;
             }
             v.fail(fmt::format("unknown room behind '{}' (known: gap, braking)", s));
           }),

      // Written as the robots the plant holds: with [[fleet]] groups, their counts summed.
      Binding{"plant.robots", [](const Value& v, ExperimentSpec& e) { e.plant.robots = requireInt(v, v.integer(), 1); },
              [](const Experiment& e) { return toJson(e.fleets.empty() || onCircuit(e) ? e.plant.robots : e.robots); }},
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
      bind("robot.protective_stop_dwell_from", JAMLAB_FIELD(behaviour.protective_stop_dwell_from),
           reading(control::parseDwellFrom, "halt, clear")),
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
      bind("damper.moving_modes", JAMLAB_FIELD(control.moving_damper_modes),
           reading(control::parseMovingDamperModes, "mode_three, modes_two_and_three")),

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

void applyKey(const std::string& key, const Value& value, const Origin& origin, ExperimentSpec& e) {
  if (key.rfind(kSumoParameterPrefix, 0) == 0) {
    const std::string attribute = key.substr(kSumoParameterPrefix.size());
    const bool name_ok = !attribute.empty() && std::all_of(attribute.begin(), attribute.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
    });
    if (!name_ok) value.fail("is not a vType attribute name");
    if (const auto reason = vTypeAttributeSetByJamlab(attribute)) {
      value.fail(fmt::format("jamlab sets this vType attribute itself ({})", *reason));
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


bool fleetMaySet(std::string_view key) {
  static constexpr std::string_view kRobotKeys[] = {
      "robot.length",        "robot.speed_limit",          "robot.accelerations",   "robot.acceleration_band_speeds",
      "robot.braking_rate",  "robot.min_safety_distance",  "robot.response_time", "robot.max_deceleration"};
  if (std::find(std::begin(kRobotKeys), std::end(kRobotKeys), key) != std::end(kRobotKeys)) return true;
  if (key == "sumo.sigma" || key.rfind(kSumoParameterPrefix, 0) == 0 || key.rfind(kLawParameterPrefix, 0) == 0) return true;
  return key.rfind("damper.", 0) == 0 && key != "damper.trigger";
}

}  // namespace jamlab::config
