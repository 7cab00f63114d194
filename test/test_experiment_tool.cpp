// ape_experiment as a program: a signal ends a run with every finished row intact and the
// summary printed, a failed write is an error, and bad options are refused by name before
// any episode runs. Where the tools find the package's files (src/tools/package_files.h). The
// binary is APE_EXPERIMENT_BIN (CMake: $<TARGET_FILE:ape_experiment>).
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../src/tools/package_files.h"
#include "temp_dir.h"

extern char** environ;

namespace ape {
namespace {

const std::string kSource = APE_SOURCE_DIR;

// A small, fast run: the grid world, one letter, a small planner.
std::vector<std::string> smallRun() {
  return {"--world",     "grid", "--objects", kSource + "/config/objects.yaml",
          "--object",    "L",    "--n-sim",   "10",
          "--particles", "10"};
}

std::vector<std::string> operator+(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// ape_experiment with `args`: stdout to the file `out` (or closed, when empty), stderr to a
// pipe read line by line, in the test's environment or in `env` (NAME=value each) alone. The child
// starts with SIGINT and SIGTERM at their defaults and unblocked, whatever the test runner does
// with them.
class Child {
 public:
  Child(const std::vector<std::string>& args, const std::string& out,
        std::vector<std::string> env = {}) {
    int p[2];
    if (pipe2(p, O_CLOEXEC) != 0) throw std::runtime_error("pipe2 failed");
    posix_spawn_file_actions_t files;
    posix_spawn_file_actions_init(&files);
    if (out.empty()) {
      posix_spawn_file_actions_addclose(&files, STDOUT_FILENO);
    } else {
      posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, out.c_str(),
                                       O_WRONLY | O_CREAT | O_TRUNC, 0644);
    }
    posix_spawn_file_actions_adddup2(&files, p[1], STDERR_FILENO);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t none, defaults;
    sigemptyset(&none);
    sigemptyset(&defaults);
    sigaddset(&defaults, SIGINT);
    sigaddset(&defaults, SIGTERM);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setsigdefault(&attr, &defaults);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    std::vector<std::string> argv_strings = std::vector<std::string>{APE_EXPERIMENT_BIN} + args;
    std::vector<char*> argv;
    for (std::string& a : argv_strings) argv.push_back(&a[0]);
    argv.push_back(nullptr);
    std::vector<char*> envp;
    for (std::string& e : env) envp.push_back(&e[0]);
    envp.push_back(nullptr);
    const int rc = posix_spawn(&pid_, APE_EXPERIMENT_BIN, &files, &attr, argv.data(),
                               env.empty() ? environ : envp.data());
    posix_spawn_file_actions_destroy(&files);
    posix_spawnattr_destroy(&attr);
    close(p[1]);
    err_ = fdopen(p[0], "r");
    if (rc != 0 || !err_) throw std::runtime_error("cannot start " APE_EXPERIMENT_BIN);
  }
  ~Child() {
    if (err_) fclose(err_);
  }

  // The next line of stderr (without its newline); false at its end.
  bool readLine(std::string* line) {
    line->clear();
    for (int c; (c = std::fgetc(err_)) != EOF;) {
      if (c == '\n') return true;
      line->push_back(static_cast<char>(c));
    }
    return !line->empty();
  }
  void signal(int sig) { kill(pid_, sig); }

  // Reads stderr to its end, then the exit status (waitpid's).
  int wait() {
    for (std::string line; readLine(&line);) stderr_ += line + "\n";
    int status = 0;
    waitpid(pid_, &status, 0);
    return status;
  }
  // What stderr held after the lines readLine() returned.
  const std::string& restOfStderr() const { return stderr_; }

 private:
  pid_t pid_ = -1;
  FILE* err_ = nullptr;
  std::string stderr_;
};

struct Result {
  int status = 0;
  std::string err;
};

Result run(const std::vector<std::string>& args, const std::string& out,
           const std::vector<std::string>& env = {}) {
  Child c(args, out, env);
  Result r;
  r.status = c.wait();
  r.err = c.restOfStderr();
  return r;
}

int exitCode(int status) {
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// The cells of a CSV line (a quoted cell may hold commas).
std::vector<std::string> cells(const std::string& line) {
  std::vector<std::string> out(1);
  bool quoted = false;
  for (char c : line) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted)
      out.emplace_back();
    else
      out.back() += c;
  }
  return out;
}

// The file's lines; *complete false when it does not end with a newline.
std::vector<std::string> lines(const std::string& text, bool* complete) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  *complete = text.empty() || text.back() == '\n';
  return out;
}

