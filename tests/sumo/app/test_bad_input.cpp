// Bad input as a user meets it through `jamlab run`: every case gives exactly one line on
// stderr naming the file, the key and the problem, exit status 2, and neither the run
// directory nor its .partial sibling.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "support/jamlab_binary.hpp"

namespace jamlab {
namespace {

using namespace jamlab::testing;

struct BadInput {
  const char* name;
  const char* file_text;  // written to {dir}/exp.toml
  const char* arguments;  // after `run {file} --out {dir}/run`, through the shell
  const char* message;    // all of stderr after "jamlab: error: "; see expand()
  const char* experiment = "{file}";  // the experiment argument
};

void PrintTo(const BadInput& bad, std::ostream* out) { *out << bad.name; }

// {file}: the experiment file, {dir}: the test's directory (which holds an empty
// directory sub/), {net}: the checkout's network, {src}: the checkout.
std::string expand(std::string text, const ScratchDirectory& dir) {
  const std::pair<std::string, std::string> substitutions[] = {
      {"{file}", (dir / "exp.toml").string()},
      {"{dir}", dir.path().string()},
      {"{net}", std::string(JAMLAB_SOURCE_DIR) + "/net/circuit.net.xml"},
      {"{src}", std::string(JAMLAB_SOURCE_DIR)}};
  for (const auto& [placeholder, value] : substitutions) {
    for (auto at = text.find(placeholder); at != std::string::npos; at = text.find(placeholder, at + value.size())) {
      text.replace(at, placeholder.size(), value);
    }
  }
  return text;
}

class BadInputTable : public ::testing::TestWithParam<BadInput> {};

TEST_P(BadInputTable, OneLineExitTwoNoRunDirectory) {
  const BadInput& bad = GetParam();
  ScratchDirectory dir;
  writeFile(dir / "exp.toml", bad.file_text);
  std::filesystem::create_directory(dir / "sub");
  const auto out = dir / "run";
  const Outcome o =
      runJamlab(dir, "run " + expand(bad.experiment, dir) + " --out " + out.string() + " " + expand(bad.arguments, dir));
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.stderr_text, "jamlab: error: " + expand(bad.message, dir) + "\n");
  EXPECT_EQ(o.stdout_text, "");
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(dir / "run.partial"));
}

