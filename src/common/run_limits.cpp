#include "common/run_limits.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <thread>

#include "common/crash_report.hpp"
#include "common/format_time.hpp"

namespace jamlab {
namespace {

constexpr auto kLookInterval = std::chrono::milliseconds(20);

// The process's resident set, bytes (/proc/self/statm's second field, in pages); 0 if unread.
std::uint64_t residentBytes() {
  const int fd = open("/proc/self/statm", O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  char text[128];
  const ssize_t n = read(fd, text, sizeof text - 1);
  close(fd);
  if (n <= 0) return 0;
  const char* end = text + n;
  const char* field = std::find(static_cast<const char*>(text), end, ' ');
  std::uint64_t pages = 0;
  if (field == end || std::from_chars(field + 1, end, pages).ec != std::errc()) return 0;
  return pages * static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
}

[[noreturn]] void stop(const std::string& what) {
  crash::reportEnd(what.c_str());
  _exit(kExitRunLimit);
}

}  // namespace

std::vector<std::string> RunLimits::arguments() const {
  std::vector<std::string> arguments;
  if (timeout > 0.0) arguments.insert(arguments.end(), {"--run-timeout", formatNumber(timeout)});
  if (memory > 0) arguments.insert(arguments.end(), {"--run-memory", memory_text});
  return arguments;
}

std::optional<std::uint64_t> parseMemorySize(std::string_view text) {
  double number = 0.0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), number);
  if (error != std::errc() || !std::isfinite(number) || number <= 0.0) return std::nullopt;
  const std::string_view unit(end, static_cast<std::size_t>(text.data() + text.size() - end));
  double scale = 0.0;
  if (unit == "K") scale = 1024.0;
  if (unit == "M" || unit.empty()) scale = 1024.0 * 1024.0;
  if (unit == "G") scale = 1024.0 * 1024.0 * 1024.0;
  if (unit == "T") scale = 1024.0 * 1024.0 * 1024.0 * 1024.0;
  if (scale == 0.0 || number * scale < 1.0 || number * scale > 1e18) return std::nullopt;
  return static_cast<std::uint64_t>(number * scale);
}

void watchRunLimits(const RunLimits& limits) {
  if (!limits.any()) return;
  const auto started = std::chrono::steady_clock::now();
  std::thread([limits, started] {
    while (true) {
      std::this_thread::sleep_for(kLookInterval);
      const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      if (limits.timeout > 0.0 && elapsed >= limits.timeout) {
        stop(fmt::format("stopped at its time limit (--run-timeout {} s)", formatNumber(limits.timeout)));
      }
      const std::uint64_t resident = limits.memory > 0 ? residentBytes() : 0;
      if (resident > limits.memory && limits.memory > 0) {
        stop(fmt::format("stopped at its memory limit (--run-memory {}; {:.0f} MB resident)", limits.memory_text,
                         static_cast<double>(resident) / (1024.0 * 1024.0)));
      }
    }
  }).detach();
}

}  // namespace jamlab
