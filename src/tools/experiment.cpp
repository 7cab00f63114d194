#include "experiment.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "active_pose_estimation/core/rng.h"
#include "bullet_world.h"

namespace ape {

void validate(const ExperimentConfig& cfg, const ObjectLibrary& lib) {
  if (cfg.world != "grid" && cfg.world != "bullet")
    throw std::invalid_argument("--world: '" + cfg.world + "' (grid, bullet)");
  if (cfg.world == "bullet" && cfg.urdf_path.empty())
    throw std::invalid_argument("--urdf: needed by the bullet world");
  if (cfg.world != "bullet" && cfg.sensor.name != "ideal")
    throw std::invalid_argument("--sensor: '" + cfg.sensor.name +
                                "' needs --world bullet (the grid world has no camera)");
  if (cfg.arm_error && cfg.world != "bullet")
    throw std::invalid_argument("--arm-error: needs --world bullet");
  if (cfg.arm_error && !cfg.sensor.arm.any())
    throw std::invalid_argument("--arm-error: the sensor '" + cfg.sensor.name +
                                "' has no arm errors (its arm section is zero or missing)");
  if (cfg.phase != "search" && cfg.phase != "search+pose")
    throw std::invalid_argument("--phase: '" + cfg.phase + "' (search, search+pose)");
  try {
    cfg.config.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("--config: ") + e.what());
  }
  for (const auto& o : cfg.objects) lib.get(o);
  if (cfg.episodes < 1) throw std::invalid_argument("--episodes: must be >= 1");
  if (cfg.distractors < 0) throw std::invalid_argument("--distractors: must be >= 0");
  if (cfg.occluders < 0) throw std::invalid_argument("--occluders: must be >= 0");
  if (cfg.distractor_colour != DistractorColour::kOther && !cfg.scene_file.empty())
    throw std::invalid_argument("--distractor-colour: a --scene file names its own colours");
  if (cfg.continuous && !cfg.scene_file.empty())
    throw std::invalid_argument("--continuous: a --scene file places its own objects (cx, cy)");
  if (cfg.continuous && cfg.config.search.policy == SearchPolicy::kOracle)
    throw std::invalid_argument(
        "--continuous: the oracle walks to the true hypothesis, and an object off the grid "
        "lies between the hypotheses (not supported yet)");
  if (cfg.start && !cfg.scene_file.empty())
    throw std::invalid_argument("--start: a --scene file names its own agent_start");
  if (cfg.start && !cfg.config.shared.grid.contains(*cfg.start))
    throw std::invalid_argument("--start: (" + std::to_string(cfg.start->x) + ", " +
                                std::to_string(cfg.start->y) + ") is off the " +
                                std::to_string(cfg.config.shared.grid.width) + " x " +
                                std::to_string(cfg.config.shared.grid.height) + " grid");

  if (cfg.shard_count < 1 || cfg.shard_index < 0 || cfg.shard_index >= cfg.shard_count)
    throw std::invalid_argument("--shard: expected i/n with 0 <= i < n");
}

namespace {

// A fixed scene whose target the phase's hypotheses exclude could never be found: refused
// before the first episode, naming the key and the option that set them.
void checkTargetAdmitted(const ExperimentConfig& cfg, const Scene& scene, PlacementSet admitted,
                         const std::string& phase, const std::string& key,
                         const std::string& option) {
  const std::vector<int> ids = Shape::orientationIndices(admitted);
  if (std::find(ids.begin(), ids.end(), scene.target.orientation) != ids.end()) return;
  const bool flat = scene.target.orientation < 4;
  const std::string target = flat ? "flat" : "upright";
  throw std::invalid_argument("--scene " + cfg.scene_file + ": the target " + scene.target.object +
                              (flat ? " lies flat" : " stands upright") + ", but " + phase +
                              " admits " + toString(admitted) + " placements only: set " + key +
                              " (" + option + ") to " + target + " or any");
}

double secondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

double sumSeconds(const std::vector<double>& ms) {
  double s = 0.0;
  for (double x : ms) s += x;
  return 1e-3 * s;
}

// r->times: the simulator's parts (nullptr: grid world), the planners' times, the final
// estimate's, and the rest of wall_s.
void fillTimes(EpisodeRecord* r, const EpisodeTimes* bullet) {
  EpisodeTimes& t = r->times;
  t = bullet ? *bullet : EpisodeTimes();
  t.search_planning_s = sumSeconds(r->search().planning_ms);
  t.pose_planning_s = sumSeconds(r->pose().planning_ms);
  t.icp_s = r->result.refinement_s;
  t.other_s = std::max(0.0, r->wall_s - t.measured());
}

}  // namespace

