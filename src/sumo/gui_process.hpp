#pragma once
// sumo-gui as a child process that jamlab drives over TraCI (libtraci), for a live view.

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

#include "sumo/session.hpp"

namespace jamlab::sumo {

class GuiProcess {
 public:
  GuiProcess() = default;
  ~GuiProcess();  // stops a sumo-gui that is still running
  GuiProcess(const GuiProcess&) = delete;
  GuiProcess& operator=(const GuiProcess&) = delete;

  // Starts sumo-gui with SUMO's `arguments` on a free local port, running at once with the
  // view's delay and settings, quitting when jamlab closes the connection; its own output
  // goes to sumo-gui.out beside `log`. Returns once libtraci is connected to it;
  // SimulationError if sumo-gui exits first or does not answer within a minute.
  void start(const std::filesystem::path& log, std::vector<std::string> arguments, const LiveView& view);
  // After the connection is closed: reaps sumo-gui, stopping it if it does not quit.
  void waitForExit();

 private:
  bool exited(int& status);

  pid_t pid_ = -1;
  std::filesystem::path output_;
};

}  // namespace jamlab::sumo
