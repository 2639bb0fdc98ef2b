#include "app/sweep_server.hpp"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <optional>
#include <utility>

#include "common/errors.hpp"
#include "common/interrupt.hpp"

namespace jamlab::app {
namespace {

struct Request {
  std::vector<std::string> arguments;
  std::string log;
};

Request parseRequest(const std::string& line, std::size_t number) {
  const auto json = nlohmann::json::parse(line, nullptr, false);
  const bool valid = json.is_object() && json.contains("arguments") && json["arguments"].is_array() &&
                     json.contains("log") && json["log"].is_string() && !json["log"].get<std::string>().empty() &&
                     std::all_of(json["arguments"].begin(), json["arguments"].end(),
                                 [](const nlohmann::json& a) { return a.is_string(); });
  if (!valid) {
    throw InputError(fmt::format(
        "sweep-server: request {} is not {{\"arguments\": [strings], \"log\": \"file\"}} on one line", number));
  }
  return {json["arguments"].get<std::vector<std::string>>(), json["log"].get<std::string>()};
}

// The next line of stdin; none at its end or once a signal asked the server to stop.
std::optional<std::string> nextLine(std::string& buffer) {
  while (!interrupt::requested()) {
    if (const auto newline = buffer.find('\n'); newline != std::string::npos) {
      std::string line = buffer.substr(0, newline);
      buffer.erase(0, newline + 1);
      return line;
    }
    char chunk[4096];
    const ssize_t n = read(STDIN_FILENO, chunk, sizeof chunk);
    if (n > 0) {
      buffer.append(chunk, static_cast<std::size_t>(n));
    } else if (n == 0 && buffer.find_first_not_of(" \t\r") != std::string::npos) {
      return std::exchange(buffer, {});  // a last request without its newline
    } else if (n == 0 || errno != EINTR) {
      return std::nullopt;
    }
  }
  return std::nullopt;
}

// In the forked process: the request's own output and death with the server. SIGINT and
// SIGTERM stay blocked until the sweep installs its handler (interrupt::install unblocks them),
// as a sweep's workers do: one passed on sooner waits for it.
[[noreturn]] void runInChild(const Request& request, pid_t server, const CommandLine& run_command_line) {
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  if (getppid() != server) _exit(128 + SIGKILL);  // the server died before prctl
  const int log = open(request.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log < 0) {
    fmt::print(stderr, "jamlab: error: sweep-server: cannot write {}: {}\n", request.log, std::strerror(errno));
    _exit(kExitInputError);
  }
  const int nothing = open("/dev/null", O_RDONLY | O_CLOEXEC);
  dup2(nothing, STDIN_FILENO);
  dup2(log, STDOUT_FILENO);
  dup2(log, STDERR_FILENO);
  close(nothing);
  close(log);
  std::vector<std::string> arguments{"jamlab", "sweep"};
  arguments.insert(arguments.end(), request.arguments.begin(), request.arguments.end());
  const int status = run_command_line(arguments);
  // The sweep has closed what it opened (its lock, results.csv) by now; what is left is its
  // output, flushed here, and the static objects of the 224 libraries libsumo brings, whose
  // destructors (FOX, OpenSceneGraph, ...) took 60 ms of a 90 ms request touching pages
  // copied from the server for nothing. So no std::exit: flushed, then gone.
  std::fflush(nullptr);
  _exit(status);
}

// Runs one request in a forked process and returns its exit status (128 + a signal that ended it).
int serve(const Request& request, const CommandLine& run_command_line) {
  const pid_t server = getpid();
  std::fflush(nullptr);  // nothing buffered in the server is written twice
  const pid_t pid = interrupt::forkHoldingInterrupts();
  if (pid < 0) throw SimulationError(fmt::format("sweep-server: cannot fork: {}", std::strerror(errno)));
  if (pid == 0) runInChild(request, server, run_command_line);
  interrupt::passOnTo(pid);
  if (interrupt::requested()) kill(pid, interrupt::signal());  // one that came before passOnTo
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw SimulationError(fmt::format("sweep-server: waitpid: {}", std::strerror(errno)));
  }
  interrupt::passOnTo(0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

int serveSweeps(const CommandLine& run_command_line) {
  // No SA_RESTART: a read waiting for the next request fails with EINTR.
  interrupt::install(interrupt::SecondSignal::is_caught);
  std::string buffer;
  std::size_t number = 0;
  while (const std::optional<std::string> line = nextLine(buffer)) {
    const Request request = parseRequest(*line, ++number);
    const int status = serve(request, run_command_line);
    fmt::print("{}\n", nlohmann::json{{"status", status}}.dump());
    std::fflush(stdout);
    if (interrupt::requested()) break;
  }
  return interrupt::requested() ? 128 + interrupt::signal() : 0;
}

}  // namespace jamlab::app
