// A run that dies says how (common/crash_report.hpp, common/run_limits.hpp), through the binary: a C law that
// segfaults or aborts, a Python law that calls os._exit or crashes inside a C extension. A
// single `jamlab run` prints one line naming how, the simulated time and the law, dies as the
// signal has it, and leaves <out>.partial with the marker unfinished.txt, which the next run
// to <out> replaces; a sweep records the same reason with its worker's last log line in
// results.csv's error, its marker and its lines on stderr, and its other runs complete.

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "support/files.hpp"
#include "support/summary.hpp"

namespace jamlab {
namespace {

namespace fs = std::filesystem;
using jamlab::testing::readFile;
using jamlab::testing::readRunSummary;
using jamlab::testing::ScratchDirectory;
using jamlab::testing::writeFile;

const std::string kPlugin = JAMLAB_FAULTY_LAW;
const std::string kScript = std::string(JAMLAB_SOURCE_DIR) + "/tests/laws/faulty_law.py";
const std::string kPluginLaw = "plugin:" + kPlugin;
const std::string kPythonLaw = "python:" + kScript + ":FaultyLaw";

// A small circuit: 4 robots, one lap at 1 m/s takes 120 s simulated.
constexpr const char* kExperiment = "[circuit]\nrobots = 4\nlaps = 1\n[output]\ntrajectory = false\n";

struct Ended {
  int wait_status;  // waitpid's: exited or killed by a signal
  std::string stderr_text;
};

// The binary itself, not through a shell, so that a death by a signal is seen as one.
Ended runBinary(const ScratchDirectory& dir, const std::vector<std::string>& arguments) {
  const fs::path err = dir / "stderr";
  const pid_t pid = fork();
  if (pid == 0) {
    // In the sanitized build, AddressSanitizer would take the faults over from jamlab's
    // handler and exit 1 with its own report; here the signal is what is tested.
    const char* asan = std::getenv("ASAN_OPTIONS");
    const std::string options = std::string(asan ? asan : "") + ":handle_segv=0:handle_sigbus=0:handle_sigfpe=0:handle_sigill=0";
    setenv("ASAN_OPTIONS", options.c_str(), 1);
    const int fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, STDERR_FILENO);
    const int null = open("/dev/null", O_WRONLY);
    dup2(null, STDOUT_FILENO);
    std::vector<char*> argv{const_cast<char*>(JAMLAB_BINARY)};
    for (const std::string& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(JAMLAB_BINARY, argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return {status, readFile(err)};
}

std::vector<std::string> runArguments(const ScratchDirectory& dir, const std::string& law,
                                      const std::vector<std::string>& sets, const std::vector<std::string>& options) {
  writeFile(dir / "exp.toml", kExperiment);
  std::vector<std::string> arguments{"run", (dir / "exp.toml").string(), "--out", (dir / "run").string(),
                                     "--set", "control=" + law};
  for (const std::string& s : sets) {
    arguments.push_back("--set");
    arguments.push_back(s);
  }
  arguments.insert(arguments.end(), options.begin(), options.end());
  return arguments;
}

// A sweep of two runs of `law`, the second with `key` = 3.0 (the first, 1000.0, never gets there).
std::vector<std::string> sweepArguments(const ScratchDirectory& dir, const std::string& law, const std::string& key,
                                        const std::vector<std::string>& options) {
  writeFile(dir / "base.toml", kExperiment);
  writeFile(dir / "sweep.toml", "experiment = \"base.toml\"\n[set]\ncontrol = \"" + law + "\"\n[[vary]]\nkey = \"" +
                                    key + "\"\nvalues = [1000.0, 3.0]\n");
  std::vector<std::string> arguments{"sweep", (dir / "sweep.toml").string(), "-j", "2", "--out", (dir / "out").string()};
  arguments.insert(arguments.end(), options.begin(), options.end());
  return arguments;
}

struct RunCrash {
  std::string name;
  std::string law;
  std::string set;            // what makes the law break at t = 3 s
  std::string law_said;       // the law's own last line on stderr
  std::string what;           // how jamlab says the run ended
  bool by_signal;
  int number;                 // the signal, or the exit status
  std::vector<std::string> options = {};  // of `jamlab run` and `jamlab sweep`
};

void PrintTo(const RunCrash& c, std::ostream* out) { *out << c.name; }
std::string caseName(const ::testing::TestParamInfo<RunCrash>& tested) { return tested.param.name; }

const RunCrash kCrashes[] = {
    {"PluginSegfault", kPluginLaw, "law.segfault_at=3", "faulty_law: dereferencing a null pointer at t = 3 s",
     "killed by signal 11 (SIGSEGV)", true, SIGSEGV},
    {"PluginAbort", kPluginLaw, "law.abort_at=3", "faulty_law: calling abort() at t = 3 s", "aborted (SIGABRT)", true,
     SIGABRT},
    {"PythonOsExit", kPythonLaw, "law.exit_at=3", "faulty_law.py: calling os._exit(3) at t = 3 s",
     "exited with status 3 (os._exit in the law)", false, 3},
    {"PythonCrashInACExtension", kPythonLaw, "law.crash_at=3", "faulty_law.py: reading address 0 at t = 3 s",
     "killed by signal 11 (SIGSEGV)", true, SIGSEGV},
    // Long enough for the run to get to its hang on a loaded machine, and the sweep's other run to end.
    {"PluginHangPastTheTimeout", kPluginLaw, "law.hang_at=3", "faulty_law: hanging at t = 3 s",
     "stopped at its time limit (--run-timeout 10 s)", false, 124, {"--run-timeout", "10"}},
};

class RunCrashes : public ::testing::TestWithParam<RunCrash> {};

TEST_P(RunCrashes, SayHowWhenAndInWhichLawAndTheNextRunReplacesThePartialDirectory) {
  const RunCrash& c = GetParam();
  ScratchDirectory dir;
  const Ended ended = runBinary(dir, runArguments(dir, c.law, {c.set}, c.options));
  if (c.by_signal) {
    ASSERT_TRUE(WIFSIGNALED(ended.wait_status)) << ended.stderr_text;
    EXPECT_EQ(WTERMSIG(ended.wait_status), c.number);
  } else {
    ASSERT_TRUE(WIFEXITED(ended.wait_status)) << ended.stderr_text;
    EXPECT_EQ(WEXITSTATUS(ended.wait_status), c.number);
  }
  const std::string verdict = c.what + " at t = 3 s simulated, law " + c.law;
  // The law's last words, then jamlab's one line.
  const std::string said =
      c.law_said + "\njamlab: " + verdict + "; the partial run is in " + (dir / "run.partial").string() + "\n";
  ASSERT_GE(ended.stderr_text.size(), said.size()) << ended.stderr_text;
  EXPECT_EQ(ended.stderr_text.substr(ended.stderr_text.size() - said.size()), said);
  EXPECT_EQ(readFile(dir / "run.partial" / "unfinished.txt"), verdict + "\n");
  EXPECT_FALSE(fs::exists(dir / "run"));

  // The same run without the fault completes at the same --out; nothing of the crash is left.
  const Ended clean = runBinary(dir, runArguments(dir, c.law, {}, c.options));
  ASSERT_TRUE(WIFEXITED(clean.wait_status)) << clean.stderr_text;
  EXPECT_EQ(WEXITSTATUS(clean.wait_status), 0) << clean.stderr_text;
  EXPECT_FALSE(fs::exists(dir / "run.partial"));
  EXPECT_FALSE(fs::exists(dir / "run" / "unfinished.txt"));
  EXPECT_EQ(readRunSummary(dir / "run")["results"]["status"], "completed");
}

INSTANTIATE_TEST_SUITE_P(Faults, RunCrashes, ::testing::ValuesIn(kCrashes), caseName);

// A sweep of two runs, one breaking at t = 3 s: it completes the other, exits 1, and says how
// the worker died, when, in which law and the worker's last line in results.csv's error, on
// stderr, in its summary line and in the run's marker.
class SweepCrashes : public ::testing::TestWithParam<RunCrash> {};

TEST_P(SweepCrashes, RecordHowWhenInWhichLawAndTheLogsLastLine) {
  const RunCrash& c = GetParam();
  ScratchDirectory dir;
  const std::string key = c.set.substr(0, c.set.find('='));
  const Ended ended = runBinary(dir, sweepArguments(dir, c.law, key, c.options));
  ASSERT_TRUE(WIFEXITED(ended.wait_status)) << ended.stderr_text;
  EXPECT_EQ(WEXITSTATUS(ended.wait_status), 1) << ended.stderr_text;

  const std::string parameter = key.substr(key.find('.') + 1);
  const std::string crashed = parameter + "=3.0";
  const std::string record =
      c.what + " at t = 3 s simulated, law " + c.law + "; its log's last line: " + c.law_said;
  const std::string csv = readFile(dir / "out" / "results.csv");
  EXPECT_NE(csv.find("\n1000.0,completed,"), std::string::npos) << csv;
  EXPECT_NE(csv.find("\n3.0,failed,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",\"" + record + "\",runs/" + crashed + "\n"), std::string::npos) << csv;  // quoted: it holds commas
  EXPECT_EQ(readFile(dir / "out" / "runs" / (crashed + ".partial") / "unfinished.txt"), record + "\n");
  EXPECT_NE(ended.stderr_text.find("sweep sweep: run " + crashed + " failed: " + record + "\n"), std::string::npos)
      << ended.stderr_text;
  EXPECT_NE(ended.stderr_text.find("sweep sweep: 2 runs, 1 failed (" + crashed + ": " + c.what + ") -> "),
            std::string::npos)
      << ended.stderr_text;
}

INSTANTIATE_TEST_SUITE_P(Faults, SweepCrashes, ::testing::ValuesIn(kCrashes), caseName);

// The law allocates and touches 16 MB per step from t = 3 s, up to 1 GB: the run passes
// --run-memory 300M (a run of the law without it holds well under 300 MB) at some step.
constexpr const char* kMemoryLimit = "300M";

// "stopped at its memory limit (--run-memory 300M; 310 MB resident) at t = 4.2 s simulated,
// law plugin:<law>", checked for what it says; the time and the memory at the stop.
void expectStoppedAtTheMemoryLimit(const std::string& verdict) {
  const std::regex pattern(R"(stopped at its memory limit \(--run-memory 300M; (\d+) MB resident\) at t = ([0-9.]+) s simulated, law )" +
                           std::regex_replace(kPluginLaw, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)"));
  std::smatch parts;
  ASSERT_TRUE(std::regex_match(verdict, parts, pattern)) << verdict;
  EXPECT_GE(std::stoi(parts[1]), 300);  // MB, rounded
  EXPECT_GE(std::stod(parts[2]), 3.0);
}

TEST(RunLimits, APluginPastItsMemoryLimitIsStoppedAndTheNextRunReplacesIt) {
  ScratchDirectory dir;
  const std::vector<std::string> limit{"--run-memory", kMemoryLimit};
  const Ended ended = runBinary(dir, runArguments(dir, kPluginLaw, {"law.grow_from=3"}, limit));
  ASSERT_TRUE(WIFEXITED(ended.wait_status)) << ended.stderr_text;
  EXPECT_EQ(WEXITSTATUS(ended.wait_status), 124) << ended.stderr_text;
  const std::string marker = readFile(dir / "run.partial" / "unfinished.txt");
  ASSERT_FALSE(marker.empty());
  const std::string verdict = marker.substr(0, marker.size() - 1);
  expectStoppedAtTheMemoryLimit(verdict);
  EXPECT_EQ(ended.stderr_text, "jamlab: " + verdict + "; the partial run is in " + (dir / "run.partial").string() + "\n");

  const Ended clean = runBinary(dir, runArguments(dir, kPluginLaw, {}, limit));
  ASSERT_TRUE(WIFEXITED(clean.wait_status)) << clean.stderr_text;
  EXPECT_EQ(WEXITSTATUS(clean.wait_status), 0) << clean.stderr_text;
  EXPECT_FALSE(fs::exists(dir / "run.partial"));
}

TEST(SweepLimits, AWorkerPastItsMemoryLimitIsStoppedAndRecorded) {
  ScratchDirectory dir;
  const Ended ended = runBinary(dir, sweepArguments(dir, kPluginLaw, "law.grow_from", {"--run-memory", kMemoryLimit}));
  ASSERT_TRUE(WIFEXITED(ended.wait_status)) << ended.stderr_text;
  EXPECT_EQ(WEXITSTATUS(ended.wait_status), 1) << ended.stderr_text;
  const std::string csv = readFile(dir / "out" / "results.csv");
  EXPECT_NE(csv.find("\n1000.0,completed,"), std::string::npos) << csv;
  const std::string marker = readFile(dir / "out" / "runs" / "grow_from=3.0.partial" / "unfinished.txt");
  ASSERT_FALSE(marker.empty());
  const std::string record = marker.substr(0, marker.size() - 1);  // the law printed nothing: no log line to add
  expectStoppedAtTheMemoryLimit(record);
  EXPECT_NE(csv.find("\n3.0,failed,"), std::string::npos) << csv;
  EXPECT_NE(csv.find(",\"" + record + "\",runs/grow_from=3.0\n"), std::string::npos) << csv;
  EXPECT_NE(ended.stderr_text.find("sweep sweep: run grow_from=3.0 failed: " + record + "\n"), std::string::npos)
      << ended.stderr_text;
  EXPECT_NE(ended.stderr_text.find("sweep sweep: 2 runs, 1 failed (grow_from=3.0: stopped at its memory limit "
                                   "(--run-memory 300M; "),
            std::string::npos)
      << ended.stderr_text;
}

}  // namespace
}  // namespace jamlab
