#include "common/crash_report.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <new>
#include <stdexcept>
#include <utility>

namespace jamlab::crash {
namespace {

// Text built into a fixed buffer, cut at its end: nothing here allocates or locks, so a
// signal handler may use it.
class Text {
 public:
  Text(char* buffer, std::size_t size) : buffer_(buffer), size_(size) { buffer_[0] = '\0'; }

  Text& add(const char* text) {
    while (*text != '\0' && length_ + 1 < size_) buffer_[length_++] = *text++;
    buffer_[length_] = '\0';
    return *this;
  }
  Text& add(long long value) {
    char digits[24];
    int n = 0;
    const bool negative = value < 0;
    unsigned long long magnitude = negative ? 0ULL - static_cast<unsigned long long>(value) : static_cast<unsigned long long>(value);
    do {
      digits[n++] = static_cast<char>('0' + magnitude % 10);
      magnitude /= 10;
    } while (magnitude > 0);
    if (negative) add("-");
    char text[2] = {0, 0};
    while (n > 0) {
      text[0] = digits[--n];
      add(text);
    }
    return *this;
  }
  // Seconds to the millisecond, without trailing zeros: "3", "12.5", "0.05".
  Text& addSeconds(double seconds) {
    const long long millis = std::llround(seconds * 1000.0);
    add(millis / 1000);
    long long fraction = millis % 1000;
    if (fraction == 0) return *this;
    char text[5] = {'.', static_cast<char>('0' + fraction / 100), static_cast<char>('0' + fraction / 10 % 10),
                    static_cast<char>('0' + fraction % 10), '\0'};
    for (int last = 3; text[last] == '0'; --last) text[last] = '\0';
    return add(text);
  }
  const char* c_str() const { return buffer_; }
  std::size_t size() const { return length_; }

