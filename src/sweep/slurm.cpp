#include "sweep/slurm.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <fmt/os.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "common/errors.hpp"
#include "common/last_line.hpp"
#include "sweep/run_reuse.hpp"
#include "sweep/sweep_lock.hpp"

namespace jamlab::sweep::slurm {
namespace {

namespace fs = std::filesystem;

// ---- Running Slurm's commands -------------------------------------------------------------

struct ProgramResult {
  int status;  // exit status; 127 if it could not be started
  std::string out;
  std::string err;
  // Its last non-empty stderr line without the "sbatch: error: " prefix: Slurm's reason.
  std::string reason() const {
    std::istringstream lines(err);
    std::string line, last;
    while (std::getline(lines, line)) {
      if (!line.empty()) last = line;
    }
    for (const std::string_view prefix : {": error: ", ": fatal: "}) {
      const auto at = last.find(prefix);
      if (at != std::string::npos && last.find(' ') > at) return last.substr(at + prefix.size());
    }
    return last;
  }
};

std::optional<fs::path> findOnPath(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::istringstream entries(path ? path : "");
  std::string entry;
  while (std::getline(entries, entry, ':')) {
    const fs::path candidate = fs::path(entry.empty() ? "." : entry) / program;
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return std::nullopt;
}

fs::path requireProgram(const std::string& program) {
  const auto found = findOnPath(program);
  if (!found) throw InputError(fmt::format("--slurm: {} is not on PATH (is Slurm installed?)", program));
  return *found;
}

// Runs a program with `input` on its stdin and both outputs captured.
ProgramResult runProgram(const fs::path& program, const std::vector<std::string>& arguments,
                         const std::string& input = "") {
  int in[2], out[2], err[2];
  if (pipe2(in, O_CLOEXEC) != 0 || pipe2(out, O_CLOEXEC) != 0 || pipe2(err, O_CLOEXEC) != 0) {
    throw SimulationError(fmt::format("cannot start {}: no pipes", program.string()));
  }
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw SimulationError(fmt::format("cannot start {}", program.string()));
  if (pid == 0) {
    dup2(in[0], STDIN_FILENO);
    dup2(out[1], STDOUT_FILENO);
    dup2(err[1], STDERR_FILENO);
    std::vector<char*> argv{const_cast<char*>(program.c_str())};
    for (const auto& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(program.c_str(), argv.data());
    _exit(127);
  }
  close(in[0]);
  close(out[1]);
  close(err[1]);
  const auto previous = std::signal(SIGPIPE, SIG_IGN);  // a program that does not read its stdin
  std::size_t written = 0;
  while (written < input.size()) {
    const ssize_t n = write(in[1], input.data() + written, input.size() - written);
    if (n <= 0 && errno != EINTR) break;
    if (n > 0) written += static_cast<std::size_t>(n);
  }
  close(in[1]);
  std::signal(SIGPIPE, previous);
  ProgramResult result{0, "", ""};
  pollfd fds[2] = {{out[0], POLLIN, 0}, {err[0], POLLIN, 0}};
  std::string* sinks[2] = {&result.out, &result.err};
  int open_pipes = 2;
  while (open_pipes > 0) {
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || fds[i].revents == 0) continue;
      char buffer[4096];
      const ssize_t n = read(fds[i].fd, buffer, sizeof buffer);
      if (n > 0) {
        sinks[i]->append(buffer, static_cast<std::size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_pipes;
      }
    }
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  result.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  return result;
}

// ---- The sweep directory's Slurm files ----------------------------------------------------

fs::path slurmDirectory(const SweepPlan& plan) { return plan.out / "slurm"; }
fs::path jobFile(const SweepPlan& plan) { return slurmDirectory(plan) / "job.json"; }
fs::path scriptFile(const SweepPlan& plan) { return slurmDirectory(plan) / "sweep.sbatch"; }
std::string sweepName(const SweepPlan& plan) { return plan.source.stem().string(); }

// The command that collects this sweep, its directory named (it need not be the default one).
std::string collectCommand(const SweepPlan& plan) {
  return fmt::format("jamlab sweep {} --out {} --collect", fs::absolute(plan.source).lexically_normal().string(),
                     fs::absolute(plan.out).lexically_normal().string());
}

// Written whole under a name of its own, then renamed: readers see the old file or the new one.
void writeAtomically(const fs::path& file, const std::string& text) {
  fs::path partial = file;
  partial += fmt::format(".{}.partial", getpid());
  {
    auto out = fmt::output_file(partial.string());
    out.print("{}", text);
  }
  fs::rename(partial, file);
}

struct JobRecord {
  std::string job_id;
  long runs_per_task;
};

std::optional<JobRecord> readJobRecord(const SweepPlan& plan) {
  std::ifstream in(jobFile(plan));
  if (!in) return std::nullopt;
  const auto json = nlohmann::json::parse(in, nullptr, false);
  if (!json.is_object() || !json.contains("job_id") || !json["job_id"].is_string() ||
      !json.contains("runs_per_task") || !json["runs_per_task"].is_number_integer() ||
      json["runs_per_task"].get<long>() < 1) {
    throw InputError(fmt::format("{}: not a job record jamlab wrote (job_id, runs_per_task)", jobFile(plan).string()));
  }
  return JobRecord{json["job_id"].get<std::string>(), json["runs_per_task"].get<long>()};
}

void writeJobRecord(const SweepPlan& plan, const JobRecord& record) {
  nlohmann::ordered_json json;
  json["job_id"] = record.job_id;
  json["runs_per_task"] = record.runs_per_task;
  writeAtomically(jobFile(plan), json.dump(2) + "\n");
}

// ---- Where the array's tasks stand ---------------------------------------------------------

struct TaskState {
  std::string state;   // Slurm's: PENDING, RUNNING, COMPLETED, CANCELLED, TIMEOUT, NODE_FAIL, ...
  std::string reason;  // squeue's reason ("None" when there is none)
};

struct ArrayState {
  bool known = false;  // false: Slurm could not be asked (error says why)
  std::string error;
  std::map<long, TaskState> tasks;  // by array index; a task neither squeue nor sacct knows is absent
};

bool isPending(const std::string& state) { return state == "PENDING" || state == "REQUEUED" || state == "REQUEUE_HOLD"; }

bool isActive(const std::string& state) {
  return isPending(state) || state == "RUNNING" || state == "CONFIGURING" || state == "COMPLETING" ||
         state == "SUSPENDED" || state == "RESIZING" || state == "STAGE_OUT" || state == "SIGNALING" ||
         state == "REQUEUE_FED" || state == "RESV_DEL_HOLD" || state == "STOPPED";
}

// squeue knows the jobs in the controller's memory (ended ones for MinJobAge, 300 s by
// default); sacct, where the cluster keeps accounting, those that ended before.
ArrayState queryArray(const std::string& job_id) {
  ArrayState array;
  const auto squeue = findOnPath("squeue");
  if (!squeue) {
    array.error = "squeue is not on PATH";
    return array;
  }
  const ProgramResult queue = runProgram(*squeue, {"--noheader", "--array", "--states=all", "--jobs=" + job_id,
                                                   "--format=%K|%T|%r"});
  if (queue.status != 0 && queue.err.find("Invalid job id") == std::string::npos) {
    array.error = "squeue: " + queue.reason();
    return array;
  }
  array.known = true;
  std::istringstream lines(queue.status == 0 ? queue.out : "");
  std::string line;
  while (std::getline(lines, line)) {
    const auto bar = line.find('|'), second = line.find('|', bar + 1);
    if (bar == std::string::npos || second == std::string::npos) continue;
    char* end = nullptr;
    const long task = std::strtol(line.c_str(), &end, 10);
    if (end != line.c_str() + bar) continue;  // not one array index
    array.tasks[task] = {line.substr(bar + 1, second - bar - 1), line.substr(second + 1)};
  }
  if (const auto sacct = findOnPath("sacct")) {
    const ProgramResult accounting =
        runProgram(*sacct, {"--noheader", "--parsable2", "--allocations", "--jobs=" + job_id, "--format=JobID,State"});
    std::istringstream rows(accounting.status == 0 ? accounting.out : "");
    while (std::getline(rows, line)) {
      // "12_3|CANCELLED by 0"; a pending range ("12_[4-9]") is squeue's to report.
      const auto underscore = line.find('_'), bar = line.find('|');
      if (underscore == std::string::npos || bar == std::string::npos || underscore > bar) continue;
      char* end = nullptr;
      const long task = std::strtol(line.c_str() + underscore + 1, &end, 10);
      if (end != line.c_str() + bar) continue;
      std::string state = line.substr(bar + 1);
      state = state.substr(0, state.find(' '));
      array.tasks.try_emplace(task, TaskState{state, "None"});
    }
  }
  return array;
}

std::string taskName(const JobRecord& job, long task) { return fmt::format("Slurm task {}_{}", job.job_id, task); }

std::string describe(const JobRecord& job, long task, const TaskState& state) {
  std::string text = taskName(job, task) + " " + state.state;
  if (!state.reason.empty() && state.reason != "None") text += " (" + state.reason + ")";
  return text;
}

// Every run of the sweep, sorted by what its files and its task's state say.
struct Tally {
  Progress progress{};
  std::size_t completed = 0;
  std::map<std::size_t, std::string> lost;     // failed without a summary: Slurm's state and the run's last line
  std::map<std::size_t, std::string> missing;  // not run yet: why
  std::map<std::size_t, std::string> failed;  // failed with a summary: its error
  bool active = false;  // some task is queued or running
};

Tally tally(const SweepPlan& plan, const std::optional<JobRecord>& job, const ArrayState& array) {
  Tally t;
  t.progress.total = plan.runs.size();
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    if (runFinished(plan, k)) {
      ++t.progress.done;
      std::ifstream in(plan.out / "runs" / plan.runs[k].name / "summary.json");
      const auto summary = nlohmann::json::parse(in, nullptr, false);
      const bool completed = summary.is_object() && summary.contains("results") && summary["results"].is_object() &&
                             summary["results"].value("status", "") == "completed";
      if (completed) {
        ++t.completed;
      } else {
        t.failed[k] = summary.is_object() && summary.contains("results") && summary["results"].is_object()
                          ? summary["results"].value("error", "")
                          : "its summary.json is not one jamlab wrote";
      }
      continue;
    }
    const fs::path directory = plan.out / "runs" / plan.runs[k].name;
    if (fs::exists(directory / "summary.json")) {
      // Finished under another configuration, build or SUMO: missing, as the sweep would redo it.
      t.missing[k] = fmt::format("stale ({}); running the sweep redoes it",
                                 mayReuse(directory, plan.runs[k].identity).reason);
      continue;
    }
    if (!job) {
      t.missing[k] = "not submitted to Slurm";
      continue;
    }
    const long task = static_cast<long>(k) / job->runs_per_task;
    if (!array.known) {
      t.missing[k] = fmt::format("{}: state unknown ({})", taskName(*job, task), array.error);
      continue;
    }
    const auto state = array.tasks.find(task);
    if (state == array.tasks.end()) {
      // Slurm keeps no record of a pending array task that is cancelled, and forgets ended
      // ones after MinJobAge where there is no accounting.
      const std::string last = lastLine(runLog(plan, k));
      t.lost[k] = fmt::format("{} has no record in Slurm (cancelled before it started or ended longer ago than "
                              "Slurm keeps jobs); the run: {}",
                              taskName(*job, task), last.empty() ? "did not start" : last);
    } else if (isPending(state->second.state)) {
      ++t.progress.pending;
      t.active = true;
      t.missing[k] = describe(*job, task, state->second);
    } else if (isActive(state->second.state)) {
      ++t.progress.running;
      t.active = true;
      t.missing[k] = describe(*job, task, state->second);
    } else {
      const std::string last = lastLine(runLog(plan, k));
      t.lost[k] = describe(*job, task, state->second) + "; the run: " + (last.empty() ? "did not start" : last);
    }
  }
  t.progress.failed = t.failed.size() + t.lost.size();
  return t;
}

// results.csv and what is not in it; 0 if every run completed.
int finish(const SweepPlan& plan, const Tally& t) {
  fs::create_directories(plan.out);  // --collect before anything ran: every run missing
  writeResults(plan, t.lost, t.missing);
  const std::string name = sweepName(plan);
  for (const auto& failed : {t.failed, t.lost}) {
    for (const auto& [k, reason] : failed) fmt::print(stderr, "sweep {}: run {} failed: {}\n", name, plan.runs[k].name, reason);
  }
  std::map<std::string, std::size_t> why_missing;
  for (const auto& [k, reason] : t.missing) {
    // "Slurm task 12_3 PENDING (Priority)" counts as "PENDING (Priority)".
    const std::string prefix = "Slurm task ";
    const auto space = reason.find(' ', prefix.size());
    ++why_missing[reason.rfind(prefix, 0) == 0 && space != std::string::npos ? reason.substr(space + 1) : reason];
  }
  for (const auto& [reason, count] : why_missing) fmt::print(stderr, "sweep {}: {} runs missing: {}\n", name, count, reason);
  fmt::print(stderr, "sweep {}: {} runs, {} completed, {} failed, {} missing -> {}\n", name, plan.runs.size(),
             t.completed, t.progress.failed, t.missing.size(), (plan.out / "results.csv").string());
  return t.completed == plan.runs.size() ? 0 : 1;
}

volatile std::sig_atomic_t stop_waiting = 0;
extern "C" void onStopWaiting(int) { stop_waiting = 1; }

// Follows the array until no task is queued or running, with the local sweep's progress line.
int waitFor(const SweepPlan& plan, const JobRecord& job, double poll_seconds) {
  stop_waiting = 0;
  std::signal(SIGINT, onStopWaiting);
  std::signal(SIGTERM, onStopWaiting);
  const std::string name = sweepName(plan);
  using Clock = std::chrono::steady_clock;
  const auto started = Clock::now();
  std::optional<Clock::time_point> last_query;
  ArrayState array;
  std::size_t skipped = 0;  // finished before the wait, as a local sweep counts them
  for (std::size_t k = 0; k < plan.runs.size(); ++k) skipped += runFinished(plan, k) ? 1 : 0;
  std::string last_line;
  while (true) {
    if (stop_waiting) {
      fmt::print(stderr,
                 "sweep {}: stopped waiting; Slurm job {} keeps running (squeue --jobs={}); "
                 "`{}` writes results.csv from what has finished\n",
                 name, job.job_id, job.job_id, collectCommand(plan));
      return 130;
    }
    const bool query = !last_query || std::chrono::duration<double>(Clock::now() - *last_query).count() >= poll_seconds;
    if (query) {
      array = queryArray(job.job_id);
      last_query = Clock::now();
      if (!array.known) fmt::print(stderr, "sweep {}: cannot follow Slurm job {} ({}); retrying\n", name, job.job_id, array.error);
    }
    Tally t = tally(plan, job, array);
    const std::size_t done_here = t.progress.done > skipped ? t.progress.done - skipped : 0;
    const std::size_t left = t.progress.total - t.progress.done;
    const double elapsed = std::chrono::duration<double>(Clock::now() - started).count();
    t.progress.skipped = skipped;
    t.progress.seconds_left = done_here > 0 ? elapsed / static_cast<double>(done_here) * static_cast<double>(left) : 0.0;
    const std::string line = progressLine(name, t.progress);
    // Printed when the counts change, not when only the estimate does.
    const std::string counts = line.substr(0, line.rfind(", about"));
    if (counts != last_line) {
      fmt::print(stderr, "{}\n", line);
      last_line = counts;
    }
    if (left == 0 || (query && array.known && !t.active)) return finish(plan, t);
    std::this_thread::sleep_for(std::chrono::milliseconds(static_cast<int>(std::min(1.0, poll_seconds) * 1000)));
  }
}

// "0-3,7,9-12": the array indices as Slurm's --array takes them.
std::string arrayRanges(const std::vector<long>& tasks) {
  std::string ranges;
  for (std::size_t i = 0; i < tasks.size();) {
    std::size_t j = i;
    while (j + 1 < tasks.size() && tasks[j + 1] == tasks[j] + 1) ++j;
    if (!ranges.empty()) ranges += ',';
    ranges += j == i ? std::to_string(tasks[i]) : fmt::format("{}-{}", tasks[i], tasks[j]);
    i = j + 1;
  }
  return ranges;
}

// A word for the shell, in single quotes.
std::string shellQuoted(const std::string& text) {
  std::string quoted = "'";
  for (char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

// #SBATCH lines are split at white space, and --output expands %: such values cannot go there.
void checkSbatchValue(std::string_view option, const std::string& value) {
  if (value.find_first_of(" \t\n\r\"'") != std::string::npos) {
    throw InputError(fmt::format("{} '{}': an #SBATCH line cannot carry spaces or quotes", option, value));
  }
}

std::vector<long> unfinishedTasks(const SweepPlan& plan, int runs_per_task) {
  std::vector<long> tasks;
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    const long task = static_cast<long>(k) / runs_per_task;
    if (!runFinished(plan, k) && (tasks.empty() || tasks.back() != task)) tasks.push_back(task);
  }
  return tasks;
}

// Throws if the recorded array still has tasks queued or running; Slurm must answer.
void refuseIfActive(const SweepPlan& plan, const JobRecord& job, const ArrayState& array) {
  std::size_t active = 0;
  for (const auto& [task, state] : array.tasks) active += isActive(state.state) ? 1 : 0;
  if (active > 0) {
    throw InputError(fmt::format(
        "{}: Slurm job {} of this sweep still has {} tasks queued or running; wait for it "
        "(`{}` shows what is done) or cancel it (scancel {})",
        plan.out.string(), job.job_id, active, collectCommand(plan), job.job_id));
  }
}

}  // namespace

std::string batchScript(const SweepPlan& plan, const SlurmOptions& options, const std::vector<long>& tasks,
                        const fs::path& jamlab_binary) {
  const fs::path out = fs::absolute(plan.out).lexically_normal();
  const fs::path source = fs::absolute(plan.source).lexically_normal();
  checkSbatchValue("--out", out.string());
  if (out.string().find('%') != std::string::npos) {
    throw InputError(fmt::format("--out {}: sbatch's --output would read its '%' as a pattern", out.string()));
  }
  std::string job_name = "jamlab-";
  for (char c : sweepName(plan)) job_name += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' ? c : '_';

  const int r = options.runs_per_task;
  const std::string slice = r == 1 ? "run i" : fmt::format("runs i*{} .. i*{}+{}", r, r, r - 1);
  std::string script = "#!/bin/bash\n";
  script += fmt::format(
      "# jamlab sweep {} as one Slurm job array, written by `jamlab sweep --slurm`.\n"
      "# Array task i runs the sweep's {} (in results.csv's order) unless finished already,\n"
      "# {} at once, each into {}/runs/<run> with its log in logs/<run>.log, as a local sweep does.\n"
      "# Submit it by hand with `sbatch {}`; `{}` then writes results.csv.\n",
      source.string(), slice, options.cpus_per_task, out.string(), (out / "slurm" / "sweep.sbatch").string(),
      collectCommand(plan));
  script += fmt::format("#SBATCH --job-name={}\n", job_name);
  script += fmt::format("#SBATCH --array={}{}\n", arrayRanges(tasks),
                        options.max_running > 0 ? fmt::format("%{}", options.max_running) : "");
  script += fmt::format("#SBATCH --output={}/slurm/%A_%a.out\n", out.string());
  script += fmt::format("#SBATCH --cpus-per-task={}\n", options.cpus_per_task);
  const std::pair<std::string_view, const std::string*> valued[] = {
      {"--partition", &options.partition}, {"--time", &options.time_limit}, {"--mem", &options.memory}};
  for (const auto& [option, value] : valued) {
    if (value->empty()) continue;
    checkSbatchValue(option, *value);
    script += fmt::format("#SBATCH {}={}\n", option, *value);
  }
  for (const std::string& argument : options.sbatch_arguments) {
    if (argument.find_first_of("\n\r") != std::string::npos || argument.rfind("-", 0) != 0) {
      throw InputError(fmt::format("--sbatch-arg '{}': must be one sbatch option, e.g. --account=lab", argument));
    }
    script += fmt::format("#SBATCH {}\n", argument);
  }
  script += "\n# Site setup goes here, e.g. `module load sumo`; accounts and QoS as #SBATCH lines above.\n";
  if (const char* sumo_home = std::getenv("SUMO_HOME")) {
    script += fmt::format("export SUMO_HOME={}\n", shellQuoted(sumo_home));
  }
  script += fmt::format(
      "exec {} sweep {} --out {} --slurm-task \"$SLURM_ARRAY_TASK_ID\" --runs-per-task {} -j \"${{SLURM_CPUS_PER_TASK:-1}}\"\n",
      shellQuoted(fs::absolute(jamlab_binary).string()), shellQuoted(source.string()), shellQuoted(out.string()),
      options.runs_per_task);
  return script;
}

int submit(const SweepPlan& plan, const SlurmOptions& options, const fs::path& jamlab_binary) {
  const std::string name = sweepName(plan);
  const std::vector<long> tasks = unfinishedTasks(plan, options.runs_per_task);
  if (options.dry_run) {
    if (tasks.empty()) {
      fmt::print(stderr, "sweep {}: all {} runs finished; nothing to submit\n", name, plan.runs.size());
      return 0;
    }
    const std::string script = batchScript(plan, options, tasks, jamlab_binary);
    fs::create_directories(slurmDirectory(plan));
    writeAtomically(scriptFile(plan), script);
    fmt::print(stderr, "sweep {}: batch script for {} array tasks written to {}; submit it with `sbatch {}`, then `{}`\n",
               name, tasks.size(), scriptFile(plan).string(), scriptFile(plan).string(), collectCommand(plan));
    return 0;
  }
  const fs::path sbatch = requireProgram("sbatch");
  requireProgram("squeue");
  const bool existed = fs::exists(plan.out);
  std::optional<JobRecord> job;
  {
    const SweepLock lock(plan.out);
    const auto previous = readJobRecord(plan);
    if (previous) {
      const ArrayState array = queryArray(previous->job_id);
      if (!array.known) throw InputError(fmt::format("--slurm: cannot check Slurm job {}: {}", previous->job_id, array.error));
      refuseIfActive(plan, *previous, array);
    }
    // The tasks take a summary.json as it is, so stale runs must be gone before they start.
    const StaleRuns stale = clearStaleRuns(plan);
    if (!stale.empty()) fmt::print(stderr, "sweep {}: {}\n", name, stale.describe());
    if (tasks.empty()) {
      fmt::print(stderr, "sweep {}: all {} runs finished; nothing to submit\n", name, plan.runs.size());
      return finish(plan, tally(plan, previous, ArrayState{true, "", {}}));
    }
    const std::string script = batchScript(plan, options, tasks, jamlab_binary);
    const bool had_slurm_directory = fs::exists(slurmDirectory(plan));
    fs::create_directories(slurmDirectory(plan));  // the tasks' --output goes there
    const ProgramResult submitted = runProgram(sbatch, {"--parsable"}, script);
    if (submitted.status != 0) {
      if (!existed) {
        fs::remove_all(plan.out);
      } else if (!had_slurm_directory) {
        fs::remove_all(slurmDirectory(plan));
      }
      throw InputError(fmt::format("--slurm: sbatch failed: {}", submitted.reason()));
    }
    job = JobRecord{submitted.out.substr(0, submitted.out.find_first_of(";\n")), options.runs_per_task};
    writeAtomically(scriptFile(plan), script);
    writeJobRecord(plan, *job);
  }
  std::size_t runs = 0;
  for (std::size_t k = 0; k < plan.runs.size(); ++k) runs += runFinished(plan, k) ? 0 : 1;
  fmt::print(stderr, "sweep {}: {} runs submitted as Slurm job {} ({} array tasks, batch script {})\n", name, runs,
             job->job_id, tasks.size(), scriptFile(plan).string());
  if (!options.wait) {
    fmt::print(stderr, "sweep {}: follow it with `squeue --jobs={}`; `{}` writes results.csv\n", name, job->job_id,
               collectCommand(plan));
    return 0;
  }
  return waitFor(plan, *job, options.poll_seconds);
}

int collect(const SweepPlan& plan, bool wait, double poll_seconds) {
  const auto job = readJobRecord(plan);
  if (wait && job) return waitFor(plan, *job, poll_seconds);
  return finish(plan, tally(plan, job, job ? queryArray(job->job_id) : ArrayState{true, "", {}}));
}

int runTask(const SweepPlan& plan, long task, int runs_per_task, int workers, const RunCommand& run_command) {
  const std::size_t from = static_cast<std::size_t>(task) * static_cast<std::size_t>(runs_per_task);
  if (task < 0 || from >= plan.runs.size()) {
    throw InputError(fmt::format("--slurm-task {}: the sweep's {} runs make tasks 0 to {} of {} runs", task,
                                 plan.runs.size(), (plan.runs.size() - 1) / static_cast<std::size_t>(runs_per_task),
                                 runs_per_task));
  }
  // A hand-submitted array records itself, so that --collect finds it.
  if (const char* job_id = std::getenv("SLURM_ARRAY_JOB_ID")) {
    const auto recorded = readJobRecord(plan);
    if (!recorded || recorded->job_id != job_id || recorded->runs_per_task != runs_per_task) {
      fs::create_directories(slurmDirectory(plan));
      writeJobRecord(plan, {job_id, runs_per_task});
    }
  }
  const std::size_t to = std::min(plan.runs.size(), from + static_cast<std::size_t>(runs_per_task));
  std::vector<std::size_t> todo;
  for (std::size_t k = from; k < to; ++k) {
    if (!runFinished(plan, k)) todo.push_back(k);
  }
  const WorkerOutcome outcome = runWorkers(plan, todo, (to - from) - todo.size(), 0, workers, run_command);
  const std::string name = fmt::format("{} task {}", sweepName(plan), task);
  if (outcome.interrupted) {
    fmt::print(stderr, "sweep {}: interrupted; resubmitting the sweep runs what is missing\n", name);
    return 130;
  }
  fmt::print(stderr, "sweep {}: runs {} to {}, {} run here, {} failed\n", name, from, to - 1, todo.size(),
             outcome.errors.size());
  return outcome.errors.empty() ? 0 : 1;
}

void refuseIfArrayActive(const SweepPlan& plan) {
  const auto job = readJobRecord(plan);
  if (!job) return;
  const ArrayState array = queryArray(job->job_id);
  if (!array.known) {
    fmt::print(stderr, "sweep {}: cannot check whether Slurm job {} of this sweep still runs ({}); running locally\n",
               sweepName(plan), job->job_id, array.error);
    return;
  }
  refuseIfActive(plan, *job, array);
}

}  // namespace jamlab::sweep::slurm
