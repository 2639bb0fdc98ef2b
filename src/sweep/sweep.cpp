#include "sweep/sweep.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <fcntl.h>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>

#include <toml++/toml.h>

#include "common/crash_report.hpp"
#include "common/errors.hpp"
#include "common/interrupt.hpp"
#include "common/last_line.hpp"
#include "config/experiment.hpp"
#include "config/toml_input.hpp"
#include "laws/law_check.hpp"
#include "output/run_directory.hpp"
#include "output/summary.hpp"
#include "sweep/results_csv.hpp"
#include "sweep/run_names.hpp"

namespace jamlab::sweep {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& file, std::string_view key, const std::string& problem) {
  throw InputError(fmt::format("{}: {}: {}", file.string(), key, problem));
}

// A value as TOML text; numbers in their shortest exact form (0.3, not 0.29999999999999999).
std::string tomlText(const toml::node& node) {
  if (const auto* real = node.as_floating_point()) {
    std::string text = fmt::format("{}", real->get());
    if (text.find_first_of(".eEn") == std::string::npos) text += ".0";
    return text;
  }
  std::ostringstream text;
  node.visit([&](const auto& value) { text << value; });
  return text.str();
}

void flatten(const toml::table& table, const std::string& prefix, std::vector<std::string>& overrides) {
  for (const auto& [name, node] : table) {
    const std::string key = prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
    if (const auto* sub = node.as_table()) {
      flatten(*sub, key, overrides);
    } else {
      overrides.push_back(key + "=" + tomlText(node));
    }
  }
}

// An axis's values as TOML text, for --set.
std::vector<std::string> axisValues(const toml::table& axis, const fs::path& file, const std::string& where) {
  std::vector<std::string> values;
  if (const auto* list = axis["values"].as_array()) {
    for (const auto& v : *list) values.push_back(tomlText(v));
  } else if (axis["from"].is_integer() && axis["to"].is_integer()) {
    const auto from = axis["from"].value<std::int64_t>().value();
    const auto to = axis["to"].value<std::int64_t>().value();
    const auto step = axis["step"].value_or<std::int64_t>(1);
    if (step <= 0) fail(file, where + ".step", fmt::format("must be positive, got {}", step));
    for (auto v = from; v <= to; v += step) values.push_back(std::to_string(v));
  } else {
    fail(file, where, "needs values = [...] or integer from and to");
  }
  if (values.empty()) fail(file, where, "has no values");
  for (const auto& [name, node] : axis) {
    const std::string_view k = name.str();
    if (k != "key" && k != "values" && k != "from" && k != "to" && k != "step") {
      fail(file, where, fmt::format("unknown key '{}'", k));
    }
  }
  return values;
}

struct Worker {
  pid_t pid;
  PlannedRun run;
  std::chrono::steady_clock::time_point started;
  crash::SharedBeacon beacon;  // what the worker's run was doing, readable once it is gone
};

pid_t startRun(const SweepPlan& plan, const SweepRun& run, const RunCommand& run_command, const fs::path& log,
               const crash::SharedBeacon& beacon) {
  const RunArguments arguments{plan.experiment, run.overrides, plan.override_base, plan.out / "runs" / run.name};
  std::fflush(nullptr);  // nothing buffered in the sweep is written twice
  // The worker starts with SIGINT and SIGTERM blocked: one that comes before its run has
  // installed its handler waits for it, and stops the run as any later one does.
  const pid_t pid = interrupt::forkHoldingInterrupts();
  if (pid < 0) throw SimulationError("sweep: cannot start a worker process");
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // a sweep killed outright takes its runs with it
    beacon.useInThisProcess();
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    // As `jamlab run` ends: flushed, static objects destroyed, no return into the sweep.
    std::exit(run_command(arguments));
  }
  return pid;
}

fs::path markerOf(const SweepPlan& plan, std::size_t run) { return partialDirectory(plan, run) / crash::kMarkerName; }