// The rows of a run without the columns that hold times, which differ from run to run.
std::vector<std::vector<std::string>> untimedRows(const std::string& csv) {
  bool complete = false;
  const std::vector<std::string> ls = lines(csv, &complete);
  if (ls.empty()) return {};
  const std::set<std::string> timed = {"mean_planning_ms", "p95_planning_ms",
                                       "pose_mean_planning_ms", "wall_s"};
  const std::vector<std::string> header = cells(ls[0]);
  std::vector<std::vector<std::string>> out;
  for (size_t i = 1; i < ls.size(); ++i) {
    const std::vector<std::string> c = cells(ls[i]);
    std::vector<std::string> kept;
    for (size_t k = 0; k < c.size() && k < header.size(); ++k)
      if (!timed.count(header[k])) kept.push_back(c[k]);
    out.push_back(kept);
  }
  return out;
}

nlohmann::json lastLineJson(const std::string& text) {
  bool complete = false;
  const std::vector<std::string> ls = lines(text, &complete);
  return ls.empty() ? nlohmann::json() : nlohmann::json::parse(ls.back(), nullptr, false);
}

// A run ended by `sig` once three episodes have finished.
void expectACleanEndOn(int sig, const std::string& name, int code) {
  testing::TempDir dir;
  const std::string csv = dir.file("run.csv");
  const std::string out = dir.file("out.json");
  // More episodes than the test could wait for: only the signal ends this run.
  Child child(
      smallRun() + std::vector<std::string>{"--episodes", "100000", "--seed", "3", "--csv", csv},
      out);
  int finished = 0;
  for (std::string line; finished < 3 && child.readLine(&line);)
    finished += line.rfind("episode ", 0) == 0;
  ASSERT_EQ(finished, 3) << "the run ended before three episodes";
  child.signal(sig);
  const int status = child.wait();
  ASSERT_TRUE(WIFEXITED(status)) << "killed by the signal instead of ending cleanly";
  EXPECT_EQ(WEXITSTATUS(status), code);
  EXPECT_NE(child.restOfStderr().find(name), std::string::npos) << child.restOfStderr();

  bool complete = false;
  const std::vector<std::string> ls = lines(readFile(csv), &complete);
  EXPECT_TRUE(complete) << "the CSV ends in a partial line";
  ASSERT_GE(ls.size(), 4u);  // the header and at least the three rows seen finished
  const size_t columns = cells(ls[0]).size();
  for (size_t i = 1; i < ls.size(); ++i) {
    EXPECT_EQ(cells(ls[i]).size(), columns) << "row " << i << ": " << ls[i];
    EXPECT_EQ(cells(ls[i])[0], std::to_string(i - 1)) << "rows in episode order, none missing";
  }
  const nlohmann::json summary = lastLineJson(readFile(out));
  ASSERT_TRUE(summary.is_object()) << readFile(out);
  EXPECT_EQ(summary.value("interrupted", ""), name);
  EXPECT_EQ(summary.value("episodes", -1), static_cast<int>(ls.size()) - 1)
      << "the summary counts exactly the rows written";

  // Every row is the one an uninterrupted run of as many episodes writes.
  const std::string full = dir.file("full.csv");
  const int n = static_cast<int>(ls.size()) - 1;
  const Result r = run(smallRun() + std::vector<std::string>{"--episodes", std::to_string(n),
                                                             "--seed", "3", "--csv", full},
                       dir.file("full.json"));
  ASSERT_EQ(exitCode(r.status), 0) << r.err;
  EXPECT_EQ(untimedRows(readFile(csv)), untimedRows(readFile(full)));
}

