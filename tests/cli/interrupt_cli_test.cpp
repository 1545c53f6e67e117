// SIGINT / SIGTERM in the middle of long commands (docs/robustness.md, "Interruption and
// exit codes"): exit 128 + signal, one line on stderr, no temporary left, and none of the
// command's files left in the output directory (neither this run's nor an earlier run's).
// Also exit 3 for an internal error.
#include <gtest/gtest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "cli_runner.hpp"

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using uavplan::cli_test::contains;
using uavplan::cli_test::quoted;
using uavplan::cli_test::slurp;

const fs::path small_scene = fs::path(UAVPLAN_SOURCE_DIR) / "tests/sim/data/small-pop-up.yaml";

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = uavplan::cli_test::fresh_dir("interrupt-" + name);
  fs::create_directories(dir);
  return dir;
}

/// The program running as a child process, stdout discarded, stderr to a file, with
/// `env` ("NAME=value") added to its environment.
class Child {
 public:
  Child(const std::vector<std::string>& args, const fs::path& err_file, const std::vector<std::string>& env = {})
      : err_file_(err_file) {
    pid_ = ::fork();
    if (pid_ == 0) {
      for (const std::string& e : env) ::putenv(::strdup(e.c_str()));
      const int out = ::open("/dev/null", O_WRONLY);
      const int err = ::open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (out < 0 || err < 0) ::_exit(127);
      ::dup2(out, STDOUT_FILENO);
      ::dup2(err, STDERR_FILENO);
      std::vector<char*> argv;
      std::string program = UAVPLAN_CLI;
      argv.push_back(program.data());
      std::vector<std::string> copy = args;
      for (std::string& a : copy) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(program.c_str(), argv.data());
      ::_exit(127);
    }
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() {
    if (pid_ > 0 && !reaped_) {
      ::kill(pid_, SIGKILL);
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
  }

  bool started() const { return pid_ > 0; }
  /// Still running (not exited yet)?
  bool running() {
    if (reaped_) return false;
    const pid_t r = ::waitpid(pid_, &status_, WNOHANG);
    if (r == pid_) reaped_ = true;
    return !reaped_;
  }
  /// Waits until stderr holds `text` (true) or the child exits or the time is up (false).
  bool wait_for_stderr(const std::string& text, std::chrono::seconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < end) {
      if (contains(slurp(err_file_), text)) return true;
      if (!running()) return false;
      std::this_thread::sleep_for(20ms);
    }
    return false;
  }
  /// Waits until `file` exists (true) or the child exits or the time is up (false).
  bool wait_for_file(const fs::path& file, std::chrono::seconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < end) {
      if (fs::exists(file)) return true;
      if (!running()) return false;
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }
  /// Waits until the child catches `sig` (its handler is installed: /proc/PID/status,
  /// SigCgt), so a signal sent under heavy load never meets the default action instead.
  bool wait_until_catching(int sig, std::chrono::seconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (std::chrono::steady_clock::now() < end && running()) {
      std::istringstream status(slurp("/proc/" + std::to_string(pid_) + "/status"));
      for (std::string line; std::getline(status, line);) {
        if (line.rfind("SigCgt:", 0) != 0) continue;
        const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
        if ((mask >> (sig - 1)) & 1u) return true;
      }
      std::this_thread::sleep_for(10ms);
    }
    return false;
  }
  void signal(int sig) { ::kill(pid_, sig); }
  /// The exit code, -1 for death by a signal; -2 (and the child killed) if it did not end
  /// within `limit`.
  int wait_exit(std::chrono::seconds limit) {
    const auto end = std::chrono::steady_clock::now() + limit;
    while (running()) {
      if (std::chrono::steady_clock::now() >= end) {
        ::kill(pid_, SIGKILL);
        ::waitpid(pid_, &status_, 0);
        reaped_ = true;
        return -2;
      }
      std::this_thread::sleep_for(10ms);
    }
    return WIFEXITED(status_) ? WEXITSTATUS(status_) : -1;
  }
  std::string err() const { return slurp(err_file_); }

 private:
  fs::path err_file_;
  pid_t pid_ = -1;
  int status_ = 0;
  bool reaped_ = false;
};

/// Every file under dir (recursively), relative.
std::vector<std::string> files_under(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file()) out.push_back(fs::relative(e.path(), dir).string());
  }
  return out;
}

