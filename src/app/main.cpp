// jamlab: experiments on congestion of circulating robots, driven through SUMO.
//
//   jamlab run experiments/<name>.toml [--set key=value]... [--out DIR] [--gui [--gui-delay MS]]
//   jamlab sweep experiments/<sweep>.toml [-j N] [--out DIR] [--check]
//   jamlab fit experiments/fit/<study>.toml [--trials N] [-j N] [--out DIR] [--slurm ...]
//   jamlab analyze trajectories.csv [--perimeter M] [--slow-speed V] [--cluster-gap G] [--min-duration T]
//                  [--min-size N] [--braking B] [--from T0] [--until T1] [--json]
//   jamlab --version
//
// Exit status: 0 done; 2 bad input (nothing written); 1 the run failed (its directory
// says why); 128 + the signal's number when SIGINT or SIGTERM stopped it (nothing written),
// or when a fatal signal killed it (<out>.partial/unfinished.txt says how, when, which law).

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include "analysis/jam_metrics.hpp"
#include "app/fit_command.hpp"
#include "app/run_experiment.hpp"
#include "common/crash_report.hpp"
#include "common/errors.hpp"
#include "common/parse_number.hpp"
#include "config/experiment.hpp"
#include "output/summary.hpp"
#include "sumo/session.hpp"
#include "sweep/slurm.hpp"
#include "sweep/sweep.hpp"
#include "sweep/sweep_lock.hpp"