// In the Bullet world one simulator serves a run's episodes, reset between them: an episode's
// row must not depend on the episodes run before it in the same process. Every shard's rows
// are the whole run's rows of those episodes, and the summary says where the time went.
TEST(ExperimentTool, BulletShardsRepeatTheWholeRunsEpisodesExactly) {
  testing::TempDir dir;
  const std::vector<std::string> bullet = {
      "--world", "bullet", "--phase", "search+pose", "--objects",
      kSource + "/config/objects.yaml", "--object", "L", "--object", "T", "--episodes", "3",
      "--n-sim", "50", "--particles", "50", "--placement", "any", "--seed", "11"};
  const Result whole =
      run(bullet + std::vector<std::string>{"--csv", dir.file("whole.csv")}, dir.file("w.json"));
  ASSERT_EQ(exitCode(whole.status), 0) << whole.err;
  const auto all = untimedRows(readFile(dir.file("whole.csv")));
  ASSERT_EQ(all.size(), 6u);
  const nlohmann::json summary = lastLineJson(readFile(dir.file("w.json")));
  ASSERT_TRUE(summary.contains("time_s")) << summary.dump();
  double parts = 0.0;
  for (const char* k : {"setup", "move", "render", "perception", "search_planning",
                        "pose_planning", "icp", "other"}) {
    ASSERT_TRUE(summary["time_s"].contains(k)) << k;
    EXPECT_GE(summary["time_s"][k].get<double>(), 0.0) << k;
    parts += summary["time_s"][k].get<double>();
  }
  EXPECT_GT(summary["time_s"]["render"].get<double>(), 0.0);
  EXPECT_NEAR(parts, summary["time_s"]["episodes"].get<double>(), 1e-6);
  for (int shard = 0; shard < 2; ++shard) {
    const std::string csv = dir.file("shard" + std::to_string(shard) + ".csv");
    const Result r = run(bullet + std::vector<std::string>{"--shard", std::to_string(shard) + "/2",
                                                           "--csv", csv},
                         dir.file("s.json"));
    ASSERT_EQ(exitCode(r.status), 0) << r.err;
    std::vector<std::vector<std::string>> want;
    for (size_t i = shard; i < all.size(); i += 2) want.push_back(all[i]);
    EXPECT_EQ(untimedRows(readFile(csv)), want) << "shard " << shard << "/2";
  }
}

TEST(ExperimentTool, SigintEndsTheRunWithEveryFinishedRowAndTheSummary) {
  expectACleanEndOn(SIGINT, "SIGINT", 130);
}

TEST(ExperimentTool, SigtermEndsTheRunTheSameWay) {
  expectACleanEndOn(SIGTERM, "SIGTERM", 143);
}