std::size_t count_lines_with(const std::string& text, const std::string& part) {
  std::istringstream in(text);
  std::size_t n = 0;
  for (std::string line; std::getline(in, line);) n += contains(line, part) ? 1 : 0;
  return n;
}

/// Where the signal is sent: once the command's own progress line is on stderr, or once a
/// long phase is under way. For the latter the program writes a file and holds inside the
/// phase until the signal has arrived (UAVPLAN_TEST_READY=PHASE:FILE, src/core/test_hooks.cpp):
/// after a sleep instead, a loaded machine could still be loading and a fast one done
/// with the phase, and the test would pass or fail by the machine's speed.
struct Inside {
  std::string progress;  ///< text on stderr
  std::string phase;     ///< "search", "flight", "map-write", "figures"
};
Inside after_progress(std::string text) { return {std::move(text), {}}; }
Inside in_phase(std::string name) { return {{}, std::move(name)}; }

/// Starts the command, waits until it is inside its long work, fails loudly if it ended
/// before, sends the signal, and checks the exit code, the one-line message and that the
/// output directory holds nothing but `kept`.
void interrupt_and_check(const std::vector<std::string>& args, const fs::path& dir, int sig, const Inside& inside,
                         const std::vector<std::string>& kept) {
  const fs::path err_file = dir.parent_path() / (dir.filename().string() + ".stderr");
  const fs::path ready = dir.parent_path() / (dir.filename().string() + ".ready");
  fs::remove(ready);
  std::vector<std::string> env;
  if (!inside.phase.empty()) env.push_back("UAVPLAN_TEST_READY=" + inside.phase + ":" + ready.string());
  Child child(args, err_file, env);
  ASSERT_TRUE(child.started());
  ASSERT_TRUE(child.wait_until_catching(sig, 120s))
      << "the command never installed its signal handler (ended early?):\n"
      << child.err();
  // The limits only fail a program that never gets there; they decide nothing else.
  if (!inside.progress.empty()) {
    ASSERT_TRUE(child.wait_for_stderr(inside.progress, 300s))
        << "the command never showed progress '" << inside.progress << "' (ended early?):\n"
        << child.err();
  } else {
    ASSERT_TRUE(child.wait_for_file(ready, 300s))
        << "the command never reached its phase '" << inside.phase << "' (ended early?):\n"
        << child.err();
  }
  ASSERT_TRUE(child.running())
      << "the command finished before the signal: the test would prove nothing; make it longer\n"
      << child.err();
  child.signal(sig);
  const int code = child.wait_exit(60s);
  const std::string err = child.err();
  ASSERT_NE(code, -2) << "no exit within 60 s of the signal\n" << err;
  EXPECT_EQ(code, 128 + sig) << err;
  EXPECT_EQ(count_lines_with(err, "interrupted"), 1u) << err;
  EXPECT_TRUE(contains(err, sig == SIGINT ? "uavplan: interrupted by SIGINT" : "uavplan: interrupted by SIGTERM"))
      << err;
  std::vector<std::string> left = files_under(dir);
  std::sort(left.begin(), left.end());
  std::vector<std::string> expected = kept;
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(left, expected) << "the interrupted command left files behind (or removed the user's)";
  for (const std::string& f : left) EXPECT_FALSE(contains(f, ".tmp")) << f;
  fs::remove(err_file);
  fs::remove(ready);
}

void write_stale(const fs::path& file) {
  fs::create_directories(file.parent_path());
  std::ofstream(file) << "stale: from an earlier run\n";
}

TEST(CliInterrupt, RunStoppedBySigtermLeavesNoFileOfItsOwnNorOfAnEarlierRun) {
  const fs::path dir = fresh_dir("run");
  // An earlier run's files, and one file that is not the command's (kept).
  for (const char* f :
       {"events.json", "trajectory.csv", "metrics.json", "scenario.yaml", "figures/top.png", "mission.kml"})
    write_stale(dir / f);
  write_stale(dir / "notes.txt");
  // Inside the grid A* search of the reference (the paper mountain: seconds of it).
  interrupt_and_check({"run", "-", "--global", "grid-astar", "--out", dir.string()}, dir, SIGTERM, in_phase("search"),
                      {"notes.txt"});
  fs::remove_all(dir);
}