// The sweep was asked to stop: its workers stop after their step, each saying so in its log
// and removing its partial directory. A second signal to the sweep kills those still running
// (a run stuck in a step, which never gets to its next), and their partial directories go too.
void stopWorkers(std::span<const SweepPlan> plans, const std::vector<Worker>& running) {
  for (const Worker& w : running) kill(w.pid, SIGTERM);
  bool killed = false;
  for (const Worker& w : running) {
    for (;;) {
      if (!killed && interrupt::count() > 1) {
        for (const Worker& k : running) kill(k.pid, SIGKILL);
        killed = true;
      }
      if (waitpid(w.pid, nullptr, 0) >= 0 || errno != EINTR) break;
    }
  }
  if (!killed) return;
  std::error_code ignored;  // a partial directory its worker removed before the kill
  for (const Worker& w : running) fs::remove_all(partialDirectory(plans[w.run.plan], w.run.run), ignored);
}

// Why a worker's run failed. A run that ended said why on its log's last line (its
// summary.json says it too). One whose process died during its run, or by a signal, gets
// how it died, when and in which law, and its log's last line besides (not the line the
// worker wrote as it died, which says the same); the record goes into the run's partial
// directory too, as its marker, for `--collect` and for whoever looks there.
struct Failure {
  std::string record;  // results.csv's error
  std::string death;   // how the worker died, "killed by signal 11 (SIGSEGV)"; empty if it did not
};

Failure failureOf(const SweepPlan& plan, std::size_t run, int status, const crash::Beacon& beacon) {
  const fs::path log = runLog(plan, run);
  if (beacon.what[0] == '\0' && !beacon.running.load() && !WIFSIGNALED(status)) return {lastLine(log), ""};
  Failure failure;
  if (beacon.what[0] != '\0') {
    failure.death = beacon.what;
    failure.record = beacon.verdict;
  } else {
    failure.death = crash::endText(status) + (WIFEXITED(status) ? " during the run" : "");
    failure.record = crash::verdictText(beacon, failure.death);
  }
  const std::string last = lastLine(log, beacon.verdict[0] != '\0' ? "jamlab: " + std::string(beacon.verdict) : "");
  if (!last.empty()) failure.record += "; its log's last line: " + last;
  std::error_code ignored;  // the record is in results.csv all the same
  fs::create_directories(markerOf(plan, run).parent_path(), ignored);
  std::ofstream(markerOf(plan, run)) << failure.record << '\n';
  return failure;
}

// "robots=4: killed by signal 11 (SIGSEGV); robots=7: aborted (SIGABRT)", at most three.
std::string deathsText(const SweepPlan& plan, const std::map<std::size_t, std::string>& deaths) {
  std::string text;
  std::size_t listed = 0;
  for (const auto& [run, death] : deaths) {
    if (listed++ == 3) return text + fmt::format("; {} more", deaths.size() - 3);
    text += fmt::format("{}{}: {}", text.empty() ? "" : "; ", plan.runs[run].name, death);
  }
  return text;
}

// A run as messages name it: among several sweeps, with its sweep file (the stems may repeat).
std::string runLabel(std::span<const SweepPlan> plans, const PlannedRun& r) {
  const std::string& name = plans[r.plan].runs[r.run].name;
  return plans.size() == 1 ? name : fmt::format("{} {}", plans[r.plan].source.string(), name);
}

}  // namespace

std::string deathRecord(const SweepPlan& plan, std::size_t run) { return lastLine(markerOf(plan, run)); }

fs::path partialDirectory(const SweepPlan& plan, std::size_t run) {
  return output::RunDirectory::partialPath(plan.out / "runs" / plan.runs[run].name);
}

std::string failedText(const SweepPlan& plan, const WorkerOutcome& outcome) {
  if (outcome.deaths.empty()) return fmt::format("{} failed", outcome.errors.size());
  return fmt::format("{} failed ({})", outcome.errors.size(), deathsText(plan, outcome.deaths));
}

SweepPlan loadSweep(const fs::path& file, const fs::path& out_override, RunCheck check, const std::vector<std::string>& extra_set) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) throw InputError(fmt::format("{}: no such sweep file", file.string()));
  std::ifstream in(file, std::ios::binary);
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  return loadSweepText(text, file, out_override, check, extra_set);
}

