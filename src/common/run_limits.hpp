#pragma once
// Limits a user sets on one run (`--run-timeout`, `--run-memory`; none by default). A thread
// of the run's own process looks at them every 20 ms and, once one is passed, says so as a
// crash does (common/crash_report.hpp: one line on stderr with the simulated time and the
// law, the marker in the partial directory) and ends the process with exit status 124,
// whatever the run is doing — a law that never returns included. Memory is the process's
// resident set (what it holds in RAM), not its address space: libsumo and Python map far
// more than they touch, and a law refused an allocation would fail in its own way, not
// say that the limit stopped it.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace jamlab {

inline constexpr int kExitRunLimit = 124;  // as timeout(1) exits when its command overran

struct RunLimits {
  double timeout = 0.0;      // s of wall time from the run's start; 0: none
  std::uint64_t memory = 0;  // bytes resident; 0: none
  std::string memory_text;   // as the user wrote it ("300M"), for the messages

  bool any() const { return timeout > 0.0 || memory > 0; }
  // The options that set them again, for a Slurm task's command line.
  std::vector<std::string> arguments() const;
};

// "300M" in bytes: a number with K, M, G or T (powers of 1024), or without one in MB, as
// sbatch --mem takes it; nullopt if the text is no positive size.
std::optional<std::uint64_t> parseMemorySize(std::string_view text);

// Starts the thread that watches the limits; does nothing if none is set.
void watchRunLimits(const RunLimits& limits);

}  // namespace jamlab