TEST(CliInterrupt, CompareStoppedBySigintBetweenSeeds) {
  const fs::path dir = fresh_dir("compare");
  write_stale(dir / "compare.json");
  write_stale(dir / "compare.md");
  // 200 seeds take minutes; the signal comes after the first seed's progress line.
  interrupt_and_check({"compare", small_scene.string(), "--seeds", "200", "--out", dir.string()}, dir, SIGINT,
                      after_progress("/ seed "), {});
  fs::remove_all(dir);
}

TEST(CliInterrupt, PlanStoppedBySigintInsideTheSearch) {
  const fs::path dir = fresh_dir("plan");
  write_stale(dir / "trajectory.csv");
  write_stale(dir / "events.json");  // from an earlier `run` into the same directory
  interrupt_and_check({"plan", "-", "--planner", "grid-astar", "--time-budget", "600", "--out", dir.string()}, dir,
                      SIGINT, in_phase("search"), {});
  fs::remove_all(dir);
}

TEST(CliInterrupt, CampaignStoppedBySigint) {
  const fs::path dir = fresh_dir("campaign");
  write_stale(dir / "campaign.json");
  // Inside the first event's flight (after the reference's search).
  interrupt_and_check({"campaign", small_scene.string(), "--events", "5000", "--out", dir.string()}, dir, SIGINT,
                      in_phase("flight"), {});
  fs::remove_all(dir);
}

TEST(CliInterrupt, MapStoppedBySigtermInsideTheGeoTiffWriteLeavesNoTemporaryNorAnEarlierMap) {
  const fs::path dir = fresh_dir("map");
  write_stale(dir / "map.tif");  // an earlier map at the same path (removed: not this run's)
  write_stale(dir / "notes.txt");
  // A 20 m map of the paper mountain (3.75 million pixels x 6 bands), past its first row.
  interrupt_and_check({"map", "-", "--resolution", "20", "--out", (dir / "map.tif").string()}, dir, SIGTERM,
                      in_phase("map-write"), {"notes.txt"});
  fs::remove_all(dir);
}

TEST(CliInterrupt, PlotStoppedBySigintBetweenFiguresRemovesEveryFigureItOwns) {
  const fs::path dir = fresh_dir("plot");
  const auto planned =
      uavplan::cli_test::run("plan " + quoted(small_scene.string()) + " --out " + quoted(dir.string()));
  ASSERT_EQ(planned.exit_code, 0) << planned.output;
  std::vector<std::string> plan_files = files_under(dir);
  ASSERT_FALSE(plan_files.empty());
  // Figures of an earlier drawing (removed: they would sit beside this one's).
  write_stale(dir / "figures/top.png");
  write_stale(dir / "figures/profile.svg");
  // Between the first of six figures, written, and the second: the written one is removed.
  interrupt_and_check({"plot", dir.string(), "--format", "both"}, dir, SIGINT, in_phase("figures"), plan_files);
  fs::remove_all(dir);
}

TEST(CliInterrupt, AnUninterruptedMapAndPlotKeepTheirFiles) {
  // The clean-up above is for unfinished commands only: a finished map and plot keep
  // every file they wrote, and a scenario that does not load leaves an earlier map alone.
  const fs::path dir = fresh_dir("finished-map-plot");
  const fs::path tif = dir / "map.tif";
  const auto map = uavplan::cli_test::run("map " + quoted(small_scene.string()) + " --out " + quoted(tif.string()));
  EXPECT_EQ(map.exit_code, 0) << map.output;
  EXPECT_GT(fs::file_size(tif), 0u);
  const auto bad =
      uavplan::cli_test::run("map " + quoted((dir / "missing.yaml").string()) + " --out " + quoted(tif.string()));
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_TRUE(fs::is_regular_file(tif)) << "a scenario that did not load removed the earlier map";
  const auto onto_dir =
      uavplan::cli_test::run("map " + quoted(small_scene.string()) + " --out " + quoted(dir.string()));
  EXPECT_EQ(onto_dir.exit_code, 2) << onto_dir.output;
  EXPECT_TRUE(contains(onto_dir.err, "--out")) << onto_dir.err;
  EXPECT_TRUE(fs::is_directory(dir));
  const fs::path run_dir = dir / "plan";
  const auto planned =
      uavplan::cli_test::run("plan " + quoted(small_scene.string()) + " --out " + quoted(run_dir.string()));
  ASSERT_EQ(planned.exit_code, 0) << planned.output;
  const auto plotted = uavplan::cli_test::run("plot " + quoted(run_dir.string()) + " --format both");
  EXPECT_EQ(plotted.exit_code, 0) << plotted.output;
  for (const char* f : {"perspective.png", "top.png", "profile.png", "perspective.svg", "top.svg", "profile.svg"}) {
    EXPECT_GT(fs::file_size(run_dir / "figures" / f), 0u) << f;
    EXPECT_TRUE(contains(plotted.out, (run_dir / "figures" / f).string())) << plotted.out;
  }
  for (const std::string& f : files_under(dir)) EXPECT_FALSE(contains(f, ".tmp")) << f;
  fs::remove_all(dir);
}

