#include "app/fit_command.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "common/errors.hpp"

namespace jamlab::app {

namespace fs = std::filesystem;

fs::path fitDriver(const fs::path& binary) {
  return (binary.parent_path() / ".." / "share" / "jamlab" / "python" / "fit_driver.py").lexically_normal();
}

int runFit(const FitRequest& request) {
  const fs::path binary = fs::read_symlink("/proc/self/exe");
  const fs::path driver = fitDriver(binary);
  if (access(JAMLAB_PYTHON, X_OK) != 0) {
    throw InputError(fmt::format("jamlab fit needs Python 3 at {}: install Debian's python3 and python3-optuna",
                                 JAMLAB_PYTHON));
  }
  if (!fs::is_regular_file(driver)) {
    throw SimulationError(fmt::format("jamlab fit: its driver {} is missing (an incomplete build or install)",
                                      driver.string()));
  }
  std::vector<std::string> arguments{JAMLAB_PYTHON, driver.string(), "--jamlab", binary.string(),
                                     request.study.string()};
  if (request.trials) arguments.push_back(fmt::format("--trials={}", *request.trials));
  if (request.workers) arguments.push_back(fmt::format("--jobs={}", *request.workers));
  if (!request.out.empty()) arguments.push_back("--out=" + request.out.string());
  if (request.slurm) arguments.emplace_back("--slurm");
  for (const std::string& option : request.slurm_arguments) arguments.push_back("--slurm-arg=" + option);
  std::vector<char*> argv;
  for (std::string& a : arguments) argv.push_back(a.data());
  argv.push_back(nullptr);
  execv(JAMLAB_PYTHON, argv.data());
  throw SimulationError(fmt::format("jamlab fit: cannot start {}: {}", JAMLAB_PYTHON, std::strerror(errno)));
}

}  // namespace jamlab::app
