#include <fmt/format.h>

#include <unistd.h>

#include <cstdlib>

#include "common/errors.hpp"
#include "sumo/libraries.hpp"
#include "sumo/session.hpp"

#ifndef JAMLAB_SUMO_GUI
#error "JAMLAB_SUMO_GUI must name the sumo-gui program"
#endif

namespace jamlab::sumo {

std::unique_ptr<Session> openSession(const SessionOptions& options) {
  return options.live_view.enabled ? over_traci::open(options) : in_process::open(options);
}

void checkLiveViewPossible() {
  // sumo-gui is an X11 program (FOX toolkit); under Wayland it runs on XWayland's DISPLAY.
  const char* display = std::getenv("DISPLAY");
  if (display == nullptr || *display == '\0') {
    throw InputError("--gui needs a display and DISPLAY is not set (run without --gui, or under xvfb-run)");
  }
  if (access(JAMLAB_SUMO_GUI, X_OK) != 0) {
    throw InputError(fmt::format("--gui needs sumo-gui, and {} is not there (apt-get install sumo)", JAMLAB_SUMO_GUI));
  }
}

std::string version() { return in_process::version(); }

}  // namespace jamlab::sumo
