#include "sweep/slurm_queue.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <sstream>
#include <string_view>

#include "common/errors.hpp"
#include "sweep/external_program.hpp"

namespace jamlab::sweep::slurm {

bool isPending(const std::string& state) { return state == "PENDING" || state == "REQUEUED" || state == "REQUEUE_HOLD"; }

bool isActive(const std::string& state) {
  return isPending(state) || state == "RUNNING" || state == "CONFIGURING" || state == "COMPLETING" ||
         state == "SUSPENDED" || state == "RESIZING" || state == "STAGE_OUT" || state == "SIGNALING" ||
         state == "REQUEUE_FED" || state == "RESV_DEL_HOLD" || state == "STOPPED";
}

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

long maxArraySize(const std::filesystem::path& scontrol) {
  const ProgramResult config = runProgram(scontrol, {"show", "config"});
  if (config.status != 0) {
    throw InputError(fmt::format("--slurm: cannot read the cluster's MaxArraySize (scontrol show config): {}",
                                 config.reason()));
  }
  // "MaxArraySize            = 1001"
  constexpr std::string_view key = "MaxArraySize";
  std::istringstream lines(config.out);
  std::string line;
  while (std::getline(lines, line)) {
    const auto equals = line.find('=');
    if (!line.starts_with(key) || equals == std::string::npos || line.find_first_not_of(' ', key.size()) != equals) {
      continue;
    }
    char* end = nullptr;
    const long value = std::strtol(line.c_str() + equals + 1, &end, 10);
    if (end != line.c_str() + equals + 1 && value > 0) return value;
  }
  throw InputError("--slurm: `scontrol show config` names no MaxArraySize");
}

}  // namespace jamlab::sweep::slurm
