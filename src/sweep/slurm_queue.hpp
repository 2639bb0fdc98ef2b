#pragma once
// Where a Slurm job array's tasks stand, as squeue (and sacct, where the cluster keeps
// accounting) reports them, and how large an array the cluster takes.

#include <filesystem>
#include <map>
#include <string>

namespace jamlab::sweep::slurm {

struct TaskState {
  std::string state;   // Slurm's: PENDING, RUNNING, COMPLETED, CANCELLED, TIMEOUT, NODE_FAIL, ...
  std::string reason;  // squeue's reason ("None" when there is none)
};

struct ArrayState {
  bool known = false;  // false: Slurm could not be asked (error says why)
  std::string error;
  std::map<long, TaskState> tasks;  // by array index; a task neither squeue nor sacct knows is absent
};

// Waiting for a node (or held for a requeue).
bool isPending(const std::string& state);
// Pending or under way: not ended.
bool isActive(const std::string& state);

// The tasks of array `job_id`. squeue knows the jobs in the controller's memory (ended ones
// for MinJobAge, 300 s by default); sacct, where the cluster keeps accounting, those that
// ended before.
ArrayState queryArray(const std::string& job_id);

// The cluster's MaxArraySize as `scontrol show config` (the program at `scontrol`) reports
// it: an array's task indices must be below it. Throws InputError naming why when scontrol
// cannot tell (no controller answers).
long maxArraySize(const std::filesystem::path& scontrol);

}  // namespace jamlab::sweep::slurm
