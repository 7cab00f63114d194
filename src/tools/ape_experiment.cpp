// ape_experiment: headless episodes of the hierarchy, through the same episode, model,
// perception and simulator code as the nodes. No ROS master needed.
//
//   ape_experiment --episodes 100 --observation binary
//
// One CSV row per episode (--csv), progress on stderr, and the JSON summary as the last line
// of stdout. Nothing finished is lost:
//   - each row is written whole, in one write(2), as its episode ends;
//   - SIGINT or SIGTERM ends the run between two steps: the episode in flight is dropped (cut
//     short it is no result, and its seed derives from its index, so a rerun repeats it
//     exactly), the summary of the finished episodes is printed with "interrupted": the
//     signal, and the exit code is 128 + the signal (130, 143). A second signal ends the
//     program at once;
//   - a write that fails (the CSV, stdout) ends the program with exit code 2 and a message on
//     stderr naming what failed, as does a bad option or file.
#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <optional>
#include <sstream>
#include <type_traits>

#include "active_pose_estimation/core/camera.h"

#include "experiment.h"
#include "package_files.h"

namespace {

// The signal that asked the run to end; 0: none.
volatile std::sig_atomic_t g_signal = 0;

void onSignal(int sig) {
  g_signal = sig;
}

// SIGINT and SIGTERM ask the run to end (runExperiment looks between episodes and steps).
// SA_RESETHAND: a second one ends the program at once; SA_RESTART: a write under way is not
// cut short. A closed pipe on stdout is a write error with a message, not a silent SIGPIPE.
void installSignalHandlers() {
  struct sigaction sa {};
  sa.sa_handler = onSignal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND | SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

// A closed standard stream would become the next file opened (the CSV), and what is written
// to the stream would land in it. stdout carries the summary: without it the run is refused;
// a closed stdin or stderr is pointed at /dev/null.
void checkStandardStreams() {
  if (fcntl(STDOUT_FILENO, F_GETFD) < 0)
    throw std::runtime_error("stdout: closed, but the JSON summary goes there");
  for (int fd : {STDIN_FILENO, STDERR_FILENO})
    if (fcntl(fd, F_GETFD) < 0 && open("/dev/null", O_RDWR) != fd)
      throw std::runtime_error("cannot open /dev/null for a closed standard stream");
}

// Writes all of `text` to `fd`; throws std::runtime_error "<what>: write failed: <reason>".
void writeAll(int fd, const std::string& text, const std::string& what) {
  for (size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw std::runtime_error(what + ": write failed: " + std::strerror(errno));
    done += static_cast<size_t>(n);
  }
}

// The CSV file. A row reaches the file in one write(2), with no buffer in between, so a run
// that ends at any point (a signal, a crash, a kill) leaves only whole rows; a disk that fills
// up in the middle of a row has the file cut back to the last whole one.
class CsvFile {
 public:
  explicit CsvFile(const std::string& path) : what_("--csv '" + path + "'") {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd_ < 0) throw std::runtime_error(what_ + ": cannot open: " + std::strerror(errno));
  }
  ~CsvFile() { ::close(fd_); }
  CsvFile(const CsvFile&) = delete;
  CsvFile& operator=(const CsvFile&) = delete;

  void writeRow(const std::string& row) {
    try {
      writeAll(fd_, row, what_);
    } catch (const std::runtime_error&) {
      // Back to the last whole row (this fails, harmlessly, for a device such as /dev/full).
      const int cut = ftruncate(fd_, size_);
      static_cast<void>(cut);
      throw;
    }
    size_ += static_cast<off_t>(row.size());
  }

 private:
  std::string what_;
  int fd_ = -1;
  off_t size_ = 0;
};

// Why `text` is not, as a whole, a decimal number of type T; "" when it is (*value then holds
// it). CLI11 alone takes "" as no value (the default stays), "0x10" as 16 and "-5" for an
// unsigned as 2^64 - 5. "nan" and "inf" are numbers here: the range checks refuse them by name.
template <class T>
std::string notANumber(const std::string& text, T* value) {
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, *value);
  if (ec == std::errc::result_out_of_range) return "'" + text + "' is out of range";
  if (text.empty() || ec != std::errc() || ptr != end) {
    const char* kind = !std::is_integral_v<T>  ? "a number"
                       : std::is_unsigned_v<T> ? "a whole number >= 0"
                                               : "a whole number";
    return "'" + text + "' is not " + kind;
  }
  return "";
}

// The check of a number option; CLI11 puts the option's name before the problem.
template <class T>
CLI::Validator number() {
  return CLI::Validator(
      [](std::string& text) {
        T value;
        return notANumber(text, &value);
      },
      "");
}

