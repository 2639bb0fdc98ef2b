#pragma once
// What the loader's parts share: read_experiment.cpp reads the files and overrides into what
// the user wrote (ExperimentSpec), fleets.cpp its [[fleet]] tables; resolve.cpp turns it
// into the resolved experiment, through checks.cpp's checks across keys, which decide on the
// way what later checks read: the fleets' members and the robot count (fleets.cpp), the
// circuit's loop (resolve.cpp), the robots' places (placement.cpp); then the laws as the run
// takes them (resolve.cpp). Internal to the loader.

#include <filesystem>
#include <functional>
#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "config/experiment.hpp"
#include "config/toml_value.hpp"

namespace jamlab::config {

// Where each key set so far was last set, so that a check across keys names the override
// that set a key rather than the file.
using Origins = std::map<std::string, std::string, std::less<>>;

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

// Each [[fleet]] table, then the overrides of it, over a copy of the experiment's settings.
void readFleets(const FleetInput& input, const Origins& origins, ExperimentSpec& e);

// Whether `where`, as an Origin names it, is an override (`--set`, a sweep's axis or [set])
// rather than a file.
bool byOverride(std::string_view where);

// Whether overrides named a control and gave keys of its [law] table: of the experiment
// (`prefix` empty) or of a fleet (`prefix` "fleet.<name>.", as `--set` names its keys).
struct LawOverrides {
  bool control = false;
  bool law = false;
};
LawOverrides lawOverrides(const Origins& origins, std::string_view prefix);

// The [law] table of a control that takes none (a built-in law, a SUMO model). The table goes
// with the files' control: where an override named this control and no override gave a [law]
// key, the table is left out (ResolvedLaw::left_out, warned by ineffectiveSettings; resolve.cpp)
// so a user law and another control can be swept over one file. Otherwise lawTableProblem
// gives the refusal: the [law] key at fault and the problem.
bool leavesOutLawTable(const LawChoice& control, LawOverrides overrides);
std::optional<std::pair<std::string, std::string>> lawTableProblem(const LawChoice& control, LawOverrides overrides);

// A failed check across keys: InputError "<where>: <key>: <problem>", where naming where the
// deciding key was set: a `--set` of `key` or of a `related` key (the last word, so the
// likelier cause) before the file that set `key`.
class KeyFailure {
 public:
  KeyFailure(const std::filesystem::path& source, const Origins& origins) : source_(source), origins_(origins) {}
  [[noreturn]] void operator()(std::string_view key, const std::string& problem,
                               std::initializer_list<std::string_view> related = {}) const;
  bool wasSet(std::string_view key) const { return origins_.count(key) > 0; }

 private:
  const std::filesystem::path& source_;
  const Origins& origins_;
};

// A check across keys that failed: the key at fault, the problem, and the key that decided
// it with `key` (empty: none).
struct KeyProblem {
  std::string_view key;
  std::string problem;
  std::string_view related;
};

// The acceleration profile's rule (IV-A) for a vehicle's parameters, the experiment's or a
// fleet's: one more acceleration than band speeds (control::AccelerationProfile::wellFormed),
// every band below robot.speed_limit.
std::optional<KeyProblem> accelerationProfileProblem(const control::ControlParameters& parameters);

// What the user wrote, checked across keys and resolved (loadExperimentText ends here).
Experiment resolve(ExperimentSpec spec, const Origins& origins);

// Every check across keys, in the order the loader has always made them, and what they
// resolve for the checks after them: the fleets' members and the robot count, the circuit's loop.
void validate(Experiment& e, const Origins& origins);

// The fleets against the run (the circuit only, their counts against circuit.robots) and
// which vehicles each holds (indices, else the next free ones in declaration order): the
// fleets' members and the robot count of the resolved experiment.
void assignFleetMembers(Experiment& e, const KeyFailure& fail);

// Robots queued at rest, d_min apart, must fit on a loop of `loop` m (placement.cpp).
void requireRobotsFit(const Experiment& e, const KeyFailure& fail, std::string_view key, int robots, double loop);

// The placement's rules before the robots are placed: each placement's own, and with
// fleets each vehicle at least its own d_min behind the back of the one ahead.
void checkPlacement(const Experiment& e, const KeyFailure& fail);

// The robots' front-bumper positions at the start [m]; a robot SUMO cannot insert there (a
// junction lane) or robots closer than d_min on the loop's edges alone fail.
std::vector<double> placeRobots(const Experiment& e, const KeyFailure& fail);

// The circuit's loop read from its net (Experiment::loop), its length checked against
// circuit.perimeter and its lanes' speeds against the robots'.
void resolveLoop(Experiment& e, const KeyFailure& fail);

}  // namespace jamlab::config