// One case per line: name, experiment file, further arguments, the message.
const BadInput kCases[] = {
    // the experiment file itself
    {"missing_experiment_file", "", "", "{dir}/nothing.toml: no such experiment file", "{dir}/nothing.toml"},
    {"experiment_is_a_directory", "", "", "{dir}: no such experiment file", "{dir}"},
    {"syntax_error", "[circuit]\nrobots = = 3\n", "", "{file}:2:10: Error while parsing value: could not determine value type"},
    {"duplicate_key", "seed = 1\nseed = 2\n", "", "{file}:2:8: Error while parsing key-value pair: cannot redefine existing integer 'seed'"},
    // unknown keys
    {"unknown_key_near_one", "[circuit]\nrobot = 3\n", "", "{file}: unknown key 'circuit.robot' (did you mean 'circuit.robots'?)"},
    {"unknown_key_far_from_all", "colour = 3\n", "", "{file}: unknown key 'colour'"},
    {"unknown_key_in_override", "", "--set circuit.lap=3", "{file} (--set circuit.lap=3): unknown key 'circuit.lap' (did you mean 'circuit.laps'?)"},
    {"override_without_value", "", "--set robots", "{file} (--set robots): expected key=value"},
    {"override_sets_a_table", "", "--set 'circuit={robots=3}'", "{file} (--set circuit={robots=3}): circuit: a table cannot be set"},
    // wrong types
    {"string_for_integer", "[circuit]\nrobots = \"many\"\n", "", "{file}: circuit.robots: expected an integer, got a string"},
    {"real_for_integer", "[circuit]\nlaps = 2.5\n", "", "{file}: circuit.laps: expected an integer, got a number"},
    {"boolean_for_number", "step_length = true\n", "", "{file}: step_length: expected a number, got a boolean"},
    {"word_for_boolean", "", "--set allow_collisions=yes", "{file} (--set allow_collisions=yes): allow_collisions: expected true or false, got a string"},
    {"string_for_array", "[circuit]\nedges = \"top\"\n", "", "{file}: circuit.edges: expected an array, got a string"},
    {"string_in_number_array", "[robot]\naccelerations = [0.05, \"fast\", 0.12]\n", "", "{file}: robot.accelerations[1]: expected a number, got a string"},
    {"nan", "[noise]\nsigma = nan\n", "", "{file}: noise.sigma: expected a number, got nan"},
    // bad values
    {"unknown_scenario", "scenario = \"highway\"\n", "", "{file}: scenario: unknown scenario 'highway' (known: circuit, plant)"},
    {"unknown_control", "control = \"mpc\"\n", "", "{file}: control: unknown control 'mpc' (known: previous, acc1, acc2, sumo:<model>, plugin:<file>, python:<file.py>:<class>)"},
    {"unknown_control_in_override", "", "--set control=pid", "{file} (--set control=pid): control: unknown control 'pid' (known: previous, acc1, acc2, sumo:<model>, plugin:<file>, python:<file.py>:<class>)"},
    {"sumo_parameter_jamlab_sets", "control = \"sumo:IDM\"\n[sumo.parameters]\nminGap = 2.5\n", "", "{file}: sumo.parameters.minGap: jamlab sets this vType attribute itself (set robot.min_safety_distance)"},
    {"sumo_parameter_unknown_to_sumo", "control = \"sumo:IDM\"\n[sumo.parameters]\ndleta = 4\n", "", "{file}: sumo.parameters: SUMO refuses the robots' vehicle type: attribute 'dleta' is not declared for element 'vType'"},
    {"unknown_placement", "[circuit]\nplacement = \"random\"\n", "", "{file}: circuit.placement: unknown placement 'random' (known: even, queue, list, insert)"},
    {"no_robots", "[circuit]\nrobots = 0\n", "", "{file}: circuit.robots: must be at least 1, got 0"},
    {"laps_beyond_int", "[circuit]\nlaps = 3000000000\n", "", "{file}: circuit.laps: is too large, got 3000000000"},
    {"negative_seed", "seed = -1\n", "", "{file}: seed: must not be negative, got -1"},
    {"zero_step", "step_length = 0.0\n", "", "{file}: step_length: must be positive, got 0"},
    {"negative_step_in_override", "", "--set step_length=-1", "{file} (--set step_length=-1): step_length: must be positive, got -1"},
    {"step_finer_than_the_clock", "step_length = 0.005\n", "", "{file}: step_length: must be a multiple of 0.01 s, got 0.005"},
    {"infinite_max_time", "max_time = inf\n", "", "{file}: max_time: must be finite, got inf"},
    {"negative_noise", "", "--set noise.sigma=-0.1", "{file} (--set noise.sigma=-0.1): noise.sigma: must not be negative, got -0.1"},
    {"zero_jam_slow_speed", "[jam]\nslow_speed = 0\n", "", "{file}: jam.slow_speed: must be positive, got 0"},
    {"negative_acceleration", "[robot]\naccelerations = [0.1, -1, 0.2]\n", "", "{file}: robot.accelerations[1]: must be positive, got -1"},
    {"bands_not_increasing", "[robot]\nacceleration_band_speeds = [1.4, 0.7]\n", "", "{file}: robot.acceleration_band_speeds: must be strictly increasing"},
    {"empty_edge_list", "[circuit]\nedges = []\n", "", "{file}: circuit.edges: must list at least one edge"},
    // inconsistent combinations
    {"accelerations_do_not_match_bands", "[robot]\naccelerations = [0.05, 0.08]\n", "", "{file}: robot.accelerations: needs one more entry than robot.acceleration_band_speeds (2), got 2"},
    {"band_above_speed_limit", "", "--set robot.speed_limit=1.0", "{file} (--set robot.speed_limit=1.0): robot.acceleration_band_speeds: must all lie below robot.speed_limit"},
    {"too_many_robots_for_d_min", "", "--set circuit.robots=40", "{file} (--set circuit.robots=40): circuit.robots: 40 robots of 0.5 m do not fit on the 120 m loop at d_min = 3 m (at most 34)"},
    {"queue_gap_below_d_min", "[circuit]\nplacement = \"queue\"\nqueue_gap = 2.0\n", "", "{file}: circuit.queue_gap: must be at least d_min = 3 m, got 2"},
    {"queue_wraps_onto_its_head", "[circuit]\nplacement = \"queue\"\nqueue_gap = 10.0\n", "", "{file}: circuit.queue_gap: a queue of 20 robots at 10 m gaps leaves -80 m from its tail round to its head, less than d_min = 3 m"},
    {"queue_head_off_the_loop", "[circuit]\nplacement = \"queue\"\nqueue_head = 120.0\n", "", "{file}: circuit.queue_head: must lie on the loop [0, 120)"},
    {"positions_fewer_than_robots", "[circuit]\nrobots = 2\nplacement = \"list\"\npositions = [0]\n", "", "{file}: circuit.positions: lists 1 positions for 2 robots"},
    {"positions_closer_than_d_min", "[circuit]\nrobots = 2\nplacement = \"list\"\npositions = [0, 3]\n", "", "{file}: circuit.positions: robots at 0 m and 3 m are closer than d_min = 3 m"},
    {"position_off_the_loop", "[circuit]\nrobots = 2\nplacement = \"list\"\npositions = [0, 130]\n", "", "{file}: circuit.positions: position 130 lies off the loop [0, 120)"},
    {"perturbed_robot_absent", "[perturbation]\nrobot = 20\nduration = 5\n", "", "{file}: perturbation.robot: there is no robot 20 among 20 (robots count from 0)"},
    {"perturbation_after_max_time", "max_time = 100.0\n[perturbation]\nstart = 200.0\nduration = 10.0\n", "", "{file}: perturbation.start: 200 s is not before max_time = 100 s"},
    {"trajectory_window_after_max_time", "max_time = 100.0\n[output]\ntrajectory_from = 500.0\n", "", "{file}: output.trajectory_from: 500 s lies after max_time = 100 s, so no row would be written"},
    {"trajectory_window_reversed", "[output]\ntrajectory_from = 50.0\ntrajectory_until = 10.0\n", "", "{file}: output.trajectory_until: must not come before output.trajectory_from"},
    {"edge_listed_twice", "[circuit]\nedges = [\"top\", \"right\", \"top\", \"left\"]\n", "", "{file}: circuit.edges: lists edge 'top' twice"},
    // the network
    {"missing_net", "[circuit]\nnet = \"nowhere.net.xml\"\n", "", "{file}: circuit.net: no network file {dir}/nowhere.net.xml"},
    {"missing_net_in_override", "", "--set circuit.net={dir}/absent.net.xml", "{file} (--set circuit.net={dir}/absent.net.xml): circuit.net: no network file {dir}/absent.net.xml"},
    {"net_is_a_directory", "[circuit]\nnet = \"sub\"\n", "", "{file}: circuit.net: {dir}/sub is a directory, not a network file"},
    {"net_is_not_xml", "[circuit]\nnet = \"exp.toml\"\n", "", "{file}: circuit.net: {dir}/exp.toml is not a SUMO network (not XML: Start tag expected, '<' not found)"},
    {"net_is_not_a_sumo_network", "", "--set circuit.net={src}/additional/plant.add.xml", "{file} (--set circuit.net={src}/additional/plant.add.xml): circuit.net: {src}/additional/plant.add.xml is not a SUMO network (no <net> element)"},
    {"edge_not_in_net", "", "--set 'circuit.edges=[\"top\",\"right\",\"bottom\",\"middle\"]'", "{file} (--set circuit.edges=[\"top\",\"right\",\"bottom\",\"middle\"]): circuit.edges: no edge 'middle' in {net}"},
    {"perimeter_differs_from_net", "[circuit]\nperimeter = 100.0\nrobots = 2\n", "", "{file}: circuit.perimeter: is 100 m, but the loop of {net} is 120 m long (4 edges)"},
    // a check across keys names the --set that decided it, not the file that set the other key
    {"cross_key_names_the_set", "[output]\ntrajectory_until = 50.0\n", "--set output.trajectory_from=60",
     "{file} (--set output.trajectory_from=60): output.trajectory_until: must not come before output.trajectory_from"},
    // includes
    {"include_missing", "include = \"ring.toml\"\n", "", "{file}: include: no such file {dir}/ring.toml"},
    {"include_itself", "include = [\"exp.toml\"]\n", "", "{file}: include: {dir}/exp.toml includes itself"},
    {"include_not_a_string", "include = 3\n", "", "{file}: include: expected a string, got an integer"},
    // SUMO's own outputs
    {"unknown_sumo_output", "[output]\nsumo = [\"summary\", \"tripinfos\"]\n", "", "{file}: output.sumo: unknown SUMO output 'tripinfos' (known: summary, tripinfo, vehroute, emission, netstate, full, queue, amitran, lanechange, collision, statistic, link, edgedata, lanedata, battery)"},
    {"fcd_in_sumo_outputs", "[output]\nsumo = [\"fcd\"]\n", "", "{file}: output.sumo: fcd has its own key: set output.fcd = true"},
    {"sumo_output_twice", "[output]\nsumo = [\"summary\", \"summary\"]\n", "", "{file}: output.sumo: lists 'summary' twice"},
    {"lane_slower_than_speed_limit", "", "--set robot.speed_limit=6.0", "{file} (--set robot.speed_limit=6.0): circuit.net: edge 'top' of {net} allows 5 m/s, less than robot.speed_limit = 6 m/s: SUMO's models would keep to the lane and jamlab's laws would not; give the lanes at least robot.speed_limit (scripts/make-ring --speed)"},
    {"edges_do_not_close_a_loop", "[circuit]\nedges = [\"top\", \"right\"]\nrobots = 2\n", "", "{file}: circuit.edges: edge 'right' does not lead on to 'top' in {net}, so the edges do not close a loop"},
    {"edges_out_of_driving_order", "", "--set 'circuit.edges=[\"top\",\"left\",\"bottom\",\"right\"]'", "{file} (--set circuit.edges=[\"top\",\"left\",\"bottom\",\"right\"]): circuit.edges: edge 'top' does not lead on to 'left' in {net}, so the edges do not close a loop"},
};