TEST(ExperimentTool, AFullCsvDiskIsAnErrorNamingTheFile) {
  testing::TempDir dir;
  const Result r =
      run(smallRun() + std::vector<std::string>{"--episodes", "2", "--csv", "/dev/full"},
          dir.file("out.json"));
  EXPECT_EQ(exitCode(r.status), 2);
  EXPECT_NE(r.err.find("--csv '/dev/full': write failed"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("episode "), std::string::npos) << "no episode should run: " << r.err;
}

TEST(ExperimentTool, AClosedOrFullStdoutIsAnError) {
  const Result closed = run(smallRun() + std::vector<std::string>{"--episodes", "1"}, "");
  EXPECT_EQ(exitCode(closed.status), 2);
  EXPECT_NE(closed.err.find("stdout: closed"), std::string::npos) << closed.err;
  const Result full = run(smallRun() + std::vector<std::string>{"--episodes", "1"}, "/dev/full");
  EXPECT_EQ(exitCode(full.status), 2);
  EXPECT_NE(full.err.find("stdout (the JSON summary): write failed"), std::string::npos)
      << full.err;
}

// --policy and --start: the rows and the summary name the policy, a baseline plans nothing
// (no planning time to speak of, the same moves for any N_sim), and the start is the first
// step's cell.
TEST(ExperimentTool, PolicyAndStartAreTheRunsAndTheRowsSayWhich) {
  testing::TempDir dir;
  for (const std::string policy : {"sweep", "greedy"}) {
    std::vector<std::string> moves[2];
    for (int k = 0; k < 2; ++k) {
      const std::string csv = dir.file(policy + std::to_string(k) + ".csv");
      const Result r = run({"--world", "grid", "--objects", kSource + "/config/objects.yaml",
                            "--object", "T", "--episodes", "2", "--n-sim", k ? "5" : "50",
                            "--policy", policy, "--start", "9,4", "--verbose", "--csv", csv},
                           dir.file("out.json"));
      ASSERT_EQ(exitCode(r.status), 0) << r.err;
      const nlohmann::json j = lastLineJson(readFile(dir.file("out.json")));
      EXPECT_EQ(j["policy"], policy);
      EXPECT_EQ(j["success_rate"], 1.0) << r.err;
      const size_t first = r.err.find("step   0 ");
      ASSERT_NE(first, std::string::npos) << r.err;
      EXPECT_NE(r.err.substr(first, r.err.find('\n', first) - first).find("agent ( 9, 4)"),
                std::string::npos)
          << r.err;
      bool complete = false;
      const auto ls = lines(readFile(csv), &complete);
      ASSERT_EQ(ls.size(), 3u);
      const std::vector<std::string> header = cells(ls[0]);
      const size_t col = std::find(header.begin(), header.end(), "policy") - header.begin();
      const size_t steps = std::find(header.begin(), header.end(), "steps") - header.begin();
      ASSERT_LT(col, header.size());
      for (size_t i = 1; i < ls.size(); ++i) {
        EXPECT_EQ(cells(ls[i])[col], policy);
        moves[k].push_back(cells(ls[i])[steps]);
      }
    }
    EXPECT_EQ(moves[0], moves[1]) << policy << ": N_sim changed a baseline's moves";
  }
}

// The settle rule in the Bullet world: on a scene where one cube of the target can be
// reported by a single view only, the terminal rule waits for a confirmation that never
// comes. With the rule (the default) every episode ends right, some of them settled; without
// it (settle_views 0) the budget ends some of them.
TEST(ExperimentTool, TheSettleRuleEndsAPoseThatTheTerminalRuleWouldHoldUp) {
  testing::TempDir dir;
  const std::string off = dir.file("off.yaml");
  std::ofstream(off) << "search: {settle_views: 0}\npose: {settle_views: 0}\n";
  std::map<std::string, int> stops[2];
  double end_to_end[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    const std::string csv = dir.file(std::to_string(k) + ".csv");
    std::vector<std::string> args = {"--world",   "bullet", "--phase", "search+pose",
                                     "--objects", kSource + "/config/objects.yaml",
                                     "--scene",   kSource + "/test/data/hidden_voxel.yaml",
                                     "--episodes", "10", "--csv", csv};
    if (k == 1) args = args + std::vector<std::string>{"--config", off};
    const Result r = run(args, dir.file("out.json"));
    ASSERT_EQ(exitCode(r.status), 0) << r.err;
    end_to_end[k] = lastLineJson(readFile(dir.file("out.json")))["end_to_end_rate"];
    bool complete = false;
    const auto ls = lines(readFile(csv), &complete);
    ASSERT_EQ(ls.size(), 11u);
    const std::vector<std::string> header = cells(ls[0]);
    const size_t col = std::find(header.begin(), header.end(), "pose_stop") - header.begin();
    ASSERT_LT(col, header.size());
    for (size_t i = 1; i < ls.size(); ++i) ++stops[k][cells(ls[i])[col]];
  }
  EXPECT_EQ(end_to_end[0], 1.0);
  EXPECT_GE(stops[0]["settled"], 1);
  EXPECT_EQ(stops[0]["budget"], 0);
  EXPECT_GE(stops[1]["budget"], 1) << "the scene no longer holds the terminal rule up";
  EXPECT_EQ(stops[1]["settled"], 0);
  EXPECT_LT(end_to_end[1], 1.0);
}

TEST(ExperimentTool, BadOptionsAreRefusedByNameBeforeAnyEpisode) {
  testing::TempDir dir;
  const std::string infinite = dir.file("infinite.yaml");
  std::ofstream(infinite) << "search: {planner: {time_budget_ms: .inf, num_simulations: 0}}\n";
  const std::string upright_t = kSource + "/config/scenes/upright_t.yaml";
  // {the options, what stderr must say}
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--n-sim", "0"}, "--n-sim: must be >= 1"},
      {{"--n-sim", "-3"}, "--n-sim: must be >= 1"},
      {{"--n-sim", "0x10"}, "--n-sim: '0x10' is not a whole number"},
      {{"--n-sim", ""}, "--n-sim: '' is not a whole number"},
      {{"--particles", "0"}, "--particles: must be >= 1"},
      {{"--time-budget-ms", "nan"}, "--time-budget-ms: must be a finite number > 0"},
      {{"--time-budget-ms", "inf"}, "--time-budget-ms: must be a finite number > 0"},
      {{"--episodes", "0"}, "--episodes: must be >= 1"},
      {{"--episodes", "-1"}, "--episodes: must be >= 1"},
      {{"--seed", "-5"}, "--seed: '-5' is not a whole number >= 0"},
      {{"--seed", "18446744073709551616"}, "--seed: '18446744073709551616' is out of range"},
      {{"--shard", "0/1xyz"}, "--shard 0/1xyz: '1xyz' is not a whole number"},
      {{"--shard", "2/2"}, "--shard: expected i/n with 0 <= i < n"},
      {{"--distractors", "-1"}, "--distractors: must be >= 0"},
      // The former hang: nothing but the infinite time budget would end the first plan.
      {{"--config", infinite}, "search.planner.time_budget_ms: must be a finite number"},
      {{"--config", "/dev/zero"}, "/dev/zero: <file>: not a regular file"},
      {{"--scene", upright_t, "--placement", "flat"},
       "set search.placement (--placement) to upright or any"},
      {{"--scene", upright_t, "--phase", "search+pose", "--pose-placement", "flat"},
       "set pose.placement (--pose-placement) to upright or any"},
      {{"--policy", "psychic"},
       "--policy: unknown search policy 'psychic' (pomcp, sweep, greedy, oracle)"},
      {{"--start", "3"}, "--start: expected x,y, got '3'"},
      {{"--start", "3,y"}, "--start 3,y: 'y' is not a whole number"},
      {{"--start", "20,0"}, "--start: (20, 0) is off the 20 x 20 grid"},
      {{"--start", "-1,4"}, "--start: (-1, 4) is off the 20 x 20 grid"},
      {{"--scene", upright_t, "--start", "2,2"}, "--start: a --scene file names its own"},
      {{"--distractor-colour", "red"},
       "--distractor-colour: distractor colour: 'red' is not other, same or mixed"},
      {{"--scene", upright_t, "--distractor-colour", "same"},
       "--distractor-colour: a --scene file names its own colours"},
  };
  for (const auto& [options, message] : cases) {
    // The small run's settings, unless the case gives its own.
    std::vector<std::string> args = {"--world", "grid", "--objects",
                                     kSource + "/config/objects.yaml"};
    for (const char* flag : {"--n-sim", "--particles", "--episodes"})
      if (std::find(options.begin(), options.end(), flag) == options.end())
        args =
            args + std::vector<std::string>{flag, std::string(flag) == "--episodes" ? "1" : "10"};
    if (std::find(options.begin(), options.end(), "--scene") == options.end())
      args = args + std::vector<std::string>{"--object", "L"};
    const Result r = run(args + options, dir.file("out.json"));
    std::string what;
    for (const std::string& o : options) what += " '" + o + "'";
    EXPECT_NE(exitCode(r.status), 0) << what;
    EXPECT_NE(r.err.find(message), std::string::npos) << what << ": " << r.err;
    EXPECT_EQ(r.err.find("episode "), std::string::npos) << what << " ran: " << r.err;
  }
}