std::vector<EpisodeRecord> runExperiment(
    const ExperimentConfig& cfg, const ObjectLibrary& lib,
    const std::function<void(const EpisodeRecord&)>& on_episode,
    const std::function<void(const EpisodeRecord&, const pomcp::StepRecord&)>& on_step,
    const std::function<void(const EpisodeRecord&, const pomcp::StepRecord&)>& on_pose_step,
    const std::function<bool()>& cancelled) {
  validate(cfg, lib);
  Configuration config = cfg.config;
  std::vector<std::string> objects = cfg.objects.empty() ? lib.names() : cfg.objects;
  Scene fixed;
  if (!cfg.scene_file.empty()) {
    fixed = loadSceneFile(cfg.scene_file, lib);
    objects = {fixed.target.object};
    checkTargetAdmitted(cfg, fixed, config.search.placement, "the search", "search.placement",
                        "--placement");
    if (cfg.withPose())
      checkTargetAdmitted(cfg, fixed, config.pose.placement, "the pose phase", "pose.placement",
                          "--pose-placement");
    // The scene's table is the run's: the models, perception and the worlds share its grid.
    config.shared.grid = fixed.grid;
    config.validate();
    const bool same_colour = std::any_of(fixed.distractors.begin(), fixed.distractors.end(),
                                         [](const PlacedObject& d) { return d.targetColoured(); });
    if (same_colour && !config.shared.error.same_colour_distractors)
      std::fprintf(stderr,
                   "note: %s holds distractors of the target's colour, but "
                   "error.same_colour_distractors is off: the models take every cell of that "
                   "colour for the target (set it in --config)\n",
                   cfg.scene_file.c_str());
  }
  HierarchyOptions options;
  options.with_pose = cfg.withPose();
  options.pose_prior = cfg.pose_prior;
  options.success = cfg.success;
  options.cancelled = cancelled;
  // The bullet world's simulator, shared by the run's episodes (reset for each one).
  std::unique_ptr<BulletEpisodeSim> bullet;
  if (cfg.world == "bullet")
    bullet = std::make_unique<BulletEpisodeSim>(cfg.urdf_path, config.shared.camera, cfg.sensor,
                                                cfg.arm_error);
  std::vector<EpisodeRecord> out;
  int index = 0;
  for (const std::string& object : objects) {
    for (int e = 0; e < cfg.episodes; ++e, ++index) {
      if (index % cfg.shard_count != cfg.shard_index) continue;
      if (cancelled && cancelled()) return out;
      EpisodeRecord r;
      r.index = index;
      r.object = object;
      r.seed = Rng::derive(cfg.seed, static_cast<uint64_t>(index));
      if (!cfg.scene_file.empty()) {
        r.scene = fixed;
      } else {
        RandomSceneSpec spec;
        spec.grid = config.shared.grid;
        spec.object = object;
        spec.placement = config.search.placement;
        spec.num_occluders = cfg.occluders;
        spec.continuous = cfg.continuous;
        if (cfg.start) spec.agent_start = *cfg.start;
        r.scene = drawEpisodeScene(spec, cfg.distractors, lib, r.seed, cfg.distractor_colour);
      }
      const auto start = std::chrono::steady_clock::now();
      // The worlds: the grid world's ground truth with flipped cells, or one simulator shared
      // by both phases (bullet).
      std::unique_ptr<HierarchyWorld> world;
      if (bullet) {
        bullet->begin(r.scene, lib, Rng::derive(r.seed, SeedStream::kWorldNoise));
        world = std::make_unique<BulletHierarchyWorld>(bullet.get(), config);
      } else {
        world = std::make_unique<GridHierarchyWorld>(r.scene, lib, config.shared,
                                                     config.search.observation, r.seed);
      }
      if (on_step) options.on_search_step = [&](const pomcp::StepRecord& s) { on_step(r, s); };
      if (on_pose_step)
        options.on_pose_step = [&](const pomcp::StepRecord& s) { on_pose_step(r, s); };
      r.result = runHierarchy(config, lib, r.scene, *world, r.seed, options);
      // A cancelled episode is dropped, not recorded: cut short, it is no result.
      if (r.result.cancelled()) return out;
      r.wall_s = secondsSince(start);
      fillTimes(&r, bullet ? &bullet->times : nullptr);
      if (bullet && cfg.arm_error) {
        // The true centroid of the target's cubes, mapped through the last view's error.
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        const std::vector<Cell3> cubes = r.scene.target.voxels(lib);
        for (const Cell3& v : cubes) c += r.scene.grid.voxelCentre(v);
        c /= static_cast<double>(cubes.size());
        const sim::Simulator& s = bullet->sim();
        r.arm_error_mm = 1e3 * (s.cameraPose() * s.trueCameraPose().inverse() * c - c).norm();
      }
      if (on_episode) on_episode(r);
      out.push_back(std::move(r));
    }
  }
  return out;
}