INSTANTIATE_TEST_SUITE_P(Cases, BadInputTable, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<BadInput>& param) { return std::string(param.param.name); });

// The circuit's net with every `from` replaced by `to`, written as bad.net.xml beside exp.toml.
void writeEditedNet(const ScratchDirectory& dir, const std::string& from, const std::string& to) {
  std::string net = readFile(std::string(JAMLAB_SOURCE_DIR) + "/net/circuit.net.xml");
  ASSERT_NE(net.find(from), std::string::npos);
  for (auto at = net.find(from); at != std::string::npos; at = net.find(from, at + to.size())) {
    net.replace(at, from.size(), to);
  }
  writeFile(dir / "bad.net.xml", net);
  writeFile(dir / "exp.toml", "[circuit]\nnet = \"bad.net.xml\"\n");
}

// One line, exit 2, no run directory.
void expectBadNet(const ScratchDirectory& dir, const std::string& problem) {
  const auto out = dir / "run";
  const Outcome o = runJamlab(dir, "run " + (dir / "exp.toml").string() + " --out " + out.string());
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.stderr_text, "jamlab: error: " + (dir / "exp.toml").string() + ": circuit.net: " + problem + "\n");
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(dir / "run.partial"));
}

// Garbage with a <net> element is a bad network, not a missing edge.
TEST(BadNetwork, GarbageIsNotANetwork) {
  ScratchDirectory dir;
  writeFile(dir / "bad.net.xml", "<net>\n  this is not <a network>\n");
  writeFile(dir / "exp.toml", "[circuit]\nnet = \"bad.net.xml\"\n");
  expectBadNet(dir, (dir / "bad.net.xml").string() + " is not a SUMO network (not XML: Premature end of data in tag a line 2)");
}