 private:
  char* buffer_;
  std::size_t size_;
  std::size_t length_ = 0;
};

Beacon own_beacon;
Beacon* current = &own_beacon;

void addSignal(Text& text, int signal) {
  const char* abbreviation = sigabbrev_np(signal);
  const char* name = abbreviation != nullptr ? abbreviation : "?";
  if (signal == SIGABRT) {
    text.add("aborted (SIGABRT)");
  } else if (signal == SIGKILL) {
    text.add("killed (SIGKILL: out of memory?)");
  } else {
    text.add("killed by signal ").add(signal).add(" (SIG").add(name).add(")");
  }
}

// `what`, then when the run is in progress the time it reached and its law.
void addVerdict(Text& text, const Beacon& b, const char* what) {
  text.add(what);
  if (!b.running.load()) return;
  const double time = b.time.load();
  if (time < 0.0) {
    text.add(" before t = 0 s");
  } else {
    text.add(" at t = ").addSeconds(time).add(" s simulated");
  }
  if (b.law[0] != '\0') text.add(", law ").add(b.law);
}

void writeAll(int fd, const char* text, std::size_t size) {
  while (size > 0) {
    const ssize_t n = write(fd, text, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    text += n;
    size -= static_cast<std::size_t>(n);
  }
}

// The verdict into the beacon, its line on stderr, and the marker when the run has its
// directory. Async-signal-safe.
void report(const char* what) {
  Beacon& b = *current;
  Text(b.what, sizeof b.what).add(what);
  Text verdict(b.verdict, sizeof b.verdict);
  addVerdict(verdict, b, what);
  char line_buffer[sizeof b.verdict + sizeof b.marker + 64];
  Text line(line_buffer, sizeof line_buffer);
  line.add("jamlab: ").add(b.verdict);
  if (b.running.load() && b.marker[0] != '\0') {
    // The marker's directory: its path without "/unfinished.txt".
    char directory_buffer[sizeof b.marker];
    Text directory(directory_buffer, sizeof directory_buffer);
    directory.add(b.marker);
    directory_buffer[directory.size() - std::strlen(kMarkerName) - 1] = '\0';
    line.add("; the partial run is in ").add(directory_buffer);
    const int fd = open(b.marker, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd >= 0) {
      writeAll(fd, verdict.c_str(), verdict.size());
      writeAll(fd, "\n", 1);
      close(fd);
    }
  }
  line.add("\n");
  writeAll(STDERR_FILENO, line.c_str(), line.size());
}

bool isTheRunsProcess() {
  const Beacon& b = *current;
  return b.pid == getpid();
}

constexpr int kFatalSignals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTRAP, SIGSYS};
struct sigaction previous_actions[NSIG];

extern "C" void onFatalSignal(int signal, siginfo_t* info, void*) {
  const int saved_errno = errno;
  // A child a law forked is not the run: it dies as it would have.
  if (current->pid == 0 || isTheRunsProcess()) {
    char what_buffer[64];
    Text what(what_buffer, sizeof what_buffer);
    addSignal(what, signal);
    report(what.c_str());
  }
  // The action in place before ours: the default (the process dies by the signal) or a
  // sanitizer's report. A fault recurs when the instruction is retried on return; a signal
  // that was sent (abort's raise, kill) is sent again.
  sigaction(signal, &previous_actions[signal], nullptr);
  if (info == nullptr || info->si_code <= 0) raise(signal);
  errno = saved_errno;
}

// A C law's exit() while the run is in progress ends it as a crash does, without a word
// otherwise. (_exit leaves nothing to run; a sweep still sees the status.)
extern "C" void onExit() {
  if (current->running.load() && isTheRunsProcess()) report("exit() called during the run");
}

alignas(16) char alternate_stack[64 * 1024];  // the handler's stack, should the run's have overflowed

}  // namespace

Beacon& beacon() { return *current; }

void installFatalSignalReport() {
  stack_t stack{};
  stack.ss_sp = alternate_stack;
  stack.ss_size = sizeof alternate_stack;
  sigaltstack(&stack, nullptr);
  struct sigaction action {};
  action.sa_sigaction = onFatalSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_SIGINFO | SA_ONSTACK;
  for (const int signal : kFatalSignals) sigaction(signal, &action, &previous_actions[signal]);
  static const bool registered = std::atexit(onExit) == 0;
  (void)registered;
}

RunInProgress::RunInProgress(std::string_view law, const std::filesystem::path& partial_directory) {
  Beacon& b = *current;
  b.running.store(false);
  b.time.store(-1.0);
  b.pid = getpid();
  b.what[0] = '\0';
  b.verdict[0] = '\0';
  const std::string marker = (partial_directory / kMarkerName).string();
  const std::string law_text(law);
  Text(b.law, sizeof b.law).add(law_text.c_str());
  Text(b.marker, sizeof b.marker).add(marker.size() < sizeof b.marker ? marker.c_str() : "");
  b.running.store(true);
}

RunInProgress::~RunInProgress() { current->running.store(false); }

void reportEnd(const char* what) {
  if (current->pid == 0 || isTheRunsProcess()) report(what);
}

std::string endText(int wait_status) {
  char buffer[96];
  Text text(buffer, sizeof buffer);
  if (WIFSIGNALED(wait_status)) {
    addSignal(text, WTERMSIG(wait_status));
  } else {
    text.add("exited with status ").add(static_cast<long long>(WEXITSTATUS(wait_status)));
  }
  return text.c_str();
}

std::string verdictText(const Beacon& b, std::string_view what) {
  const std::string what_text(what);
  std::string buffer(sizeof b.verdict + what_text.size(), '\0');
  Text text(buffer.data(), buffer.size());
  addVerdict(text, b, what_text.c_str());
  return text.c_str();
}

SharedBeacon::SharedBeacon() {
  void* memory = mmap(nullptr, sizeof(Beacon), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (memory == MAP_FAILED) throw std::runtime_error("cannot map the memory a worker reports its run in");
  beacon_ = new (memory) Beacon;
}

SharedBeacon::~SharedBeacon() {
  if (beacon_ != nullptr) munmap(beacon_, sizeof(Beacon));
}

SharedBeacon::SharedBeacon(SharedBeacon&& other) noexcept : beacon_(other.beacon_) { other.beacon_ = nullptr; }

SharedBeacon& SharedBeacon::operator=(SharedBeacon&& other) noexcept {
  std::swap(beacon_, other.beacon_);
  return *this;
}

void SharedBeacon::useInThisProcess() const { current = beacon_; }

}  // namespace jamlab::crash