EpisodeTimes& EpisodeTimes::operator+=(const EpisodeTimes& o) {
  setup_s += o.setup_s;
  move_s += o.move_s;
  render_s += o.render_s;
  perception_s += o.perception_s;
  search_planning_s += o.search_planning_s;
  pose_planning_s += o.pose_planning_s;
  icp_s += o.icp_s;
  other_s += o.other_s;
  return *this;
}

namespace {
double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * (v.size() - 1);
  const size_t lo = static_cast<size_t>(pos);
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - lo) * (v[hi] - v[lo]);
}
double mean(const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  double s = 0;
  for (double x : v) s += x;
  return s / v.size();
}
}  // namespace

Figures summarise(const std::vector<const EpisodeRecord*>& records) {
  Figures f;
  f.episodes = static_cast<int>(records.size());
  if (records.empty()) return f;
  std::vector<double> plan_ms, pose_ms, error_mm, error_deg, confidence, arm_mm;
  int successes = 0, pose_successes = 0, end_to_end = 0, pose_runs = 0;
  double steps = 0, pose_steps = 0;
  for (const auto* r : records) {
    const HierarchyResult& h = r->result;
    successes += h.success.search;
    pose_successes += h.success.pose;
    end_to_end += h.success.end_to_end;
    f.on_distractor += h.success.on_distractor;
    f.refuted += h.refuted;
    steps += h.search.steps;
    f.wall_s += r->wall_s;
    f.times += r->times;
    plan_ms.insert(plan_ms.end(), h.search.planning_ms.begin(), h.search.planning_ms.end());
    if (h.pose_ran) {
      ++pose_runs;
      pose_steps += h.pose.steps;
      pose_ms.insert(pose_ms.end(), h.pose.planning_ms.begin(), h.pose.planning_ms.end());
    }
    if (std::isfinite(r->arm_error_mm)) arm_mm.push_back(r->arm_error_mm);
    if (h.refined) {
      error_mm.push_back(1e3 * h.check->translation_m);
      error_deg.push_back(h.check->rotation_rad * 180.0 / M_PI);
      confidence.push_back(h.estimate->confidence);
    }
  }
  f.success_rate = static_cast<double>(successes) / records.size();
  f.mean_steps = steps / records.size();
  f.pose_success_rate = static_cast<double>(pose_successes) / records.size();
  f.end_to_end_rate = static_cast<double>(end_to_end) / records.size();
  f.mean_pose_steps = pose_runs ? pose_steps / pose_runs : 0.0;
  f.mean_pose_planning_ms = mean(pose_ms);
  f.mean_planning_ms = mean(plan_ms);
  f.p95_planning_ms = percentile(plan_ms, 0.95);
  f.pose_refined = static_cast<int>(error_mm.size());
  f.median_pose_error_mm = percentile(error_mm, 0.5);
  f.median_pose_error_deg = percentile(error_deg, 0.5);
  f.median_confidence = percentile(confidence, 0.5);
  f.arm_errors = static_cast<int>(arm_mm.size());
  f.median_arm_error_mm = percentile(arm_mm, 0.5);
  return f;
}

