#include "sumo/gui_process.hpp"

#include <fmt/format.h>

#include <libsumo/libtraci.h>

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <exception>
#include <thread>

#include "common/errors.hpp"
#include "common/last_line.hpp"

#ifndef JAMLAB_SUMO_GUI
#error "JAMLAB_SUMO_GUI must name the sumo-gui program"
#endif

extern char** environ;

namespace jamlab::sumo {
namespace {

using namespace std::chrono_literals;

constexpr auto kConnectTimeout = 60s;  // sumo-gui loads its fonts, textures and the scenario first
constexpr auto kQuitTimeout = 10s;     // from closing the connection to sumo-gui's exit
constexpr auto kPoll = 100ms;

// A TCP port on the loopback that nothing listens on now (the kernel picks it).
int freeLocalPort() {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw SimulationError(fmt::format("cannot open a socket for sumo-gui: {}", std::strerror(errno)));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  socklen_t length = sizeof address;
  const bool ok = bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0 &&
                  getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) == 0;
  ::close(fd);
  if (!ok) throw SimulationError(fmt::format("cannot find a free port for sumo-gui: {}", std::strerror(errno)));
  return ntohs(address.sin_port);
}

std::string describe(int status) {
  if (WIFEXITED(status)) return fmt::format("exit status {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return fmt::format("signal {}", WTERMSIG(status));
  return "stopped";
}

}  // namespace

GuiProcess::~GuiProcess() {
  if (pid_ <= 0) return;
  kill(pid_, SIGTERM);
  int status = 0;
  waitpid(pid_, &status, 0);
}

bool GuiProcess::exited(int& status) {
  if (pid_ <= 0) return true;
  if (waitpid(pid_, &status, WNOHANG) != pid_) return false;
  pid_ = -1;
  return true;
}

void GuiProcess::start(const std::filesystem::path& log, std::vector<std::string> arguments, const LiveView& view) {
  // libtraci writes to its socket without MSG_NOSIGNAL (even to say goodbye after a failed
  // connect): a sumo-gui that is gone must be an error jamlab reports, not a SIGPIPE death.
  signal(SIGPIPE, SIG_IGN);
  const int port = freeLocalPort();
  output_ = log.parent_path() / "sumo-gui.out";
  arguments.insert(arguments.begin(), JAMLAB_SUMO_GUI);
  for (const std::string& a : {std::string("--remote-port"), std::to_string(port), std::string("--start"),
                               std::string("--quit-on-end"), std::string("--delay"), std::to_string(view.delay)}) {
    arguments.push_back(a);
  }
  if (!view.view_settings.empty()) {
    arguments.push_back("--gui-settings-file");
    arguments.push_back(view.view_settings.string());
  }
  std::vector<char*> argv;
  for (std::string& a : arguments) argv.push_back(a.data());
  argv.push_back(nullptr);

  // Its own process group, so that Ctrl-C reaches jamlab alone and jamlab closes it cleanly.
  posix_spawn_file_actions_t files;
  posix_spawnattr_t attributes;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, output_.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&files, STDOUT_FILENO, STDERR_FILENO);
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETPGROUP);
  posix_spawnattr_setpgroup(&attributes, 0);
  const int spawned = posix_spawn(&pid_, argv.front(), &files, &attributes, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  posix_spawnattr_destroy(&attributes);
  if (spawned != 0) {
    pid_ = -1;
    throw SimulationError(fmt::format("cannot start {}: {}", JAMLAB_SUMO_GUI, std::strerror(spawned)));
  }

  // libtraci's own retries sleep a second each and print every attempt; these ask once
  // per poll, and notice at once when sumo-gui has given up (no display, a bad scenario).
  const auto deadline = std::chrono::steady_clock::now() + kConnectTimeout;
  for (;;) {
    try {
      libtraci::Simulation::init(port, 0);
      return;
    } catch (const std::exception&) {
      // Not listening yet.
    }
    int status = 0;
    if (exited(status)) {
      // sumo-gui's last line says why it gave up.
      const std::string why = lastLine(output_);
      throw SimulationError(fmt::format("sumo-gui stopped ({}) before jamlab could connect: {}", describe(status),
                                        why.empty() ? "it printed nothing" : why));
    }
    if (std::chrono::steady_clock::now() > deadline) {
      throw SimulationError(fmt::format("sumo-gui did not accept jamlab's connection within {} s (see sumo-gui.out)",
                                        kConnectTimeout.count()));
    }
    std::this_thread::sleep_for(kPoll);
  }
}

void GuiProcess::waitForExit() {
  int status = 0;
  for (const auto deadline = std::chrono::steady_clock::now() + kQuitTimeout; !exited(status);) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid_, SIGTERM);
      waitpid(pid_, &status, 0);
      pid_ = -1;
      return;
    }
    std::this_thread::sleep_for(kPoll);
  }
}

}  // namespace jamlab::sumo
