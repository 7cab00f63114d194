// The headless experiment: episodes over objects and seeds, CSV rows, a JSON summary
// (README "ape_experiment" lists its options and outputs).
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "active_pose_estimation/config/configuration.h"
#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/hierarchy/hierarchy.h"
#include "active_pose_estimation/sim/sensor_profile.h"

namespace ape {

struct ExperimentConfig {
  std::string world = "grid";        // grid | bullet
  std::string urdf_path;             // bullet: the Panda URDF
  sim::SensorProfile sensor;         // bullet: the camera's profile (--sensor; default ideal)
  bool arm_error = false;            // bullet: the profile's arm errors (--arm-error)
  std::string phase = "search";      // search | search+pose
  std::vector<std::string> objects;  // in turn; empty = every object of the library
  std::string scene_file;            // instead of random scenes
  int distractors = 0;
  // Random scenes: the distractors' colours (--distractor-colour). Same or mixed also tells
  // the search that objects of the target's colour may stand on the table
  // (error.same_colour_distractors).
  DistractorColour distractor_colour = DistractorColour::kOther;
  int occluders = 0;           // tall objects next to the target (RandomSceneSpec)
  bool continuous = false;     // random scenes: objects off the grid (RandomSceneSpec)
  std::optional<Cell2> start;  // random scenes: the camera's first cell (default (0, 0))

  int episodes = 100;  // per object
  uint64_t seed = 1;
  int shard_index = 0;
  int shard_count = 1;
  bool verbose = false;  // print every step
  Configuration config;  // search, pose and perception (bullet world)
  PosePrior pose_prior = PosePrior::kHandOff;
  SuccessRule success;  // the end-to-end rule's tolerances
  bool withPose() const { return phase == "search+pose"; }
};

// Where an episode's time went, seconds: the Bullet world's parts (BulletEpisodeSim::times),
// the planners' searches, the final estimate (its ICP); `other` is the rest of wall_s (belief
// updates, stop rules, the hand-off, scene generation). The grid world has no setup, move,
// render or perception.
struct EpisodeTimes {
  double setup_s = 0.0;
  double move_s = 0.0;
  double render_s = 0.0;
  double perception_s = 0.0;
  double search_planning_s = 0.0;
  double pose_planning_s = 0.0;
  double icp_s = 0.0;
  double other_s = 0.0;
  // Every part but other_s.
  double measured() const {
    return setup_s + move_s + render_s + perception_s + search_planning_s + pose_planning_s + icp_s;
  }
  EpisodeTimes& operator+=(const EpisodeTimes& o);
};

struct EpisodeRecord {
  int index = 0;  // in the unsharded episode list
  std::string object;
  uint64_t seed = 0;  // the episode seed (its streams: core/rng.h SeedStream)
  Scene scene;
  // The search, the pose phase, the final estimate and its check against the truth
  // (hierarchy/hierarchy.h); the pose error is reported where the estimate was refined on
  // observed points (the Bullet world), the confidence with it.
  HierarchyResult result;
  double wall_s = 0.0;
  EpisodeTimes times;
  // With the arm's errors on (--arm-error): how far the reported camera pose of the last
  // view puts the true centroid of the target's cubes from where it is, mm (the error the
  // calibration alone gives the estimate). NaN without.
  double arm_error_mm = std::numeric_limits<double>::quiet_NaN();

  const SearchResult& search() const { return result.search; }
  const PoseResult& pose() const { return result.pose; }
};

struct Figures {
  int episodes = 0;
  double success_rate = 0.0;       // hierarchy/success.h: the search's
  double mean_steps = 0.0;         // search steps
  double pose_success_rate = 0.0;  // the pose phase's, over every episode
  double end_to_end_rate = 0.0;
  int on_distractor = 0;         // episodes that ended on a same-coloured distractor
  int refuted = 0;               // pose phases refuted by one (the search went on)
  double mean_pose_steps = 0.0;  // over the episodes whose pose phase ran
  double mean_pose_planning_ms = 0.0;
  int pose_refined = 0;  // episodes with a refined pose error (bullet world)
  double median_pose_error_mm = 0.0;
  double median_pose_error_deg = 0.0;
  double median_confidence = 0.0;  // over the refined episodes
  int arm_errors = 0;              // episodes with an arm error (--arm-error)
  double median_arm_error_mm = 0.0;
  double mean_planning_ms = 0.0;
  double p95_planning_ms = 0.0;
  double wall_s = 0.0;
  EpisodeTimes times;  // summed over the episodes
};

// Throws std::invalid_argument on a bad configuration.
void validate(const ExperimentConfig& cfg, const ObjectLibrary& lib);

// Runs this shard's episodes in order; calls on_episode after each. Throws
// std::invalid_argument before the first episode for a bad configuration, or a fixed scene
// whose target the phases' placements exclude. When `cancelled` returns true (it is asked
// before each episode and each step) the run ends: the episode in flight is dropped, and the
// records of the finished ones are returned.
std::vector<EpisodeRecord> runExperiment(
    const ExperimentConfig& cfg, const ObjectLibrary& lib,
    const std::function<void(const EpisodeRecord&)>& on_episode,
    const std::function<void(const EpisodeRecord&, const pomcp::StepRecord&)>& on_step = {},
    const std::function<void(const EpisodeRecord&, const pomcp::StepRecord&)>& on_pose_step = {},
    const std::function<bool()>& cancelled = {});

Figures summarise(const std::vector<const EpisodeRecord*>& records);

void writeCsvHeader(std::ostream& out);
void writeCsvRow(std::ostream& out, const ExperimentConfig& cfg, const EpisodeRecord& r);
// The one-line JSON summary (README "ape_experiment"); of a run that a signal ended, with
// "interrupted": the signal's name (`interrupted_by`, e.g. "SIGINT").
std::string summaryJson(const ExperimentConfig& cfg, const std::vector<EpisodeRecord>& records,
                        double wall_s, const std::string& interrupted_by = "");

}  // namespace ape