namespace {

namespace fs = std::filesystem;
using namespace jamlab;

// The signal that asked us to stop, 0 while none has. Set by the handler, read between
// steps: a flag is all an async-signal-safe handler may touch.
volatile std::sig_atomic_t interrupt_signal = 0;

extern "C" void onInterrupt(int signal) { interrupt_signal = signal; }

// SA_RESETHAND: a second Ctrl-C kills at once, for a run that no longer gets to its next step.
// SA_RESTART: a step waiting on sumo-gui's socket (--gui) finishes instead of failing with EINTR.
void installInterruptHandlers() {
  struct sigaction action {};
  action.sa_handler = onInterrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND | SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

std::string_view signalName(int signal) { return signal == SIGINT ? "SIGINT" : "SIGTERM"; }

struct RunRequest {
  fs::path experiment;
  std::vector<std::string> overrides;
  fs::path override_base;  // relative paths in overrides: the current directory when empty
  fs::path out;
  sumo::LiveView live_view;
};

int interrupted(const fs::path& destination) {
  fmt::print(stderr, "jamlab: interrupted by {}; nothing written to {}\n", signalName(interrupt_signal),
             destination.string());
  return 128 + interrupt_signal;
}

std::string clockText(double seconds) {
  const auto whole = static_cast<long long>(std::llround(seconds));
  if (whole >= 3600) return fmt::format("{} h {:02} min", whole / 3600, whole % 3600 / 60);
  if (whole >= 60) return fmt::format("{} min {:02} s", whole / 60, whole % 60);
  return fmt::format("{} s", whole);
}

// One progress line on stderr, rewritten in place, when stderr is a terminal; nothing
// otherwise (a pipe, a file, a sweep's worker, whose stderr is its run's log).
app::ProgressReport terminalProgress() {
  if (isatty(STDERR_FILENO) == 0) return {};
  return [](const app::Progress& p) {
    const std::string eta = p.fraction > 0.0 && p.fraction < 1.0
                                ? fmt::format(", ETA {}", clockText(p.wall_time * (1.0 - p.fraction) / p.fraction))
                                : "";
    fmt::print(stderr, "\r\033[Kjamlab: t = {:.0f} s simulated, {} ({:.1f} %), {} wall{}", p.time, p.done,
               100.0 * p.fraction, clockText(p.wall_time), eta);
    std::fflush(stderr);
  };
}

int runCommand(const RunRequest& request) {
  const config::Experiment experiment = config::loadExperiment(request.experiment, request.overrides, request.override_base);
  if (request.live_view.enabled) sumo::checkLiveViewPossible();
  const fs::path destination = request.out.empty() ? fs::path("runs") / experiment.name : request.out;
  if (fs::absolute(destination).string().find(':') != std::string::npos) {
    throw InputError(fmt::format("--out {}: SUMO reads a ':' in a file name as host:port; choose a directory without one",
                                 destination.string()));
  }
  if (interrupt_signal != 0) return interrupted(destination);

  const app::ProgressReport progress = terminalProgress();
  const app::RunOutcome outcome = app::runExperiment(
      experiment, destination, [] { return interrupt_signal != 0; }, request.live_view, progress);
  if (progress) fmt::print(stderr, "\r\033[K");  // the progress line gives way to the result
  if (outcome.status != app::RunStatus::interrupted) {
    for (const std::string& warning : outcome.warnings) fmt::print(stderr, "jamlab: warning: {}\n", warning);
  }
  switch (outcome.status) {
    case app::RunStatus::interrupted: return interrupted(destination);
    case app::RunStatus::failed:
      fmt::print(stderr, "jamlab: run failed: {} (see {})\n", outcome.error, (outcome.directory / "summary.json").string());
      return kExitSimulationError;
    case app::RunStatus::completed: break;
  }
  const bool plant = experiment.run.scenario == config::ScenarioKind::plant;
  const char* time_key = plant ? "operation_time" : "circulating_time";
  const auto& r = outcome.results;
  std::string control = "control " + config::controlName(experiment.run);
  if (!experiment.fleets.empty()) {
    control = "fleets";
    for (const config::FleetSettings& f : experiment.fleets) {
      control += fmt::format("{} {} x{} {}{}", control == "fleets" ? "" : ",", f.name, f.count,
                             f.human_until > 0.0 ? fmt::format("{} then ", f.human_model.name()) : "", f.control.name());
    }
  }
  // A circuit run its duration cut short of its laps has no circulating time: it says how far it got.
  const std::string ended =
      r[time_key].is_null()
          ? fmt::format("cut by its duration at {:.0f} s with {} to {} of {} laps done", r["cut_at"].get<double>(),
                        r["laps"]["min"].get<int>(), r["laps"]["max"].get<int>(), experiment.circuit.laps)
          : fmt::format("{} {:.0f} s", time_key, r[time_key].get<double>());
  fmt::print("{}: {} {} robots, {}: {}, mean velocity {:.3f} m/s, {} collisions, {} teleports "
             "({:.1f} s wall) -> {}\n",
             experiment.name, config::scenarioName(experiment.run.scenario),
             plant ? experiment.plant.robots : experiment.circuit.robots, control, ended, r["mean_velocity"].get<double>(),
             r["collisions"].get<long long>(), r["teleports"].get<long long>(),
             outcome.wall_time, destination.string());
  return 0;
}

// What `jamlab analyze` was told on its command line; unset options come from the run.
struct AnalyzeRequest {
  fs::path trajectory;
  std::optional<double> perimeter;
  std::optional<double> slow_speed;
  std::optional<double> cluster_gap;
  std::optional<double> min_duration;
  std::optional<int> min_size;
  std::optional<double> from;   // s, the window's first time
  std::optional<double> until;  // s, its last
  std::optional<double> braking;
  bool as_json = false;
};

// `jamlab run`, stopping cleanly at the end of a step on SIGINT or SIGTERM.
int runInterruptibly(const RunRequest& request) {
  installInterruptHandlers();
  return runCommand(request);
}

// Runs a command, turning what it throws into its one-line message and exit status.
template <class Command>
int withErrorsReported(Command&& command) {
  try {
    return command();
  } catch (const InputError& e) {
    fmt::print(stderr, "jamlab: error: {}\n", e.what());
    return kExitInputError;
  } catch (const std::exception& e) {
    // SimulationError outside the run itself (writing the summary, committing the
    // directory) and anything unforeseen: a failure, never a crash.
    fmt::print(stderr, "jamlab: failed: {}\n", e.what());
    return kExitSimulationError;
  }
}

// The [jam] table and the loop's perimeter from the summary.json beside a trajectory, if
// there is one (the run's own definition of a jam); the defaults and no perimeter otherwise.
struct RunDefinition {
  analysis::JamParameters jam;
  std::optional<double> perimeter;  // m
};

RunDefinition definitionBeside(const fs::path& trajectory) {
  RunDefinition d;
  std::ifstream in(trajectory.parent_path() / "summary.json");
  if (!in) return d;
  const auto summary = nlohmann::json::parse(in, nullptr, false);
  if (!summary.is_object() || !summary.contains("configuration") || !summary.at("configuration").is_object()) return d;
  const auto& configuration = summary.at("configuration");
  const auto take = [](const nlohmann::json& table, const char* key, auto& field) {
    if (table.is_object() && table.contains(key) && table[key].is_number()) {
      field = table[key].get<std::remove_reference_t<decltype(field)>>();
    }
  };
  const auto circuit = configuration.value("circuit", nlohmann::json());
  if (circuit.is_object() && circuit.contains("perimeter") && circuit["perimeter"].is_number()) {
    d.perimeter = circuit["perimeter"].get<double>();
  }
  const auto jam = configuration.value("jam", nlohmann::json());
  take(jam, "slow_speed", d.jam.slow_speed);
  take(jam, "cluster_gap", d.jam.cluster_gap);
  take(jam, "min_size", d.jam.min_size);
  take(jam, "min_duration", d.jam.min_duration);
  take(jam, "stop_speed", d.jam.stop_speed);
  take(jam, "braking", d.jam.braking);
  return d;
}

int analyzeTrajectory(const AnalyzeRequest& request) {
  const fs::path& trajectory = request.trajectory;
  const RunDefinition beside = definitionBeside(trajectory);
  analysis::JamParameters parameters = beside.jam;
  parameters.slow_speed = request.slow_speed.value_or(parameters.slow_speed);
  parameters.cluster_gap = request.cluster_gap.value_or(parameters.cluster_gap);
  parameters.min_duration = request.min_duration.value_or(parameters.min_duration);
  parameters.min_size = request.min_size.value_or(parameters.min_size);
  parameters.braking = request.braking.value_or(parameters.braking);
  if (request.from && request.until && *request.from > *request.until) {
    throw InputError(fmt::format("--from {} s is after --until {} s", *request.from, *request.until));
  }
  const analysis::Trajectory whole = analysis::readTrajectory(trajectory);
  const std::optional<double> perimeter = request.perimeter ? request.perimeter : beside.perimeter;
  try {
    parameters.perimeter = analysis::checkedPerimeter(
        whole, perimeter, request.perimeter ? "--perimeter" : "circuit.perimeter of the summary.json beside it");
  } catch (const InputError& error) {
    throw InputError(fmt::format("{}: {}", trajectory.string(), error.what()));
  }
  const analysis::Trajectory data = analysis::timeWindow(whole, request.from, request.until);
  if (data.steps.empty()) {
    throw InputError(fmt::format("{}: no rows between {} and {} (the trajectory covers {} to {} s)",
                                 trajectory.string(), request.from ? fmt::format("{} s", *request.from) : "the start",
                                 request.until ? fmt::format("{} s", *request.until) : "the end", whole.times.front(),
                                 whole.times.back()));
  }
  const analysis::JamMetrics m = analysis::analyze(data, parameters);
  const auto groups = analysis::analyzeGroups(data, parameters);
  if (request.as_json) {
    nlohmann::ordered_json json = analysis::toJson(m);
    for (const auto& [group, metrics] : groups) json["groups"][group] = analysis::toJson(metrics);
    fmt::print("{}\n", json.dump(2));
    return 0;
  }
  fmt::print("{}: loop {} m{}, {:.1f} robots/km\n", trajectory.string(), parameters.perimeter,
             perimeter ? "" : " (inferred from the robots passing s = 0)", m.density);
  fmt::print("  jams: {}", m.jams.size());
  if (m.jam_present) fmt::print(", front speed {:.3f} m/s ({:.2f} km/h)", m.jam_front_speed, m.jam_front_speed * 3.6);
  fmt::print(", {:.1f}% of robot-steps jammed\n", 100.0 * m.jammed_fraction);
  for (const analysis::Jam& j : m.jams) {
    fmt::print("    {:.0f}-{:.0f} s, up to {} robots, front {:.3f} m/s\n", j.start, j.end, j.max_size, j.front_speed);
  }
  fmt::print("  speed: mean {:.3f} m/s, standard deviation {:.3f} m/s\n", m.mean_speed, m.speed_stddev);
  fmt::print("  events: {} stops, {} brakings\n", m.stop_events, m.braking_events);
  fmt::print("  throughput {:.1f} robots/h past s = 0; flow {:.1f} robots/h at {:.1f} robots/km\n", m.throughput, m.flow,
             m.density);
  for (const auto& [group, g] : groups) {
    fmt::print("  group {}: speed mean {:.3f} m/s, standard deviation {:.3f} m/s; {} stops, {} brakings; throughput "
               "{:.1f} robots/h\n",
               group, g.mean_speed, g.speed_stddev, g.stop_events, g.braking_events, g.throughput);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  crash::installFatalSignalReport();  // a run that dies says how (common/crash_report.hpp)
  CLI::App app{"jamlab: congestion experiments with circulating robots in SUMO"};
  app.require_subcommand(1);
  app.set_version_flag("--version", [] {
    return fmt::format("jamlab {} (build {}), {}", output::jamlabVersion(), output::jamlabBuild(), sumo::version());
  });

  RunRequest request;
  CLI::App* run = app.add_subcommand("run", "Run one experiment file");
  run->add_option("experiment", request.experiment, "Experiment file (TOML)")->required();
  run->add_option("--set", request.overrides, "Override a parameter: key=value (repeatable)")->take_all();
  run->add_option("--out", request.out, "Run directory (default: runs/<experiment name>); replaced if it exists");
  CLI::Option* gui =
      run->add_flag("--gui", request.live_view.enabled, "Watch the run live in sumo-gui (through libtraci; same results)");
  run->add_option("--gui-delay", request.live_view.delay, "With --gui: ms sumo-gui waits after each step (default 20)")
      ->check(CLI::Range(0, 60000))
      ->needs(gui);

  fs::path sweep_file;
  fs::path sweep_out;
  int workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  CLI::App* sweep = app.add_subcommand("sweep", "Run the cross product of a sweep file, resuming finished runs");
  sweep->add_option("sweep", sweep_file, "Sweep file (TOML)")->required();
  sweep->add_option("-j,--jobs", workers, "Runs at once (default: the number of cores)")->check(CLI::PositiveNumber);
  sweep->add_option("--out", sweep_out, "Sweep directory (default: the sweep file's `out`, else runs/<sweep name>)");
  sweep::slurm::SlurmOptions slurm;
  bool use_slurm = false;
  bool collect = false;
  long slurm_task = -1;
  CLI::Option* on_slurm = sweep->add_flag("--slurm", use_slurm, "Submit the unfinished runs to Slurm as one job array (sbatch)");
  sweep->add_option("--partition", slurm.partition, "With --slurm: the partition (default: the cluster's)")
      ->needs(on_slurm);
  sweep->add_option("--time", slurm.time_limit, "With --slurm: time limit per array task, e.g. 30, 2:00:00, 1-0")
      ->needs(on_slurm);
  sweep->add_option("--cpus-per-task", slurm.cpus_per_task, "With --slurm: CPUs per task, its runs at once (default 1)")
      ->check(CLI::PositiveNumber)
      ->needs(on_slurm);
  sweep->add_option("--mem", slurm.memory, "With --slurm: memory per task, e.g. 2G (default: the cluster's)")
      ->needs(on_slurm);
  CLI::Option* runs_per_task =
      sweep->add_option("--runs-per-task", slurm.runs_per_task, "With --slurm: runs in one array task (default 1)")
          ->check(CLI::PositiveNumber);
  sweep->add_option("--max-running", slurm.max_running, "With --slurm: array tasks at once, sbatch's %N (default: no limit)")
      ->check(CLI::PositiveNumber)
      ->needs(on_slurm);
  sweep->add_option("--sbatch-arg", slurm.sbatch_arguments, "With --slurm: one more #SBATCH option, e.g. --account=lab")
      ->needs(on_slurm);
  CLI::Option* dry_run =
      sweep->add_flag("--dry-run", slurm.dry_run, "With --slurm: write slurm/sweep.sbatch without submitting it")
          ->needs(on_slurm);
  CLI::Option* wait =
      sweep->add_flag("--wait", slurm.wait, "With --slurm or --collect: follow the array, then write results.csv")
          ->excludes(dry_run);
  sweep->add_option("--poll", slurm.poll_seconds, "With --wait: s between squeue queries (default 10)")
      ->check(CLI::PositiveNumber)
      ->needs(wait);
  bool check_only = false;
  CLI::Option* check = sweep->add_flag("--check", check_only,
                                       "Only check every run's configuration (exit 2 naming the first bad one); run nothing")
                           ->excludes(on_slurm);
  CLI::Option* on_collect = sweep->add_flag(
      "--collect", collect, "Write results.csv from the finished runs of a Slurm sweep and say what is missing");
  on_collect->excludes(on_slurm)->excludes(check);
  bool prune = false;
  sweep->add_flag("--prune", prune, "Remove the directories under runs/ that are no run of this sweep (an earlier, wider one's)")
      ->excludes(check)
      ->excludes(on_collect);
  sweep->add_option("--slurm-task", slurm_task, "One Slurm array task's runs (what the batch script runs)")
      ->group("")
      ->check(CLI::NonNegativeNumber)
      ->excludes(on_slurm)
      ->excludes(on_collect);

  // CLI11's PositiveNumber would print its range up to DBL_MAX in full; this says what is wrong.
  const auto positive = [](const char* unit, bool zero_allowed = false) {
    return CLI::Validator(
        [unit, zero_allowed](std::string& text) {
          const std::optional<double> parsed = parseWholeNumber(text);
          const double value = parsed.value_or(0.0);
          if (!parsed || !std::isfinite(value) || value < 0.0 || (value == 0.0 && !zero_allowed)) {
            return fmt::format("must be a {} number of {}, got '{}'", zero_allowed ? "non-negative" : "positive", unit, text);
          }
          return std::string();
        },
        zero_allowed ? "NONNEGATIVE" : "POSITIVE");
  };

  AnalyzeRequest analysis_request;
  CLI::App* analyze = app.add_subcommand("analyze", "Jam metrics of any trajectories.csv");
  analyze->add_option("trajectory", analysis_request.trajectory, "trajectories.csv of a run")
      ->required()
      ->check(CLI::ExistingFile);
  analyze->add_option("--perimeter", analysis_request.perimeter,
                      "Loop length [m] (default: from summary.json beside it, else inferred from the data)")
      ->check(positive("m"));
  analyze->add_option("--slow-speed", analysis_request.slow_speed,
                      "m/s; slower robots may form a jam (default: the run's jam.slow_speed, else 0.1)")
      ->check(positive("m/s"));
  analyze->add_option("--cluster-gap", analysis_request.cluster_gap,
                      "m between slow robots of one jam (default: the run's jam.cluster_gap, else 5)")
      ->check(positive("m"));
  analyze->add_option("--min-duration", analysis_request.min_duration,
                      "s a jam must last (default: the run's jam.min_duration, else 20)")
      ->check(positive("s", true));
  analyze->add_option("--min-size", analysis_request.min_size,
                      "robots a jam needs at least (default: the run's jam.min_size, else 2)")
      ->check(CLI::PositiveNumber);
  analyze->add_option("--braking", analysis_request.braking,
                      "m/s²; a deceleration of at least this is a braking event (default: the run's jam.braking, "
                      "else 0.1)")
      ->check(positive("m/s²"));
  analyze->add_option("--from", analysis_request.from, "s; analyze the rows from this time on (default: the first)");
  analyze->add_option("--until", analysis_request.until, "s; analyze the rows up to this time (default: the last)");
  analyze->add_flag("--json", analysis_request.as_json, "Print the metrics as JSON");

  app::FitRequest fit_request;
  CLI::App* fit = app.add_subcommand("fit", "Fit parameters to an objective with Optuna over sweeps (docs/fit.md)");
  fit->add_option("study", fit_request.study, "Study file (TOML)")->required();
  fit->add_option("--trials", fit_request.trials, "Trials in all, those done before counted (default: the study's)")
      ->check(CLI::PositiveNumber);
  fit->add_option("-j,--jobs", fit_request.workers, "Runs at once (default: the number of cores)")
      ->check(CLI::PositiveNumber);
  fit->add_option("--out", fit_request.out, "Fit directory (default: the study's `out`, else runs/fit-<study name>)");
  CLI::Option* fit_on_slurm =
      fit->add_flag("--slurm", fit_request.slurm, "Run each candidate's runs as a Slurm job array (sbatch)");
  // Each given as `jamlab sweep --slurm` takes it (docs/cluster.md).
  for (const char* name : {"--partition", "--time", "--cpus-per-task", "--mem", "--runs-per-task", "--max-running",
                           "--sbatch-arg", "--poll"}) {
    fit->add_option_function<std::vector<std::string>>(
           name,
           [&fit_request, name](const std::vector<std::string>& values) {
             for (const std::string& v : values) fit_request.slurm_arguments.push_back(fmt::format("{}={}", name, v));
           },
           fmt::format("With --slurm: as `jamlab sweep --slurm {}`", name))
        ->needs(fit_on_slurm);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "jamlab: error: {}\n", e.what());
    return kExitInputError;
  }

  return withErrorsReported([&] {
    if (analyze->parsed()) return analyzeTrajectory(analysis_request);
    if (fit->parsed()) return app::runFit(fit_request);
    if (sweep->parsed()) {
      if (runs_per_task->count() > 0 && !use_slurm && slurm_task < 0) {
        throw InputError("--runs-per-task: needs --slurm");
      }
      if (slurm.wait && !use_slurm && !collect) throw InputError("--wait: needs --slurm or --collect");
      sweep::SweepPlan plan = sweep::loadSweep(
          sweep_file, sweep_out, slurm_task >= 0 ? sweep::RunCheck::none : sweep::RunCheck::every_run);
      plan.prune = prune;
      // Each run in a forked worker, exactly as `jamlab run` would do it.
      const sweep::RunCommand run_in_worker = [](const sweep::RunArguments& a) {
        return withErrorsReported([&] { return runInterruptibly({a.experiment, a.overrides, a.override_base, a.out, {}}); });
      };
      if (check_only) {
        fmt::print("{}: {} runs, every configuration valid\n", sweep_file.string(), plan.runs.size());
        return 0;
      }
      if (use_slurm) return sweep::slurm::submit(plan, slurm, fs::read_symlink("/proc/self/exe"));
      if (collect) return sweep::slurm::collect(plan, slurm.wait, slurm.poll_seconds);
      if (slurm_task >= 0) return sweep::slurm::runTask(plan, slurm_task, slurm.runs_per_task, workers, run_in_worker);
      const sweep::SweepLock lock(plan.out);
      sweep::slurm::refuseIfArrayActive(plan);
      return sweep::runSweep(plan, workers, run_in_worker);
    }
    return runInterruptibly(request);
  });
}