TEST(CliInterrupt, AFinishedRunRemovesTheFilesAnEarlierRunDerived) {
  // Not interrupted: figures and mission files of an earlier run would describe that run,
  // so a run that writes none of them removes them.
  const fs::path dir = fresh_dir("finished");
  write_stale(dir / "figures/top.png");
  write_stale(dir / "mission.plan");
  write_stale(dir / "notes.txt");
  const auto r = uavplan::cli_test::run("run " + quoted(small_scene.string()) + " --out " + quoted(dir.string()));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(dir / "figures/top.png"));
  EXPECT_FALSE(fs::exists(dir / "mission.plan"));
  EXPECT_TRUE(fs::exists(dir / "notes.txt"));
  EXPECT_NE(slurp(dir / "events.json").find("detections"), std::string::npos);
  // A run directory given as both the scenario and --out keeps its scenario.yaml.
  const auto again = uavplan::cli_test::run("run " + quoted(dir.string()) + " --out " + quoted(dir.string()));
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_TRUE(fs::is_regular_file(dir / "scenario.yaml"));
  fs::remove_all(dir);
}

/// One command interrupted at each of its write points in turn (issue 31 item 5): the
/// program raises the signal itself in its N-th file write, after the temporary's last
/// byte and before the rename (UAVPLAN_TEST_SIGNAL_AT_WRITE, src/core/atomic_file.cpp), so
/// no timing decides where it lands. After every one: exit 128 + signal, one line, and the
/// directory holds exactly `kept` (no temporary, none of this run's files, none of an
/// earlier run's). `prepare` fills the directory before each attempt (an earlier run's
/// files, the user's). Returns how many write points were interrupted.
int interrupt_every_write(const std::string& arguments, const fs::path& dir, const std::function<void()>& prepare,
                          const std::vector<std::string>& kept, int sig) {
  int interrupted = 0;
  for (int n = 1; n <= 60; ++n) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    prepare();
    const std::string value = std::to_string(n) + (sig == SIGTERM ? ":TERM" : "");
    ::setenv("UAVPLAN_TEST_SIGNAL_AT_WRITE", value.c_str(), 1);
    const auto r = uavplan::cli_test::run(arguments);
    ::unsetenv("UAVPLAN_TEST_SIGNAL_AT_WRITE");
    if (r.exit_code == 0 || r.exit_code == 1 || r.exit_code == 4) {
      // Past the command's last write: it ran to its end and kept its files.
      EXPECT_FALSE(contains(r.err, "interrupted")) << r.err;
      break;
    }
    ++interrupted;
    EXPECT_EQ(r.exit_code, 128 + sig) << "write " << n << ": " << r.output;
    EXPECT_EQ(count_lines_with(r.err, "interrupted"), 1u) << r.err;
    std::vector<std::string> left = files_under(dir);
    std::sort(left.begin(), left.end());
    std::vector<std::string> expected = kept;
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(left, expected) << "interrupted at write " << n << " of `" << arguments << "`";
  }
  return interrupted;
}