void writeCsvHeader(std::ostream& out) {
  out << "episode,object,seed,placement,orientation,anchor_x,anchor_y,world,phase,observation,"
         "n_sim,particles,steps,terminal,success,estimate_x,estimate_y,estimate_orientation,"
         "truth_cells_seen,final_top_share,mean_planning_ms,p95_planning_ms,pose_ran,pose_prior,"
         "pose_steps,pose_terminal,pose_success,pose_estimate_x,pose_estimate_y,"
         "pose_estimate_orientation,pose_mean_planning_ms,pose_error_mm,pose_error_deg,wall_s,"
         "error,search_stop,pose_stop,occluders,end_to_end,confidence,position_sd_mm,policy,"
         "arm_error_mm,true_cx,true_cy,true_yaw_deg,search_error_mm,search_error_deg,"
         "distractor_colour,refuted,refuted_pose_steps,on_distractor\n";
}

void writeCsvRow(std::ostream& out, const ExperimentConfig& cfg, const EpisodeRecord& r) {
  std::vector<const EpisodeRecord*> one{&r};
  const Figures f = summarise(one);
  const HierarchyResult& h = r.result;
  const auto& t = r.scene.target;
  const bool flat = t.orientation < 4;
  out << r.index << ',' << r.object << ',' << r.seed << ',' << (flat ? "flat" : "upright") << ','
      << t.orientation << ',' << t.anchor.x << ',' << t.anchor.y << ',' << cfg.world << ','
      << cfg.phase << ',' << toString(cfg.config.search.observation) << ','
      << cfg.config.search.planner.num_simulations << ',' << cfg.config.search.planner.num_particles
      << ',' << h.search.steps << ',' << h.search.terminal() << ',' << h.success.search << ','
      << h.search.estimated_pose.anchor.x << ',' << h.search.estimated_pose.anchor.y << ','
      << h.search.estimated_pose.orientation << ',' << h.search.truth_cells_seen << ','
      << h.search.final_top_share << ',' << f.mean_planning_ms << ',' << f.p95_planning_ms << ','
      << h.pose_ran << ',' << (cfg.pose_prior == PosePrior::kHandOff ? "handoff" : "uniform") << ','
      << h.pose.steps << ',' << h.pose.terminal() << ',' << h.success.pose << ','
      << h.pose.estimate.anchor.x << ',' << h.pose.estimate.anchor.y << ','
      << h.pose.estimate.orientation << ',' << f.mean_pose_planning_ms << ',';
  if (h.refined)
    out << 1e3 * h.check->translation_m << ',' << h.check->rotation_rad * 180.0 / M_PI << ',';
  else
    out << ",,";  // empty: no refined pose (grid world, or no pose phase)
  out << r.wall_s << ',' << '"' << h.search.error << h.pose.error << '"' << ','
      << pomcp::toString(h.search.stop) << ',' << (h.pose_ran ? pomcp::toString(h.pose.stop) : "")
      << ',' << cfg.occluders << ',' << h.success.end_to_end << ',';
  if (h.refined)
    out << h.estimate->confidence << ',' << 1e3 * h.estimate->positionSpreadM();
  else
    out << ',';  // empty: as the pose error
  out << ',' << toString(cfg.config.search.policy) << ',';
  if (std::isfinite(r.arm_error_mm)) out << r.arm_error_mm;  // empty: no arm error
  out << ',';
  if (t.off_grid)  // empty on the grid (its pose is the anchor and orientation)
    out << t.off_grid->cx << ',' << t.off_grid->cy << ',' << t.off_grid->yaw_rad * 180.0 / M_PI;
  else
    out << ",,";
  out << ',' << 1e3 * h.search.top_error.translation_m << ','
      << h.search.top_error.rotation_rad * 180.0 / M_PI << ',' << toString(cfg.distractor_colour)
      << ',' << h.refuted << ',' << h.refuted_pose_steps << ',' << h.success.on_distractor << '\n';
}

