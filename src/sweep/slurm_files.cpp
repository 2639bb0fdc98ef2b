#include "sweep/slurm_files.hpp"

#include <fmt/format.h>
#include <fmt/os.h>
#include <unistd.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "common/errors.hpp"

namespace jamlab::sweep::slurm {

namespace fs = std::filesystem;

namespace {

fs::path jobFile(const SweepPlan& plan) { return slurmDirectory(plan) / "job.json"; }

}  // namespace

fs::path slurmDirectory(const SweepPlan& plan) { return plan.out / "slurm"; }
fs::path scriptFile(const SweepPlan& plan) { return slurmDirectory(plan) / "sweep.sbatch"; }
std::string sweepName(const SweepPlan& plan) { return plan.source.stem().string(); }

std::string collectCommand(const SweepPlan& plan) {
  return fmt::format("jamlab sweep {} --out {} --collect", fs::absolute(plan.source).lexically_normal().string(),
                     fs::absolute(plan.out).lexically_normal().string());
}

std::string collectCommand(std::span<const SweepPlan> plans) {
  if (plans.size() == 1) return collectCommand(plans.front());
  std::string command = "jamlab sweep";
  for (const SweepPlan& plan : plans) command += fmt::format(" {}", fs::absolute(plan.source).lexically_normal().string());
  return command + " --collect";
}

long taskOf(const JobRecord& job, std::size_t run) {
  return static_cast<long>((job.first_run + run) / static_cast<std::size_t>(job.runs_per_task));
}

void writeAtomically(const fs::path& file, const std::string& text) {
  fs::path partial = file;
  partial += fmt::format(".{}.partial", getpid());
  {
    auto out = fmt::output_file(partial.string());
    out.print("{}", text);
  }
  fs::rename(partial, file);
}

std::optional<JobRecord> readJobRecord(const SweepPlan& plan) {
  std::ifstream in(jobFile(plan));
  if (!in) return std::nullopt;
  const auto json = nlohmann::json::parse(in, nullptr, false);
  if (!json.is_object() || !json.contains("job_id") || !json["job_id"].is_string() ||
      !json.contains("runs_per_task") || !json["runs_per_task"].is_number_integer() ||
      json["runs_per_task"].get<long>() < 1 ||
      (json.contains("first_run") && !json["first_run"].is_number_unsigned())) {
    throw InputError(
        fmt::format("{}: not a job record jamlab wrote (job_id, runs_per_task, first_run)", jobFile(plan).string()));
  }
  return JobRecord{json["job_id"].get<std::string>(), json["runs_per_task"].get<long>(),
                   json.value("first_run", std::size_t{0})};
}

void writeJobRecord(const SweepPlan& plan, const JobRecord& record) {
  nlohmann::ordered_json json;
  json["job_id"] = record.job_id;
  json["runs_per_task"] = record.runs_per_task;
  json["first_run"] = record.first_run;
  writeAtomically(jobFile(plan), json.dump(2) + "\n");
}

}  // namespace jamlab::sweep::slurm
