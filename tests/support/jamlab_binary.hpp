#pragma once
// Running the real `jamlab` binary from a test, its output captured in files.

#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include "support/files.hpp"

#ifndef JAMLAB_BINARY
#error "JAMLAB_BINARY must name the jamlab executable"
#endif

namespace jamlab::testing {

struct Outcome {
  int status;  // the exit status; -1 if a signal ended the process
  std::string stdout_text;
  std::string stderr_text;
};

// `arguments` go through the shell, quoted as the test needs; `launcher` goes before the
// binary (`env -u DISPLAY`, `xvfb-run -a`).
inline Outcome runJamlab(const ScratchDirectory& dir, const std::string& arguments, const std::string& launcher = "") {
  const std::string command = launcher + " " + std::string(JAMLAB_BINARY) + " " + arguments + " > " +
                              (dir / "stdout").string() + " 2> " + (dir / "stderr").string();
  const int raw = std::system(command.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, readFile(dir / "stdout"), readFile(dir / "stderr")};
}

}  // namespace jamlab::testing