std::string summaryJson(const ExperimentConfig& cfg, const std::vector<EpisodeRecord>& records,
                        double wall_s, const std::string& interrupted_by) {
  auto figures = [&](const Figures& f) {
    nlohmann::json j;
    j["episodes"] = f.episodes;
    j["success_rate"] = f.success_rate;
    j["mean_steps"] = f.mean_steps;
    j["mean_search_steps"] = f.mean_steps;
    j["ended_on_distractor"] = f.on_distractor;
    j["refuted_pose_phases"] = f.refuted;
    if (cfg.withPose()) {
      j["pose_success_rate"] = f.pose_success_rate;
      j["end_to_end_rate"] = f.end_to_end_rate;
      j["mean_pose_steps"] = f.mean_pose_steps;
      j["mean_pose_planning_ms"] = f.mean_pose_planning_ms;
      if (cfg.world == "bullet") {  // the ICP-refined pose against the truth
        j["pose_refined"] = f.pose_refined;
        j["median_pose_error_mm"] =
            f.pose_refined ? nlohmann::json(f.median_pose_error_mm) : nlohmann::json(nullptr);
        j["median_pose_error_deg"] =
            f.pose_refined ? nlohmann::json(f.median_pose_error_deg) : nlohmann::json(nullptr);
        j["median_confidence"] =
            f.pose_refined ? nlohmann::json(f.median_confidence) : nlohmann::json(nullptr);
        if (cfg.arm_error)
          j["median_arm_error_mm"] =
              f.arm_errors ? nlohmann::json(f.median_arm_error_mm) : nlohmann::json(nullptr);
      }
    } else {
      j["pose_success_rate"] = nullptr;  // no pose phase in this run
    }
    j["mean_planning_ms"] = f.mean_planning_ms;
    j["p95_planning_ms"] = f.p95_planning_ms;
    return j;
  };
  std::vector<const EpisodeRecord*> all;
  std::map<std::string, std::vector<const EpisodeRecord*>> per;
  std::vector<std::string> order;
  for (const auto& r : records) {
    all.push_back(&r);
    if (!per.count(r.object)) order.push_back(r.object);
    per[r.object].push_back(&r);
  }
  const Figures total = summarise(all);
  nlohmann::json j = figures(total);
  j["wall_s"] = wall_s;
  // Where the episodes' time went (seconds, summed over the episodes; EpisodeTimes).
  const EpisodeTimes& t = total.times;
  j["time_s"] = {{"setup", t.setup_s},
                 {"move", t.move_s},
                 {"render", t.render_s},
                 {"perception", t.perception_s},
                 {"search_planning", t.search_planning_s},
                 {"pose_planning", t.pose_planning_s},
                 {"icp", t.icp_s},
                 {"other", t.other_s},
                 {"episodes", total.wall_s}};
  nlohmann::json po = nlohmann::json::object();
  for (const auto& name : order) {
    nlohmann::json f = figures(summarise(per[name]));
    double w = 0;
    for (const auto* r : per[name]) w += r->wall_s;
    f["wall_s"] = w;
    po[name] = f;
  }
  j["per_object"] = po;
  j["world"] = cfg.world;
  if (cfg.world == "bullet") j["sensor"] = cfg.sensor.name;
  if (cfg.world == "bullet") j["arm_error"] = cfg.arm_error;
  j["cell_flip_probability"] = cfg.config.shared.error.cell_flip_probability;
  j["camera_tilt_deg"] = cfg.config.shared.camera.tilt_deg;
  j["camera_yaw_deg"] = cfg.config.shared.camera.yaw_deg;
  j["phase"] = cfg.phase;
  j["distractor_colour"] = toString(cfg.distractor_colour);
  j["same_colour_distractors"] = cfg.config.shared.error.same_colour_distractors;
  j["observation"] = toString(cfg.config.search.observation);
  j["policy"] = toString(cfg.config.search.policy);
  if (cfg.withPose())
    j["pose_prior"] = cfg.pose_prior == PosePrior::kHandOff ? "handoff" : "uniform";
  j["n_sim"] = cfg.config.search.planner.num_simulations;
  j["particles"] = cfg.config.search.planner.num_particles;
  j["seed"] = cfg.seed;
  j["shard"] = std::to_string(cfg.shard_index) + "/" + std::to_string(cfg.shard_count);
  if (!interrupted_by.empty()) j["interrupted"] = interrupted_by;
  return j.dump();
}

}  // namespace ape
