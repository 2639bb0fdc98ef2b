#include "app/terminal_progress.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <string>

namespace jamlab::app {
namespace {

std::string clockText(double seconds) {
  const auto whole = static_cast<long long>(std::llround(seconds));
  if (whole >= 3600) return fmt::format("{} h {:02} min", whole / 3600, whole % 3600 / 60);
  if (whole >= 60) return fmt::format("{} min {:02} s", whole / 60, whole % 60);
  return fmt::format("{} s", whole);
}

}  // namespace

ProgressReport terminalProgress() {
  if (isatty(STDERR_FILENO) == 0) return {};
  return [](const Progress& p) {
    const std::string eta = p.fraction > 0.0 && p.fraction < 1.0
                                ? fmt::format(", ETA {}", clockText(p.wall_time * (1.0 - p.fraction) / p.fraction))
                                : "";
    fmt::print(stderr, "\r\033[Kjamlab: t = {:.0f} s simulated, {} ({:.1f} %), {} wall{}", p.time, p.done,
               100.0 * p.fraction, clockText(p.wall_time), eta);
    std::fflush(stderr);
  };
}

}  // namespace jamlab::app
