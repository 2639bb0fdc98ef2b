#pragma once
// `jamlab fit STUDY.toml`: the optimisation loop is Python (Optuna, python/jamlab_fit); this
// finds its driver beside the binary and replaces the process with it (Debian's python3), so
// that signals and the exit status are the driver's own. docs/fit.md.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace jamlab::app {

struct FitRequest {
  std::filesystem::path study;
  std::optional<int> trials;
  std::optional<int> workers;
  std::filesystem::path out;
  bool slurm = false;
  std::vector<std::string> slurm_arguments;  // options for each `jamlab sweep --slurm`, e.g. --partition=short
};

// The driver: <binary's directory>/../share/jamlab/python/fit_driver.py, the same in the
// build tree (a link to the checkout's python/) and after `cmake --install`.
std::filesystem::path fitDriver(const std::filesystem::path& binary);

// Execs the driver; returns only if it cannot (InputError: no Python; SimulationError: no driver).
int runFit(const FitRequest& request);

}  // namespace jamlab::app
