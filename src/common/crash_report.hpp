#pragma once
// What a run says when it dies before it ends: a fatal signal (a crash in a user's law, in
// a C extension it calls, in SUMO), a law ending the process (os._exit), or a limit the user
// set (common/run_limits.hpp). The process keeps a beacon of what it runs — the law, the
// last simulated time reached, where its partial run directory is — so that a signal
// handler can say so without allocating, and a sweep that forked the process can still
// read it once the process is gone (the beacon then lives in memory shared with it).
//
// One reason, one text everywhere (stderr, the marker, results.csv, --collect):
//   "killed by signal 11 (SIGSEGV) at t = 3 s simulated, law plugin:/abs/law.so"
// The marker is <out>.partial/unfinished.txt, that line; the next run to <out> removes the
// partial directory with it.

#include <sys/types.h>

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

namespace jamlab::crash {

// The marker a run that died leaves in its partial directory.
inline constexpr const char* kMarkerName = "unfinished.txt";

struct Beacon {
  std::atomic<bool> running{false};  // between the run's start and its outcome
  std::atomic<double> time{-1.0};    // s simulated: the last step reached; < 0 before t = 0
  pid_t pid = 0;                     // the run's process: a child a law forks is not the run
  char law[1024] = {};               // "plugin:/abs/law.so", "python:/abs/law.py:Law", ...
  char marker[4096] = {};            // <out>.partial/unfinished.txt; empty before the directory exists
  char what[128] = {};               // how it died, "killed by signal 11 (SIGSEGV)"; empty if it died without a word
  char verdict[2048] = {};           // that with the time and the law, as it said it
};
static_assert(std::atomic<bool>::is_always_lock_free && std::atomic<double>::is_always_lock_free,
              "the beacon is read from signal handlers and from another process");

// This process's beacon.
Beacon& beacon();

// Installs the handlers of the fatal signals (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT,
// SIGTRAP, SIGSYS) and an atexit check: each writes one line on stderr, "jamlab: <verdict>;
// the partial run is in <dir>", and the marker, then lets the signal do what it did before
// (the default: the process dies by it, exit 128 + its number, or a sanitizer's report).
void installFatalSignalReport();

// The run in progress while it lives: what the beacon names. `partial_directory` is where
// the marker goes.
class RunInProgress {
 public:
  RunInProgress(std::string_view law, const std::filesystem::path& partial_directory);
  ~RunInProgress();
  RunInProgress(const RunInProgress&) = delete;
  RunInProgress& operator=(const RunInProgress&) = delete;
};

// After each step: the simulated time reached, s. One relaxed store.
inline void reachedTime(double time) { beacon().time.store(time, std::memory_order_relaxed); }

// The report of a process that ends itself (a law's os._exit, a run limit): `what`, with the
// time and the law while a run is in progress, as the verdict, its line and the marker.
// Does nothing in another process than the run's (a child a law forked). Async-signal-safe.
void reportEnd(const char* what);

// How a process ended, from waitpid's status: "killed by signal 11 (SIGSEGV)", "aborted
// (SIGABRT)", "killed (SIGKILL: out of memory?)", "exited with status 3".
std::string endText(int wait_status);

// `what` with the beacon's time and law: "<what> at t = 3 s simulated, law <law>".
std::string verdictText(const Beacon& beacon, std::string_view what);

// A beacon in memory shared with the processes forked after it is made (a sweep's worker):
// the worker points its own at it (useInThisProcess), and the sweep reads it once the
// worker is gone.
class SharedBeacon {
 public:
  SharedBeacon();
  ~SharedBeacon();
  SharedBeacon(SharedBeacon&& other) noexcept;
  SharedBeacon& operator=(SharedBeacon&& other) noexcept;
  SharedBeacon(const SharedBeacon&) = delete;

  void useInThisProcess() const;  // in the worker, before its run starts
  const Beacon& get() const { return *beacon_; }

 private:
  Beacon* beacon_;
};

}  // namespace jamlab::crash
