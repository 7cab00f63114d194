// ape_experiment: headless episodes of the hierarchy, through the same episode, model,
// perception and simulator code as the nodes. No ROS master needed.
//
//   ape_experiment --episodes 100 --observation binary
//
// One CSV row per episode (--csv), progress on stderr, and the JSON summary as the last line
// of stdout.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>

#include "experiment.h"

namespace {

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
  std::string config_file, objects_file = APE_DEFAULT_OBJECTS, csv_file, shard = "0/1";
  cfg.urdf_path = APE_DEFAULT_URDF;
  std::optional<uint64_t> seed;
  ape::ConfigOverrides over;
  app.add_option("--world", cfg.world,
                 "grid (truth with flipped cells) | bullet (simulator + perception)")
      ->capture_default_str();
  app.add_option("--urdf", cfg.urdf_path, "bullet world: the Panda URDF")->capture_default_str();
  app.add_option("--phase", cfg.phase, "search | search+pose")->capture_default_str();
  app.add_option("--observation", over.observation, "grid | binary (default: the config's)");
  app.add_option("--objects", objects_file, "object library YAML")->capture_default_str();
  app.add_option("--object", cfg.objects, "object name (repeatable; default: every object)");
  app.add_option("--placement", over.search_placement,
                 "flat | upright | any: the search's hypotheses and the random targets "
                 "(default: the config's)");
  app.add_option("--scene", cfg.scene_file, "scene YAML instead of random scenes");
  app.add_option("--distractors", cfg.distractors, "random distractor objects per scene")
      ->capture_default_str();
  app.add_option("--occluders", cfg.occluders,
                 "tall obstacles or upright distractors next to the target, per scene")
      ->capture_default_str();

  app.add_option("--n-sim", over.num_simulations,
                 "simulations per planning step, both phases "
                 "(default: the config's)");
  app.add_option("--particles", over.num_particles, "particles K, both phases (default: config)");
  app.add_option("--time-budget-ms", over.time_budget_ms, "plan for this long instead of N_sim");
  app.add_option("--episodes", cfg.episodes, "episodes per object")->capture_default_str();
  app.add_option("--seed", seed,
                 "master seed; episodes derive theirs from it (default: the "
                 "config's search.planner.seed)");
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
    const ape::ObjectLibrary lib = ape::ObjectLibrary::loadFile(objects_file);
    if (!config_file.empty()) cfg.config = ape::loadConfigurationFile(config_file);
    over.applyTo(&cfg.config, "--");
    cfg.seed = seed ? *seed : cfg.config.search.planner.seed;
    if (pose_prior == "handoff") cfg.pose_prior = ape::PosePrior::kHandOff;
    else if (pose_prior == "uniform") cfg.pose_prior = ape::PosePrior::kUniform;
    else throw std::invalid_argument("--pose-prior: '" + pose_prior + "' (handoff, uniform)");
    if (std::sscanf(shard.c_str(), "%d/%d", &cfg.shard_index, &cfg.shard_count) != 2)
      throw std::invalid_argument("--shard: expected i/n, got '" + shard + "'");

    std::ofstream csv;
    if (!csv_file.empty()) {
      csv.open(csv_file);
      if (!csv) throw std::runtime_error("--csv: cannot write '" + csv_file + "'");
      ape::writeCsvHeader(csv);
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
      if (csv) ape::writeCsvRow(csv, cfg, r);
      std::fprintf(
          stderr, "episode %d %s: search %s in %d steps (%s)%s\n", r.index, r.object.c_str(),
          r.search.success ? "found it" : (r.search.terminal ? "WRONG" : "not found"),
          r.search.steps, r.search.terminal ? "terminal rule" : ape::pomcp::toString(r.search.stop),
          r.search.error.empty() ? "" : (" (" + r.search.error + ")").c_str());
      if (cfg.verbose) {
        std::fprintf(stderr, "  believed cells: %s\n  true cells:     %s\n",
                     cellsToString(r.search.estimate).c_str(),
                     cellsToString(r.search.truth).c_str());
      }
      if (r.pose_ran) {
        const auto& e = r.pose.estimate;
        const auto& t = r.scene.target;
        std::fprintf(stderr,
                     "episode %d %s: pose %s in %d steps (%s): %s, yaw %d deg, anchor (%d,%d); "
                     "truth %s, yaw %d deg, anchor (%d,%d)\n",
                     r.index, r.object.c_str(),
                     r.pose.success                                  ? "estimated"
                     : r.pose.estimated_voxels == r.pose.true_voxels ? "right, but not by the rule"
                                                                     : "WRONG",
                     r.pose.steps,
                     r.pose.terminal ? "terminal rule" : ape::pomcp::toString(r.pose.stop),
                     e.orientation < 4 ? "flat" : "upright", 90 * (e.orientation % 4),

                     e.anchor.x, e.anchor.y, t.orientation < 4 ? "flat" : "upright",
                     90 * (t.orientation % 4), t.anchor.x, t.anchor.y);
      }
      if (r.pose_refined)
        std::fprintf(stderr, "episode %d %s: ICP-refined pose error %.2f mm, %.2f deg\n",
                     r.index, r.object.c_str(), r.pose_error_mm, r.pose_error_deg);
    };
    const auto records = ape::runExperiment(cfg, lib, on_episode, on_step, on_pose_step);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << ape::summaryJson(cfg, records, wall) << std::endl;
  } catch (const std::exception& e) {
    std::cerr << "ape_experiment: " << e.what() << std::endl;
    return 2;
  }
  return 0;
}
