#pragma once
// Running another program (Slurm's sbatch, squeue, sacct) with its input given and both of
// its outputs captured, and finding it on PATH.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace jamlab::sweep {

struct ProgramResult {
  int status;  // exit status; 127 if it could not be started, 128 + the signal that killed it
  std::string out;
  std::string err;
  // Its last non-empty stderr line without a "sbatch: error: " prefix: the program's reason.
  std::string reason() const;
};

// The program's path in the first PATH entry that has it executable.
std::optional<std::filesystem::path> findOnPath(const std::string& program);

// Runs `program` with `arguments`, `input` on its stdin, and waits for it. Throws
// SimulationError if it cannot be started at all.
ProgramResult runProgram(const std::filesystem::path& program, const std::vector<std::string>& arguments,
                         const std::string& input = "");

}  // namespace jamlab::sweep
