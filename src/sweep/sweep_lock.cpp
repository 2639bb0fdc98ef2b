#include "sweep/sweep_lock.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <string>

#include "common/errors.hpp"
#include "common/last_line.hpp"

namespace jamlab::sweep {

SweepLock::SweepLock(const std::filesystem::path& sweep_directory) : file_(sweep_directory / "sweep.lock") {
  std::filesystem::create_directories(sweep_directory);
  // The holder removes the file as it ends, so a sweep may lock a file just removed: it holds
  // the lock only if the file it locked is still the one at the path, else it tries again.
  while (true) {
    fd_ = open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw InputError(fmt::format("{}: cannot open: {}", file_.string(), std::strerror(errno)));
    if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      close(fd_);
      const std::string holder = lastLine(file_);
      throw InputError(fmt::format("{}: another sweep is running in this directory{}; wait for it to end",
                                   sweep_directory.string(), holder.empty() ? "" : " (" + holder + ")"));
    }
    struct stat locked {};
    struct stat at_path {};
    if (fstat(fd_, &locked) == 0 && stat(file_.c_str(), &at_path) == 0 && locked.st_ino == at_path.st_ino &&
        locked.st_dev == at_path.st_dev) {
      break;
    }
    close(fd_);
  }
  std::array<char, 256> host{};
  gethostname(host.data(), host.size() - 1);
  const std::string holder = fmt::format("pid {} on {}\n", getpid(), host.data());
  // The holder's name is only for the message above: the lock holds even if writing it fails.
  if (ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t written = write(fd_, holder.data(), holder.size());
  }
}

// Removed while still held, so that no other sweep can have locked it meanwhile.
SweepLock::~SweepLock() {
  unlink(file_.c_str());
  close(fd_);
}

}  // namespace jamlab::sweep
