// jamlab: experiments on congestion of circulating robots, driven through SUMO.
//
//   jamlab run experiments/<name>.toml [--set key=value]... [--out DIR] [--gui [--gui-delay MS]]
//              [--run-timeout S] [--run-memory SIZE]
//   jamlab sweep experiments/<sweep>.toml [-j N] [--out DIR] [--check] [--run-timeout S] [--run-memory SIZE]
//   jamlab sweep A.toml B.toml ... [-j N] [--check] [--slurm ...]   (several sweeps sharing the workers or one array)
//   jamlab fit experiments/fit/<study>.toml [--trials N] [-j N] [--out DIR] [--slurm ...]
//   jamlab analyze trajectories.csv [--perimeter M] [--slow-speed V] [--cluster-gap G] [--min-duration T]
//                  [--min-size N] [--braking B] [--from T0] [--until T1] [--json]
//   jamlab --version
//
// Exit status: 0 done; 2 bad input (nothing written); 1 the run failed (its directory
// says why); 128 + the signal's number when SIGINT or SIGTERM stopped it (nothing written),
// or when a fatal signal killed it (<out>.partial/unfinished.txt says how, when, which law);
// 124 when --run-timeout or --run-memory stopped it (the same file says which).

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "app/analyze_command.hpp"
#include "app/fit_command.hpp"
#include "app/report_errors.hpp"
#include "app/run_command.hpp"
#include "app/sweep_command.hpp"
#include "app/sweep_server.hpp"
#include "common/crash_report.hpp"
#include "common/errors.hpp"
#include "common/parse_number.hpp"
#include "common/run_limits.hpp"
#include "output/summary.hpp"
#include "sumo/session.hpp"
#include "sweep/slurm.hpp"
#include "sweep/sweep.hpp"

