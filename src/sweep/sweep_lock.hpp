#pragma once
// One sweep at a time per sweep directory: two sweeps (local, or submitting to Slurm) in the
// same directory would start the same runs into the same `<run>.partial` directories. The
// lock is flock(2) on `<out>/sweep.lock`, released when the holder exits however it exits,
// so a killed sweep never leaves a stale lock; a sweep that ends removes the file.

#include <filesystem>

namespace jamlab::sweep {

class SweepLock {
 public:
  // Creates the sweep directory if need be; throws InputError naming the holder (pid, host)
  // if another process holds the lock.
  explicit SweepLock(const std::filesystem::path& sweep_directory);
  ~SweepLock();
  SweepLock(const SweepLock&) = delete;
  SweepLock& operator=(const SweepLock&) = delete;

 private:
  std::filesystem::path file_;
  int fd_ = -1;
};

}  // namespace jamlab::sweep
