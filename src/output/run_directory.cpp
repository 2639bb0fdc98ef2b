#include "output/run_directory.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <stdio.h>

#include <system_error>

#include "common/errors.hpp"

namespace jamlab::output {
namespace fs = std::filesystem;

fs::path RunDirectory::partialPath(const fs::path& final_path) {
  fs::path partial = final_path;
  partial += ".partial";
  return partial;
}

RunDirectory::RunDirectory(fs::path final_path) : final_(std::move(final_path)) {
  if (fs::exists(final_) && !fs::is_directory(final_)) {
    throw InputError(fmt::format("{} is a file, not a run directory; choose another --out", final_.string()));
  }
  partial_ = partialPath(final_);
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
  // An earlier run is swapped out in one step (Linux's RENAME_EXCHANGE), so the final path
  // never stands empty, and removed from where the partial one was. Without an earlier run,
  // or where the file system cannot exchange, a plain rename.
  if (fs::is_directory(final_) &&
      renameat2(AT_FDCWD, partial_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) == 0) {
    committed_ = true;
    std::error_code ignored;  // the new run is in place; a leftover of the old one is harmless
    fs::remove_all(partial_, ignored);
    return;
  }
  std::error_code ec;
  fs::remove_all(final_, ec);
  fs::rename(partial_, final_, ec);
  if (ec) throw SimulationError(fmt::format("cannot move {} to {}: {}", partial_.string(), final_.string(), ec.message()));
  committed_ = true;
}

}  // namespace jamlab::output