// How a phase ended, for the progress lines.
const char* stopInWords(ape::pomcp::StopReason stop) {
  switch (stop) {
    case ape::pomcp::StopReason::kTerminal:
      return "terminal rule";
    case ape::pomcp::StopReason::kSettled:
      return "settle rule";
    default:
      return ape::pomcp::toString(stop);
  }
}

std::string cellsToString(const std::vector<ape::Cell2>& cells) {
  std::string s;
  for (const auto& c : cells)
    s += (s.empty() ? "" : " ") + std::string("(") + std::to_string(c.x) + "," +
         std::to_string(c.y) + ")";
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Headless episodes of hierarchical active pose estimation (Hellwig et al.)"};
  ape::ExperimentConfig cfg;
  std::string config_file, objects_file, csv_file, shard = "0/1";
  std::optional<uint64_t> seed;
  ape::ConfigOverrides over;
  app.add_option("--world", cfg.world,
                 "grid (truth with flipped cells) | bullet (simulator + perception)")
      ->capture_default_str();
  app.add_option("--urdf", cfg.urdf_path,
                 "bullet world: the Panda URDF (default: the package's urdf/panda.urdf)");
  std::string sensor;
  app.add_option("--sensor", sensor,
                 "bullet world: the camera's sensor profile, a name of config/sensors/ (ideal, "
                 "d405, d435) or a profile file (default: ideal); the beliefs assume its "
                 "measured error rate (its model section) where it has one");
  app.add_flag("--arm-error", cfg.arm_error,
               "bullet world: the sensor profile's arm errors (hand-eye calibration per "
               "episode, repeatability per move): TF reports a pose off the true one");
  std::optional<double> tilt_deg, yaw_deg;
  app.add_option("--camera-tilt-deg", tilt_deg,
                 "the camera's pitch towards its image's top, deg, 0..45 (default: the config's "
                 "camera.tilt_deg, 0: straight down)");
  app.add_option(
      "--camera-yaw-deg", yaw_deg,
      "the camera's turn about the vertical, deg (default: the config's camera.yaw_deg)");
  app.add_option("--phase", cfg.phase, "search | search+pose")->capture_default_str();
  app.add_option("--observation", over.observation, "grid | binary (default: the config's)");
  app.add_option("--objects", objects_file,
                 "object library YAML (default: the package's config/objects.yaml)");
  app.add_option("--object", cfg.objects, "object name (repeatable; default: every object)");
  app.add_option("--policy", over.policy,
                 "pomcp | sweep | greedy | oracle (knows the truth): who chooses the search's "
                 "moves (default: the config's)");
  app.add_option("--placement", over.search_placement,
                 "flat | upright | any: the search's hypotheses and the random targets "
                 "(default: the config's)");
  app.add_option("--scene", cfg.scene_file, "scene YAML instead of random scenes");
  app.add_option("--distractors", cfg.distractors, "random distractor objects per scene")
      ->capture_default_str()
      ->check(number<int>());
  std::string distractor_colour = "other";
  app.add_option("--distractor-colour", distractor_colour,
                 "other | same | mixed: the random distractors' colours (same: the target's, "
                 "of another shape; mixed: each at even odds); same and mixed set "
                 "error.same_colour_distractors")
      ->capture_default_str();
  app.add_option("--occluders", cfg.occluders,
                 "tall obstacles or upright distractors next to the target, per scene")
      ->capture_default_str()
      ->check(number<int>());

  app.add_flag("--continuous", cfg.continuous,
               "random scenes: the objects lie off the grid, at any position and yaw; judged "
               "by the pose's error (5 mm, 5 deg), the search by its footprint's overlap");

  app.add_option("--n-sim", over.num_simulations,
                 "simulations per planning step, both phases "
                 "(default: the config's)")
      ->check(number<int>());
  app.add_option("--particles", over.num_particles, "particles K, both phases (default: config)")
      ->check(number<int>());
  app.add_option("--time-budget-ms", over.time_budget_ms, "plan for this long instead of N_sim")
      ->check(number<double>());
  std::string start;
  app.add_option("--start", start,
                 "x,y: the camera's first cell in random scenes (default: 0,0, a corner)");
  app.add_option("--episodes", cfg.episodes, "episodes per object")
      ->capture_default_str()
      ->check(number<int>());
  app.add_option("--seed", seed,
                 "master seed; episodes derive theirs from it (default: the "
                 "config's search.planner.seed)")
      ->check(number<uint64_t>());
  app.add_option("--shard", shard, "i/n: run the i-th of n disjoint parts")->capture_default_str();
  app.add_option("--csv", csv_file, "write one row per episode here");
  app.add_option("--config", config_file,
                 "configuration YAML (search, pose, perception; default: the compiled-in "
                 "defaults, which are config/ape.yaml)");
  app.add_flag("--verbose,-v", cfg.verbose, "print every step of every episode");
  std::string pose_prior = "handoff";
  app.add_option("--pose-prior", pose_prior, "handoff | uniform: the pose phase's prior")
      ->capture_default_str();
  app.add_option("--pose-placement", over.pose_placement,
                 "flat | upright | any: the pose phase's hypotheses (default: the config's)");
  CLI11_PARSE(app, argc, argv);

  const auto t0 = std::chrono::steady_clock::now();
  try {
    checkStandardStreams();
    installSignalHandlers();
    // The package's files where no option gives them (package_files.h says where they are).
    if (objects_file.empty()) objects_file = ape::packageFile("config/objects.yaml", "--objects");
    if (cfg.world == "bullet" && cfg.urdf_path.empty())
      cfg.urdf_path = ape::packageFile("urdf/panda.urdf", "--urdf");
    if (!sensor.empty()) {
      try {
        cfg.sensor = ape::sim::loadSensorProfileFile(
            ape::sim::sensorProfilePath(sensor, ape::packageDirectory()));
      } catch (const std::exception& e) {
        throw std::invalid_argument(std::string("--sensor: ") + e.what());
      }
    }
    const ape::ObjectLibrary lib = ape::ObjectLibrary::loadFile(objects_file);
    if (!config_file.empty()) cfg.config = ape::loadConfigurationFile(config_file);
    over.applyTo(&cfg.config, "--");
    for (auto [value, field, option] :
         {std::tuple{tilt_deg, &cfg.config.shared.camera.tilt_deg, "--camera-tilt-deg"},
          std::tuple{yaw_deg, &cfg.config.shared.camera.yaw_deg, "--camera-yaw-deg"}}) {
      if (!value) continue;
      *field = *value;
      try {
        cfg.config.validate();
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(std::string(option) + ": " + e.what());
      }
    }
    // The models assume what the sensor gives: its measured error rate (ape_calibrate) and
    // where its depth returns points.
    ape::sim::adoptSensorModel(cfg.sensor, &cfg.config.shared);
    cfg.seed = seed ? *seed : cfg.config.search.planner.seed;
    try {
      cfg.distractor_colour = ape::distractorColourFromString(distractor_colour);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("--distractor-colour: ") + e.what());
    }
    if (cfg.distractor_colour != ape::DistractorColour::kOther)
      cfg.config.shared.error.same_colour_distractors = true;
    if (pose_prior == "handoff")
      cfg.pose_prior = ape::PosePrior::kHandOff;
    else if (pose_prior == "uniform")
      cfg.pose_prior = ape::PosePrior::kUniform;
    else
      throw std::invalid_argument("--pose-prior: '" + pose_prior + "' (handoff, uniform)");
    if (!start.empty()) {
      const size_t comma = start.find(',');
      if (comma == std::string::npos)
        throw std::invalid_argument("--start: expected x,y, got '" + start + "'");
      ape::Cell2 c;
      for (auto [part, out] :
           {std::pair{start.substr(0, comma), &c.x}, std::pair{start.substr(comma + 1), &c.y}}) {
        const std::string problem = notANumber(part, out);
        if (!problem.empty()) throw std::invalid_argument("--start " + start + ": " + problem);
      }
      cfg.start = c;
    }
    const size_t slash = shard.find('/');
    if (slash == std::string::npos)
      throw std::invalid_argument("--shard: expected i/n, got '" + shard + "'");
    for (auto [part, out] : {std::pair{shard.substr(0, slash), &cfg.shard_index},
                             std::pair{shard.substr(slash + 1), &cfg.shard_count}}) {
      const std::string problem = notANumber(part, out);
      if (!problem.empty()) throw std::invalid_argument("--shard " + shard + ": " + problem);
    }

    std::optional<CsvFile> csv;
    if (!csv_file.empty()) {
      csv.emplace(csv_file);
      std::ostringstream header;
      ape::writeCsvHeader(header);
      csv->writeRow(header.str());
    }
    auto on_step = [&](const ape::EpisodeRecord& r, const ape::pomcp::StepRecord& s) {
      if (!cfg.verbose) return;
      std::fprintf(stderr,
                   "[%s #%d] step %3d %-5s agent (%2d,%2d)  particles kept %3d (+%d fresh%s)  "
                   "footprints %3d  top %.2f  entropy %.2f bit  plan %.2f ms\n",
                   r.object.c_str(), r.index, s.step, ape::actionName(s.action), s.agent.x,
                   s.agent.y, s.update.consistent, s.update.reinvigorated,
                   s.update.rebuilt ? ", rebuilt" : "", s.belief.distinct, s.belief.top_share,
                   s.belief.entropy_bits, s.planning_ms);
    };
    auto on_pose_step = [&](const ape::EpisodeRecord& r, const ape::pomcp::StepRecord& s) {
      if (!cfg.verbose) return;
      std::fprintf(stderr,
                   "[%s #%d] pose %3d %-5s agent (%2d,%2d)  particles kept %3d (+%d fresh%s)  "
                   "voxel sets %3d  top %.2f  entropy %.2f bit  plan %.2f ms\n",
                   r.object.c_str(), r.index, s.step, ape::actionName(s.action), s.agent.x,
                   s.agent.y, s.update.consistent, s.update.reinvigorated,
                   s.update.rebuilt ? ", rebuilt" : "", s.belief.distinct, s.belief.top_share,
                   s.belief.entropy_bits, s.planning_ms);
    };
    auto on_episode = [&](const ape::EpisodeRecord& r) {
      if (csv) {
        std::ostringstream row;
        ape::writeCsvRow(row, cfg, r);
        csv->writeRow(row.str());
      }
      const ape::HierarchyResult& h = r.result;
      std::fprintf(stderr, "episode %d %s: search %s in %d steps (%s)%s\n", r.index,
                   r.object.c_str(),
                   h.success.search ? "found it" : (h.search.concluded() ? "WRONG" : "not found"),
                   h.search.steps, stopInWords(h.search.stop),
                   h.search.error.empty() ? "" : (" (" + h.search.error + ")").c_str());
      if (cfg.verbose) {
        std::fprintf(stderr, "  believed cells: %s\n  true cells:     %s\n",
                     cellsToString(h.search.estimate).c_str(),
                     cellsToString(h.search.truth).c_str());
        for (const ape::PlacedObject& d : r.scene.distractors)
          std::fprintf(stderr, "  distractor %s (%s): %s\n", d.object.c_str(),
                       d.targetColoured() ? "the target's colour" : "another colour",
                       cellsToString(d.footprint(lib)).c_str());
      }
      if (h.refuted > 0)
        std::fprintf(stderr,
                     "episode %d %s: %d pose phase%s (%d steps) found an object of the target's "
                     "colour and another shape where the search ended; the search went on\n",
                     r.index, r.object.c_str(), h.refuted, h.refuted > 1 ? "s" : "",
                     h.refuted_pose_steps);
      if (h.pose_ran) {
        const auto& e = h.pose.estimate;
        const auto& t = r.scene.target;
        std::fprintf(stderr,
                     "episode %d %s: pose %s in %d steps (%s): %s, yaw %d deg, anchor (%d,%d); "
                     "truth %s, yaw %d deg, anchor (%d,%d)\n",
                     r.index, r.object.c_str(),
                     h.success.pose                                  ? "estimated"
                     : h.pose.estimated_voxels == h.pose.true_voxels ? "right, but not by the rule"
                                                                     : "WRONG",
                     h.pose.steps, stopInWords(h.pose.stop), e.orientation < 4 ? "flat" : "upright",
                     90 * (e.orientation % 4), e.anchor.x, e.anchor.y,
                     t.orientation < 4 ? "flat" : "upright", 90 * (t.orientation % 4), t.anchor.x,
                     t.anchor.y);
      }
      if (h.refined)
        std::fprintf(stderr,
                     "episode %d %s: ICP-refined pose error %.2f mm, %.2f deg; confidence %.3f, "
                     "position spread %.2f mm; end to end: %s\n",
                     r.index, r.object.c_str(), 1e3 * h.check->translation_m,
                     h.check->rotation_rad * 180.0 / M_PI, h.estimate->confidence,
                     1e3 * h.estimate->positionSpreadM(), h.success.end_to_end ? "right" : "WRONG");
    };
    const ape::CameraSpec& camera = cfg.config.shared.camera;
    if (camera.tilt_deg != 0.0 || camera.yaw_deg != 0.0)
      std::fprintf(stderr,
                   "ape_experiment: camera tilted %.1f deg, turned %.1f deg; it may be over the "
                   "cells %s\n",
                   camera.tilt_deg, camera.yaw_deg,
                   ape::cameraCells(cfg.config.shared.grid, camera).describe().c_str());
    const auto records = ape::runExperiment(cfg, lib, on_episode, on_step, on_pose_step,
                                            [] { return g_signal != 0; });
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const int sig = g_signal;
    const std::string signal_name = sig == 0 ? "" : sig == SIGINT ? "SIGINT" : "SIGTERM";
    writeAll(STDOUT_FILENO, ape::summaryJson(cfg, records, wall, signal_name) + "\n",
             "stdout (the JSON summary)");
    if (sig != 0) {
      std::fprintf(stderr,
                   "ape_experiment: %s: ended after %zu finished episodes; the one under way, "
                   "if any, is dropped\n",
                   signal_name.c_str(), records.size());
      return 128 + sig;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "ape_experiment: %s\n", e.what());
    return 2;
  }
  return 0;
}