// Sets an environment variable (unsets it for nullptr) for the life of the guard.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    value ? setenv(name, value, 1) : unsetenv(name);
  }
  ~ScopedEnv() { old_.empty() ? unsetenv(name_.c_str()) : setenv(name_.c_str(), old_.c_str(), 1); }

 private:
  std::string name_, old_;
};

bool samePlace(const std::string& a, const std::string& b) {
  std::error_code ec;
  return std::filesystem::equivalent(a, b, ec);
}

TEST(PackageFiles, ApePackageDirIsUsedAsGiven) {
  testing::TempDir dir;
  ScopedEnv given("APE_PACKAGE_DIR", dir.root().c_str());
  ScopedEnv ros("ROS_PACKAGE_PATH", kSource.c_str());
  EXPECT_EQ(packageDirectory(), dir.root());
  try {
    packageFile("config/objects.yaml", "--objects");
    FAIL() << "a file the directory does not hold was found";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("--objects: not given, and the package's "
                                         "config/objects.yaml cannot be found: " +
                                         dir.root() + " has none"),
              std::string::npos)
        << e.what();
  }
}

TEST(PackageFiles, RosPackagePathEntriesThatAreOrHoldThePackage) {
  ScopedEnv given("APE_PACKAGE_DIR", nullptr);
  testing::TempDir other, parent;
  // A package.xml of another package is skipped; the source tree is the package itself.
  std::ofstream(other.file("package.xml")) << "<package><name>other_package</name></package>\n";
  {
    ScopedEnv ros("ROS_PACKAGE_PATH", (other.root() + ":" + kSource).c_str());
    EXPECT_TRUE(samePlace(packageDirectory(), kSource)) << packageDirectory();
    EXPECT_TRUE(samePlace(packageFile("urdf/panda.urdf"), kSource + "/urdf/panda.urdf"));
  }
  // A workspace's src/ (or an install's share/) holds the package as active_pose_estimation/.
  const std::string link = parent.file("active_pose_estimation");
  ASSERT_EQ(symlink(kSource.c_str(), link.c_str()), 0);
  ScopedEnv ros("ROS_PACKAGE_PATH", parent.root().c_str());
  EXPECT_EQ(packageDirectory(), link);
}

TEST(PackageFiles, AnUnsourcedDevelSpaceFindsItsSourceNextToTheProgram) {
  // No ROS_PACKAGE_PATH, no APE_PACKAGE_DIR: the devel space's .catkin names the source space.
  testing::TempDir dir;
  const Result r = run(
      {"--world", "grid", "--object", "L", "--episodes", "1", "--n-sim", "10", "--particles", "10"},
      dir.file("out.json"), {"PATH=/usr/bin:/bin"});
  EXPECT_EQ(exitCode(r.status), 0) << r.err;
  const Result missing = run({"--world", "grid", "--episodes", "1"}, dir.file("out.json"),
                             {"APE_PACKAGE_DIR=/nonexistent"});
  EXPECT_EQ(exitCode(missing.status), 2);
  EXPECT_NE(missing.err.find("--objects: not given, and the package's config/objects.yaml "
                             "cannot be found: /nonexistent has none"),
            std::string::npos)
      << missing.err;
}

}  // namespace
}  // namespace ape