SweepPlan loadSweepText(std::string_view text, const fs::path& file, const fs::path& out_override, RunCheck check,
                        const std::vector<std::string>& extra_set) {
  const toml::table table = config::parseToml(text, file);
  SweepPlan plan;
  plan.source = file;
  for (const auto& [name, node] : table) {
    const std::string_view k = name.str();
    if (k != "experiment" && k != "out" && k != "set" && k != "vary") fail(file, k, "unknown key");
  }
  const auto experiment = table["experiment"].value<std::string>();
  if (!experiment) fail(file, "experiment", "needs the base experiment file");
  plan.experiment = fs::absolute(file.parent_path() / *experiment).lexically_normal();
  plan.override_base = fs::absolute(file).parent_path();
  if (!out_override.empty()) {
    plan.out = out_override;
  } else if (const auto out = table["out"].value<std::string>()) {
    plan.out = fs::absolute(file.parent_path() / *out).lexically_normal();
  } else {
    plan.out = fs::path("runs") / file.stem();
  }

  std::vector<std::string> fixed;
  if (table.contains("set")) {
    const auto* set = table["set"].as_table();
    if (!set) fail(file, "set", "must be a table ([set] with key = value lines)");
    flatten(*set, "", fixed);
  }

  std::vector<std::vector<std::string>> values;
  if (table.contains("vary")) {
    const auto* vary = table["vary"].as_array();
    if (!vary || !vary->is_array_of_tables()) {
      fail(file, "vary", "must be tables [[vary]] with key and values (or from and to), one per axis");
    }
    for (std::size_t a = 0; a < vary->size(); ++a) {
      const std::string where = fmt::format("vary[{}]", a);
      const auto* axis = (*vary)[a].as_table();
      if (!axis) fail(file, where, "must be a table with key and values");
      const auto key = (*axis)["key"].value<std::string>();
      if (!key) fail(file, where + ".key", "needs the parameter to vary");
      if (std::find(plan.axes.begin(), plan.axes.end(), *key) != plan.axes.end()) {
        fail(file, where + ".key", fmt::format("varies {} already", *key));
      }
      plan.axes.push_back(*key);
      values.push_back(axisValues(*axis, file, where));
    }
  }
  for (const std::string& assignment : extra_set) {
    const std::string key = assignment.substr(0, assignment.find('='));
    const auto axis = std::find(plan.axes.begin(), plan.axes.end(), key);
    if (axis != plan.axes.end()) {
      fail(file, "set " + key, fmt::format("varied by vary[{}]; set only keys the sweep does not vary", axis - plan.axes.begin()));
    }
    std::erase_if(fixed, [&key](const std::string& f) { return f.compare(0, key.size() + 1, key + "=") == 0; });
    fixed.push_back(assignment);
  }

  std::vector<std::vector<std::string>> name_parts;
  try {
    name_parts = runNameParts(plan.axes, values);
  } catch (const InputError& error) {
    throw InputError(fmt::format("{}: {}", file.string(), error.what()));
  }
  // The cross product, the first axis outermost.
  std::vector<std::size_t> index(values.size(), 0);
  while (true) {
    SweepRun run;
    run.overrides = fixed;
    for (std::size_t a = 0; a < values.size(); ++a) {
      const std::string& v = values[a][index[a]];
      const bool quoted = v.size() >= 2 && (v.front() == '\'' || v.front() == '"');
      run.values.push_back(quoted ? v.substr(1, v.size() - 2) : v);
      run.overrides.push_back(plan.axes[a] + "=" + v);
      run.name += (run.name.empty() ? "" : "_") + name_parts[a][index[a]];
    }
    if (run.name.empty()) run.name = "base";
    plan.runs.push_back(std::move(run));
    std::size_t a = values.size();
    while (a > 0 && ++index[a - 1] == values[a - 1].size()) index[--a] = 0;
    if (a == 0) break;
  }
  if (check == RunCheck::none) return plan;
  for (SweepRun& run : plan.runs) {
    try {
      const config::Experiment run_experiment = config::loadExperiment(plan.experiment, run.overrides, plan.override_base);
      // A user law's library is checked as a run would check it, so that bad input stops the sweep here.
      laws::checkPluginLaws(run_experiment);
      run.identity = identityNow(run_experiment);
    } catch (const InputError& error) {
      throw InputError(fmt::format("{} (run {}): {}", file.string(), run.name, error.what()));
    }
  }
  return plan;
}

