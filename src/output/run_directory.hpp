#pragma once
// A run's output directory, written under a temporary name beside its final one and
// renamed into place only when the run completes, so a failed or interrupted run leaves
// no half-written directory where a finished one is expected.

#include <filesystem>

namespace jamlab::output {

class RunDirectory {
 public:
  // Starts a fresh `<final>.partial` directory (removing a stale one); InputError if the
  // final path is a file.
  explicit RunDirectory(std::filesystem::path final_path);
  ~RunDirectory();  // removes the partial directory unless committed
  RunDirectory(const RunDirectory&) = delete;
  RunDirectory& operator=(const RunDirectory&) = delete;

  // Where a run bound for final_path is written until it completes: `<final>.partial`.
  static std::filesystem::path partialPath(const std::filesystem::path& final_path);

  const std::filesystem::path& path() const { return partial_; }  // where to write now
  const std::filesystem::path& finalPath() const { return final_; }

  // Replaces any earlier run at the final path with this one.
  void commit();

 private:
  std::filesystem::path final_;
  std::filesystem::path partial_;
  bool committed_ = false;
};

}  // namespace jamlab::output
