#include "sweep/slurm_batch.hpp"

#include <fmt/format.h>

#include <cctype>
#include <cstdlib>
#include <string_view>
#include <utility>

#include "common/errors.hpp"
#include "sweep/slurm_files.hpp"

namespace jamlab::sweep::slurm {

namespace fs = std::filesystem;

namespace {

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

// The header comment: what the array runs and where.
std::string describeArray(std::span<const SweepPlan> plans, const SlurmOptions& options, const fs::path& script_file) {
  const int r = options.runs_per_task;
  const std::string slice = r == 1 ? "run i" : fmt::format("runs i*{} .. i*{}+{}", r, r, r - 1);
  const fs::path out = fs::absolute(plans.front().out).lexically_normal();
  const std::string collect = collectCommand(plans);
  if (plans.size() == 1) {
    return fmt::format(
        "# jamlab sweep {} as one Slurm job array, written by `jamlab sweep --slurm`.\n"
        "# Array task i runs the sweep's {} (in results.csv's order) unless finished already,\n"
        "# {} at once, each into {}/runs/<run> with its log in logs/<run>.log, as a local sweep does.\n"
        "# Submit it by hand with `sbatch {}`; `{}` then writes results.csv.\n",
        fs::absolute(plans.front().source).lexically_normal().string(), slice, options.cpus_per_task, out.string(),
        script_file.string(), collect);
  }
  std::string text = fmt::format(
      "# jamlab sweep of {} sweep files as one Slurm job array, written by `jamlab sweep --slurm`.\n"
      "# Array task i runs {} of their runs, one sweep after the other, each in its\n"
      "# results.csv's order, unless finished already, {} at once, each into its sweep's runs/<run>\n"
      "# with its log in logs/<run>.log, as a local sweep does. The sweeps and their directories:\n",
      plans.size(), slice, options.cpus_per_task);
  for (const SweepPlan& plan : plans) {
    text += fmt::format("#   {} -> {}\n", fs::absolute(plan.source).lexically_normal().string(),
                        fs::absolute(plan.out).lexically_normal().string());
  }
  return text + fmt::format("# The tasks' output goes to {}/slurm.\n"
                            "# Submit it by hand with `sbatch {}`; `{}` then writes each sweep's results.csv.\n",
                            out.string(), script_file.string(), collect);
}

// The line that runs one task: the sweep files (one with its --out; several each with its own `out`).
std::string taskCommand(std::span<const SweepPlan> plans, const SlurmOptions& options, const fs::path& jamlab_binary) {
  std::string command;
  if (plans.size() > 1) {
    // A sweep file without `out` sweeps into runs/<name> under the directory it was submitted from.
    command += fmt::format("cd {}\n", shellQuoted(fs::current_path().string()));
  }
  command += fmt::format("exec {} sweep", shellQuoted(fs::absolute(jamlab_binary).string()));
  for (const SweepPlan& plan : plans) {
    command += fmt::format(" {}", shellQuoted(fs::absolute(plan.source).lexically_normal().string()));
  }
  if (plans.size() == 1) {
    command += fmt::format(" --out {}", shellQuoted(fs::absolute(plans.front().out).lexically_normal().string()));
  }
  command += fmt::format(" --slurm-task \"$SLURM_ARRAY_TASK_ID\" --runs-per-task {} -j \"${{SLURM_CPUS_PER_TASK:-1}}\"",
                         options.runs_per_task);
  for (const std::string& argument : options.run_limits.arguments()) command += fmt::format(" {}", shellQuoted(argument));
  return command + "\n";
}

}  // namespace

std::string batchScript(std::span<const SweepPlan> plans, const SlurmOptions& options, const std::vector<long>& tasks,
                        const fs::path& jamlab_binary) {
  // The tasks' output goes to the first sweep's slurm/ directory.
  const fs::path out = fs::absolute(plans.front().out).lexically_normal();
  checkSbatchValue("--out", out.string());
  if (out.string().find('%') != std::string::npos) {
    throw InputError(fmt::format("--out {}: sbatch's --output would read its '%' as a pattern", out.string()));
  }
  std::string job_name = "jamlab-";
  for (char c : sweepsName(plans)) job_name += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' ? c : '_';

  std::string script = "#!/bin/bash\n" + describeArray(plans, options, out / "slurm" / "sweep.sbatch");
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
  return script + taskCommand(plans, options, jamlab_binary);
}

}  // namespace jamlab::sweep::slurm