namespace {

namespace fs = std::filesystem;
using namespace jamlab;

int jamlabCommand(int argc, char** argv);

int runCommandLine(const std::vector<std::string>& arguments) {
  std::vector<std::string> copies = arguments;
  std::vector<char*> argv;
  for (std::string& a : copies) argv.push_back(a.data());
  argv.push_back(nullptr);
  return jamlabCommand(static_cast<int>(copies.size()), argv.data());
}

// The whole command line: main's, and each request of `jamlab sweep-server` in its forked process.
int jamlabCommand(int argc, char** argv) {
  CLI::App app{"jamlab: congestion experiments with circulating robots in SUMO"};
  app.require_subcommand(1);
  app.set_version_flag("--version", [] {
    return fmt::format("jamlab {} (build {}), {}", output::jamlabVersion(), output::jamlabBuild(), sumo::version());
  });

  app::RunRequest request;
  CLI::App* run = app.add_subcommand("run", "Run one experiment file");
  run->add_option("experiment", request.experiment, "Experiment file (TOML)")->required();
  run->add_option("--set", request.overrides, "Override a parameter: key=value (repeatable)")->take_all();
  run->add_option("--out", request.out, "Run directory (default: runs/<experiment name>); replaced if it exists");
  CLI::Option* gui =
      run->add_flag("--gui", request.live_view.enabled, "Watch the run live in sumo-gui (through libtraci; same results)");
  run->add_option("--gui-delay", request.live_view.delay, "With --gui: ms sumo-gui waits after each step (default 20)")
      ->check(CLI::Range(0, 60000))
      ->needs(gui);

  std::vector<fs::path> sweep_files;
  fs::path sweep_out;
  int workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  CLI::App* sweep = app.add_subcommand("sweep", "Run the cross product of a sweep file, resuming finished runs");
  sweep->add_option("sweep", sweep_files, "Sweep file (TOML); several share the workers, each into its own `out`")
      ->required();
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

  // A run's limits, for `jamlab run` and each run of a sweep alike (common/run_limits.hpp).
  RunLimits sweep_limits;
  for (auto [command, limits] : {std::pair{run, &request.limits}, std::pair{sweep, &sweep_limits}}) {
    command->add_option("--run-timeout", limits->timeout,
                        "Stop a run after this many s of wall time, exit 124 (default: no limit)")
        ->check(positive("s"));
    command
        ->add_option_function<std::string>(
            "--run-memory",
            [limits = limits](const std::string& text) {  // clang 14 cannot capture a structured binding
              limits->memory = parseMemorySize(text).value_or(0);
              limits->memory_text = text;
            },
            "Stop a run whose resident memory passes this, e.g. 512M, 2G (K, M, G, T; MB without), exit 124 "
            "(default: no limit)")
        ->check(CLI::Validator(
            [](std::string& text) {
              return parseMemorySize(text) ? std::string()
                                           : fmt::format("must be a size such as 512M or 2G, got '{}'", text);
            },
            "SIZE"));
  }

  output::AnalyzeRequest analysis_request;
  bool analysis_as_json = false;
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
  analyze->add_flag("--json", analysis_as_json, "Print the metrics as JSON");

  // `jamlab fit`'s one sweep process (app/sweep_server.hpp); no user's command, so not in --help.
  CLI::App* sweep_server =
      app.add_subcommand("sweep-server", "Run `jamlab sweep` command lines read from stdin (jamlab fit)")->group("");

  app::FitRequest fit_request;
  CLI::App* fit = app.add_subcommand("fit", "Fit parameters to an objective with Optuna over sweeps (docs/fit.md)");
  fit->add_option("study", fit_request.study, "Study file (TOML)")->required();
  fit->add_option("--trials", fit_request.trials, "Trials in all, those done before counted (default: the study's)")
      ->check(CLI::PositiveNumber);
  fit->add_option("-j,--jobs", fit_request.workers, "Runs at once (default: the number of cores)")
      ->check(CLI::PositiveNumber);
  fit->add_option("--out", fit_request.out, "Fit directory (default: the study's `out`, else runs/fit-<study name>)");
  CLI::Option* fit_on_slurm =
      fit->add_flag("--slurm", fit_request.slurm, "Run each batch's runs as one Slurm job array (sbatch)");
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

  return app::withErrorsReported([&] {
    if (analyze->parsed()) return app::analyzeTrajectory(analysis_request, analysis_as_json);
    if (fit->parsed()) return app::runFit(fit_request);
    if (sweep_server->parsed()) return app::serveSweeps(runCommandLine);
    if (sweep->parsed()) {
      if (runs_per_task->count() > 0 && !use_slurm && slurm_task < 0) {
        throw InputError("--runs-per-task: needs --slurm");
      }
      if (slurm.wait && !use_slurm && !collect) throw InputError("--wait: needs --slurm or --collect");
      // Several sweeps share the workers (or one Slurm array), each into its own `out`.
      if (sweep_files.size() > 1 && !sweep_out.empty()) {
        throw InputError(fmt::format("--out: takes one sweep file, got {}", sweep_files.size()));
      }
      std::vector<sweep::SweepPlan> plans;
      for (const fs::path& file : sweep_files) {
        plans.push_back(
            sweep::loadSweep(file, sweep_out, slurm_task >= 0 ? sweep::RunCheck::none : sweep::RunCheck::every_run));
        plans.back().prune = prune;
      }
      sweep::refuseSharedDirectories(plans);
      if (check_only) {
        for (const sweep::SweepPlan& plan : plans) {
          fmt::print("{}: {} runs, every configuration valid\n", plan.source.string(), plan.runs.size());
        }
        return 0;
      }
      slurm.run_limits = sweep_limits;
      if (use_slurm) return sweep::slurm::submit(plans, slurm, fs::read_symlink("/proc/self/exe"));
      if (collect) return sweep::slurm::collect(plans, slurm.wait, slurm.poll_seconds);
      if (slurm_task >= 0) {
        return sweep::slurm::runTask(plans, slurm_task, slurm.runs_per_task, workers, app::runInWorker(sweep_limits));
      }
      return app::sweepHere(plans, workers, sweep_limits);
    }
    // SecondSignal::kills: a second Ctrl-C ends a run that no longer gets to its next step.
    return app::runInterruptibly(request, interrupt::SecondSignal::kills);
  });
}

}  // namespace

int main(int argc, char** argv) {
  crash::installFatalSignalReport();  // a run that dies says how (common/crash_report.hpp)
  return jamlabCommand(argc, argv);
}