// A network that passes the text checks but that SUMO cannot load: an edge priority that is
// no number. SUMO checks the net against its schema first (without, 1.15 half-loads some
// such nets and crashes); it then prints its own errors, so only the last line on stderr is
// jamlab's.
TEST(BadNetwork, MalformedNetIsBadInputNotACrash) {
  ScratchDirectory dir;
  writeEditedNet(dir, "priority=\"-1\"", "priority=\"x\"");
  const auto out = dir / "run";
  const Outcome o = runJamlab(dir, "run " + (dir / "exp.toml").string() + " --out " + out.string());
  EXPECT_EQ(o.status, 2);
  const std::string last_line = "jamlab: error: " + (dir / "exp.toml").string() + ": circuit.net: SUMO cannot load " +
                                (dir / "bad.net.xml").string() + " (Process Error; SUMO's messages above say why)\n";
  ASSERT_GE(o.stderr_text.size(), last_line.size());
  EXPECT_EQ(o.stderr_text.substr(o.stderr_text.size() - last_line.size()), last_line) << o.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_FALSE(std::filesystem::exists(dir / "run.partial"));
}

}  // namespace
}  // namespace jamlab

namespace jamlab {
namespace {

// A lane length that is no number: jamlab reads the lengths itself, so it names the lane.
TEST(BadNetwork, ALaneLengthThatIsNoNumberNamesTheLane) {
  ScratchDirectory dir;
  std::string net = readFile(std::string(JAMLAB_SOURCE_DIR) + "/net/circuit.net.xml");
  const std::string length = "length=\"30.00\" width";
  ASSERT_NE(net.find(length), std::string::npos);
  net.replace(net.find(length), length.size(), "length=\"x\" width");
  writeFile(dir / "bad.net.xml", net);
  writeFile(dir / "exp.toml", "[circuit]\nnet = \"bad.net.xml\"\n");
  const Outcome o = runJamlab(dir, "run " + (dir / "exp.toml").string() + " --out " + (dir / "run").string());
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.stderr_text, "jamlab: error: " + (dir / "exp.toml").string() + ": circuit.net: " +
                               (dir / "bad.net.xml").string() + ": lane 'bottom_0' has no positive length (length=\"x\")\n");
  EXPECT_FALSE(std::filesystem::exists(dir / "run"));
}

}  // namespace
}  // namespace jamlab
