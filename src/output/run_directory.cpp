#include "output/run_directory.hpp"

#include <fmt/format.h>

#include <system_error>

#include "common/errors.hpp"

namespace jamlab::output {
namespace fs = std::filesystem;

RunDirectory::RunDirectory(fs::path final_path) : final_(std::move(final_path)) {
  partial_ = final_;
  partial_ += ".partial";
  std::error_code ec;
  fs::remove_all(partial_, ec);
  if (!fs::create_directories(partial_, ec) || ec) {
    throw InputError(fmt::format("cannot create the run directory {}: {}", partial_.string(),
                                 ec ? ec.message() : "it already exists"));
  }
}

RunDirectory::~RunDirectory() {
  if (!committed_) {
    std::error_code ec;
    fs::remove_all(partial_, ec);
  }
}

void RunDirectory::commit() {
  std::error_code ec;
  fs::remove_all(final_, ec);
  fs::rename(partial_, final_, ec);
  if (ec) throw SimulationError(fmt::format("cannot move {} to {}: {}", partial_.string(), final_.string(), ec.message()));
  committed_ = true;
}

}  // namespace jamlab::output