StaleRuns clearStaleRuns(const SweepPlan& plan) {
  StaleRuns stale;
  std::set<std::string> names;
  for (std::size_t k = 0; k < plan.runs.size(); ++k) {
    names.insert(plan.runs[k].name);
    const fs::path directory = plan.out / "runs" / plan.runs[k].name;
    if (!fs::exists(directory)) continue;
    const ReuseVerdict verdict = mayReuse(directory, plan.runs[k].identity);
    if (verdict.reuse) continue;
    // Stale: gone before it is redone, so that results.csv can never show its numbers.
    fs::remove_all(directory);
    ++stale.count;
    ++stale.reasons[verdict.reason];
  }
  std::error_code ec;
  for (const fs::directory_entry& entry : fs::directory_iterator(plan.out / "runs", ec)) {
    std::string name = entry.path().filename().string();
    // A run's own `<run>.partial` is the run's to clear.
    const std::string partial = ".partial";
    const bool own_partial = name.size() > partial.size() && name.ends_with(partial) &&
                             names.count(name.substr(0, name.size() - partial.size())) > 0;
    if (entry.is_directory() && names.count(name) == 0 && !own_partial) stale.others.push_back(std::move(name));
  }
  std::sort(stale.others.begin(), stale.others.end());
  if (plan.prune) {
    for (const std::string& name : stale.others) {
      fs::remove_all(plan.out / "runs" / name);
      fs::remove(plan.out / "logs" / (name + ".log"));
    }
    stale.pruned = true;
  }
  return stale;
}

std::string StaleRuns::describe() const {
  std::vector<std::string> lines;
  if (count > 0) {
    std::string text;
    for (const auto& [reason, n] : reasons) text += fmt::format("{}{} {}", text.empty() ? "" : "; ", n, reason);
    lines.push_back(fmt::format("redoing {} finished run{}: {}", count, count == 1 ? "" : "s", text));
  }
  if (!others.empty()) {
    const std::size_t shown = std::min<std::size_t>(others.size(), 3);
    std::string names = fmt::format("{}", fmt::join(others.begin(), others.begin() + static_cast<std::ptrdiff_t>(shown), ", "));
    if (others.size() > shown) names += ", ...";
    const std::string what = fmt::format("{} director{} under runs/ {} no run of this sweep ({})", others.size(),
                                         others.size() == 1 ? "y" : "ies", others.size() == 1 ? "is" : "are", names);
    lines.push_back(pruned ? "removed " + what
                           : what + "; not in results.csv, left as they are (--prune removes them)");
  }
  return fmt::format("{}", fmt::join(lines, "\n"));
}

std::string sweepsName(std::span<const SweepPlan> plans) {
  const std::string first = plans.front().source.stem().string();
  return plans.size() == 1 ? first : fmt::format("{} and {} more", first, plans.size() - 1);
}

bool runFinished(const SweepPlan& plan, std::size_t run) {
  const fs::path directory = plan.out / "runs" / plan.runs[run].name;
  if (plan.runs[run].identity.configuration.is_null()) {
    // An array task (RunCheck::none): its submission cleared every stale run already.
    return fs::exists(output::summaryPath(directory));
  }
  return mayReuse(directory, plan.runs[run].identity).reuse;
}

fs::path runLog(const SweepPlan& plan, std::size_t run) { return plan.out / "logs" / (plan.runs[run].name + ".log"); }

std::string progressLine(const std::string& sweep_name, const Progress& p) {
  return fmt::format(
      "sweep {}: {}/{} runs done, {} running, {} pending, {} failed, {} skipped as finished, {} redone, about {:.0f} s left",
      sweep_name, p.done, p.total, p.running, p.pending, p.failed, p.skipped, p.redone, p.seconds_left);
}