TEST(CliInterrupt, ASignalAtEveryWritePointLeavesNothingHalfWrittenNorMixed) {
  const fs::path dir = fresh_dir("every-write");
  const fs::path out = dir / "out";
  const std::string scene = quoted(small_scene.string());
  auto earlier_run = [&] {
    for (const char* f : {"events.json", "trajectory.csv", "metrics.json", "mission.kml", "figures/top.png"})
      write_stale(out / f);
    write_stale(out / "notes.txt");
  };
  // run: every file of the run directory, its mission files and its figures.
  const int run_writes = interrupt_every_write("run " + scene + " --export all --plot --out " + quoted(out.string()),
                                               out, earlier_run, {"notes.txt"}, SIGINT);
  EXPECT_GE(run_writes, 10);
  // plan, by SIGTERM.
  const int plan_writes = interrupt_every_write("plan " + scene + " --export all --out " + quoted(out.string()), out,
                                                earlier_run, {"notes.txt"}, SIGTERM);
  EXPECT_GE(plan_writes, 5);
  // export into a finished run directory: its mission files go, the run's own stay.
  const fs::path run_dir = dir / "finished-run";
  const auto finished = uavplan::cli_test::run("run " + scene + " --out " + quoted(run_dir.string()));
  ASSERT_EQ(finished.exit_code, 0) << finished.output;
  std::vector<std::string> run_files = files_under(run_dir);
  const int export_writes = interrupt_every_write(
      "export " + quoted(run_dir.string()) + " --format all --out " + quoted(out.string()), out,
      [&] {
        write_stale(out / "mission.plan");
        write_stale(out / "notes.txt");
      },
      {"notes.txt"}, SIGINT);
  EXPECT_EQ(export_writes, 5);  // .plan, .waypoints, .kml, .geojson, .csv
  // check's verdict file: an earlier verdict at the same path is removed, not left.
  const fs::path verdict = out / "verdict.json";
  const int check_writes = interrupt_every_write(
      "check " + scene + " " + quoted((run_dir / "waypoints.csv").string()) + " --json " + quoted(verdict.string()),
      out,
      [&] {
        write_stale(verdict);
        write_stale(out / "notes.txt");
      },
      {"notes.txt"}, SIGINT);
  EXPECT_EQ(check_writes, 1);
  // campaign: its JSON and its table.
  const int campaign_writes = interrupt_every_write(
      "campaign " + scene + " --events 2 --out " + quoted(out.string()), out, [&] { write_stale(out / "campaign.md"); },
      {}, SIGINT);
  EXPECT_GE(campaign_writes, 2);
  fs::remove_all(dir);
}

TEST(CliResourceLimits, EveryInputSizedOptionIsBoundedWithExitTwoNamingIt) {
  // docs/robustness.md, "Resource limits": refused before any allocation or work.
  const std::string scene = quoted(small_scene.string());
  const fs::path dir = fresh_dir("limits");
  const std::string out = " --out " + quoted(dir.string());
  const struct {
    std::string args;
    std::string option;
  } cases[] = {
      {"compare " + scene + " --seeds 1001" + out, "--seeds"},
      {"campaign " + scene + " --events 100001" + out, "--events"},
      {"campaign " + scene + " --jobs 65" + out, "--jobs"},
      {"run " + scene + " --time-step 0.001" + out, "--time-step"},
      {"run " + scene + " --time-step 11" + out, "--time-step"},
      {"plan " + scene + " --node-budget 100000001" + out, "--node-budget"},
      {"plot " + quoted(dir.string()) + " --width 8001", "--width"},
  };
  for (const auto& c : cases) {
    const auto r = uavplan::cli_test::run(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_TRUE(contains(r.err, c.option)) << c.args << "\n" << r.err;
    EXPECT_EQ(count_lines_with(r.err, "uavplan: error:"), 1u) << r.err;
  }
  fs::remove_all(dir);
}

TEST(CliResourceLimits, AScenarioFilePastSixtyFourMebibytesIsRefusedUnread) {
  const fs::path dir = fresh_dir("big-file");
  const fs::path big = dir / "huge.yaml";
  { std::ofstream(big) << "name: x\n"; }
  fs::resize_file(big, (64u << 20) + 1);  // sparse: no 64 MiB written
  const auto r = uavplan::cli_test::run("validate " + quoted(big.string()));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_TRUE(contains(r.err, "more than the limit")) << r.err;
  fs::remove_all(dir);
}

TEST(CliExitCodes, AnInternalErrorExitsThreeAndAsksForAReport) {
  // The documented test-only trigger (docs/robustness.md): no input reaches an internal
  // error on purpose.
  ::setenv("UAVPLAN_TEST_INTERNAL_ERROR", "1", 1);
  const auto r = uavplan::cli_test::run("validate");
  ::unsetenv("UAVPLAN_TEST_INTERNAL_ERROR");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_TRUE(contains(r.err, "uavplan: internal error:")) << r.err;
  EXPECT_TRUE(contains(r.err, "please report it")) << r.err;
  // Without it, the same command succeeds.
  EXPECT_EQ(uavplan::cli_test::run("validate").exit_code, 0);
}

}  // namespace