std::vector<WorkerOutcome> runWorkers(std::span<const SweepPlan> plans, const std::vector<PlannedRun>& todo,
                                      std::size_t skipped, std::size_t redone, int workers, const RunCommand& run_command,
                                      const PlanDone& plan_done) {
  for (const SweepPlan& plan : plans) fs::create_directories(plan.out / "logs");
  std::vector<std::size_t> plan_left(plans.size(), 0);  // each plan's runs not done yet
  for (const PlannedRun& r : todo) ++plan_left[r.plan];

  interrupt::install(interrupt::SecondSignal::is_caught);
  const std::string name = sweepsName(plans);
  std::vector<Worker> running;
  std::vector<WorkerOutcome> outcomes(plans.size());
  std::size_t next = 0, done = 0, failed = 0;
  double busy_seconds = 0.0;
  auto progress = [&] {
    const std::size_t left = todo.size() - done;
    const double eta = done > 0 ? busy_seconds / static_cast<double>(done) * static_cast<double>(left) /
                                      static_cast<double>(std::max(1, workers))
                                : 0.0;
    fmt::print(stderr, "{}\n",
               progressLine(name, {done + skipped, todo.size() + skipped, running.size(), todo.size() - next, failed,
                                   skipped, eta, redone}));
  };
  progress();
  while ((next < todo.size() || !running.empty()) && !interrupt::requested()) {
    while (next < todo.size() && static_cast<int>(running.size()) < workers) {
      const PlannedRun r = todo[next++];
      const SweepPlan& plan = plans[r.plan];
      crash::SharedBeacon beacon;
      const pid_t pid = startRun(plan, plan.runs[r.run], run_command, runLog(plan, r.run), beacon);
      running.push_back({pid, r, std::chrono::steady_clock::now(), std::move(beacon)});
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) continue;  // interrupted by a signal
    const auto it = std::find_if(running.begin(), running.end(), [pid](const Worker& w) { return w.pid == pid; });
    if (it == running.end()) continue;
    busy_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - it->started).count();
    const PlannedRun r = it->run;
    ++done;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      const Failure failure = failureOf(plans[r.plan], r.run, status, it->beacon.get());
      WorkerOutcome& outcome = outcomes[r.plan];
      outcome.errors[r.run] = failure.record;
      if (!failure.death.empty()) outcome.deaths[r.run] = failure.death;
      ++failed;
      fmt::print(stderr, "sweep {}: run {} failed: {}\n", name, runLabel(plans, r), failure.record);
    }
    running.erase(it);
    progress();
    if (--plan_left[r.plan] == 0 && plan_done) plan_done(r.plan, outcomes[r.plan]);
  }
  if (interrupt::requested()) {
    stopWorkers(plans, running);
    for (WorkerOutcome& outcome : outcomes) outcome.interrupted = true;
  }
  return outcomes;
}

void refuseSharedDirectories(std::span<const SweepPlan> plans) {
  std::map<fs::path, const SweepPlan*> seen;
  for (const SweepPlan& plan : plans) {
    const auto [at, added] = seen.emplace(fs::absolute(plan.out).lexically_normal(), &plan);
    if (!added) {
      throw InputError(fmt::format("{} and {}: both sweep into {}; give each its own `out`", at->second->source.string(),
                                   plan.source.string(), plan.out.string()));
    }
  }
}

int runSweeps(std::span<const SweepPlan> plans, int workers, const RunCommand& run_command) {
  std::vector<PlannedRun> todo;
  std::size_t runs = 0, redone = 0;
  for (std::size_t p = 0; p < plans.size(); ++p) {
    const SweepPlan& plan = plans[p];
    const StaleRuns stale = clearStaleRuns(plan);
    if (!stale.empty()) fmt::print(stderr, "sweep {}: {}\n", plan.source.stem().string(), stale.describe());
    redone += stale.count;
    runs += plan.runs.size();
    for (std::size_t k = 0; k < plan.runs.size(); ++k) {
      if (!runFinished(plan, k)) todo.push_back({p, k});
    }
  }
  // A sweep's results.csv as soon as its last run is done, while the other sweeps' runs go on
  // (a fit scores a candidate so), then those of the sweeps that had nothing to run.
  std::vector<bool> written(plans.size(), false);
  bool failed = false;
  auto finish = [&](std::size_t p, const WorkerOutcome& outcome) {
    const SweepPlan& plan = plans[p];
    writeResults(plan, outcome.errors);
    fmt::print(stderr, "sweep {}: {} runs, {} -> {}\n", plan.source.stem().string(), plan.runs.size(),
               failedText(plan, outcome), (plan.out / "results.csv").string());
    failed = failed || !outcome.errors.empty();
    written[p] = true;
  };
  const std::vector<WorkerOutcome> outcomes =
      runWorkers(plans, todo, runs - todo.size(), redone, workers, run_command, finish);
  if (outcomes.front().interrupted) {
    fmt::print(stderr, "sweep {}: interrupted; run it again to finish the remaining runs\n", sweepsName(plans));
    return 130;
  }
  for (std::size_t p = 0; p < plans.size(); ++p) {
    if (!written[p]) finish(p, outcomes[p]);
  }
  return failed ? 1 : 0;
}

}  // namespace jamlab::sweep
