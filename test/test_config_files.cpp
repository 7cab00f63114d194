// Every shipped YAML loads; the compiled-in configuration is config/ape.yaml's; bad files
// are refused naming the field.
#include <gtest/gtest.h>

#include <dirent.h>

#include <cmath>

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "active_pose_estimation/config/configuration.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/core/yaml_util.h"

namespace ape {
namespace {

const std::string kConfig = std::string(APE_SOURCE_DIR) + "/config";

std::vector<std::string> yamlFiles(const std::string& dir) {
  std::vector<std::string> out;
  if (DIR* d = opendir(dir.c_str())) {
    while (dirent* e = readdir(d)) {
      const std::string n = e->d_name;
      if (n.size() > 5 && n.substr(n.size() - 5) == ".yaml") out.push_back(dir + "/" + n);
    }
    closedir(d);
  }
  return out;
}

void expectPlannersEqual(const pomcp::PlannerOptions& a, const pomcp::PlannerOptions& b,
                         const std::string& what) {
  EXPECT_EQ(a.num_simulations, b.num_simulations) << what;
  EXPECT_EQ(a.time_budget_ms, b.time_budget_ms) << what;
  EXPECT_EQ(a.num_particles, b.num_particles) << what;
  EXPECT_EQ(a.discount, b.discount) << what;
  EXPECT_EQ(a.max_depth, b.max_depth) << what;
  EXPECT_EQ(a.exploration_constant, b.exploration_constant) << what;
  EXPECT_EQ(a.reuse_tree, b.reuse_tree) << what;
  EXPECT_EQ(a.select_by_visits, b.select_by_visits) << what;
  EXPECT_EQ(a.reinvigoration_fraction, b.reinvigoration_fraction) << what;
  EXPECT_EQ(a.reinvigoration_log_ratio, b.reinvigoration_log_ratio) << what;
  EXPECT_EQ(a.seed, b.seed) << what;
}

TEST(ConfigFiles, ObjectsLoadWithTheSevenLetters) {
  const auto lib = ObjectLibrary::loadFile(kConfig + "/objects.yaml");
  EXPECT_EQ(lib.names(), (std::vector<std::string>{"I", "O", "L", "T", "U", "Z", "H"}));
  EXPECT_EQ(lib.get("H").numCubes(), 7);
}

TEST(ConfigFiles, TheCompiledInConfigurationIsTheShippedFile) {
  // Every value, not a sample: a tool without --config must run what config/ape.yaml says.
  const Configuration f = loadConfigurationFile(kConfig + "/ape.yaml");
  const Configuration d;
  EXPECT_EQ(f.shared.grid.width, d.shared.grid.width);
  EXPECT_EQ(f.shared.grid.height, d.shared.grid.height);
  EXPECT_EQ(f.shared.grid.levels, d.shared.grid.levels);
  EXPECT_EQ(f.shared.grid.cell_size_m, d.shared.grid.cell_size_m);
  const Intrinsics& kf = f.shared.camera.intrinsics;
  const Intrinsics& kd = d.shared.camera.intrinsics;
  EXPECT_EQ(kf.width, kd.width);
  EXPECT_EQ(kf.height, kd.height);
  EXPECT_EQ(kf.fx, kd.fx);
  EXPECT_EQ(kf.cx, kd.cx);
  EXPECT_EQ(f.shared.camera.height_m, d.shared.camera.height_m);
  EXPECT_EQ(f.shared.error.cell_flip_probability, d.shared.error.cell_flip_probability);
  EXPECT_EQ(f.shared.error.num_classes, d.shared.error.num_classes);
  EXPECT_EQ(f.search.observation, d.search.observation);
  EXPECT_EQ(f.search.placement, d.search.placement);
  EXPECT_EQ(f.search.rewards.action, d.search.rewards.action);
  EXPECT_EQ(f.search.rewards.exploration, d.search.rewards.exploration);
  EXPECT_EQ(f.search.rewards.discovery, d.search.rewards.discovery);
  EXPECT_EQ(f.search.rewards.reobserve, d.search.rewards.reobserve);
  EXPECT_EQ(f.search.rewards.terminal, d.search.rewards.terminal);
  EXPECT_EQ(f.search.rewards.frontier, d.search.rewards.frontier);
  expectPlannersEqual(f.search.planner, d.search.planner, "search.planner");
  EXPECT_EQ(f.search.rollout_policy, d.search.rollout_policy);
  EXPECT_EQ(f.search.rollout_greedy_probability, d.search.rollout_greedy_probability);
  EXPECT_EQ(f.search.terminal_belief_share, d.search.terminal_belief_share);
  EXPECT_EQ(f.search.terminal_confirmations, d.search.terminal_confirmations);
  EXPECT_EQ(f.search.settle_views, d.search.settle_views);
  EXPECT_EQ(f.search.max_steps, d.search.max_steps);
  EXPECT_EQ(f.pose.placement, d.pose.placement);
  EXPECT_EQ(f.pose.rewards.action, d.pose.rewards.action);
  EXPECT_EQ(f.pose.rewards.reobserve, d.pose.rewards.reobserve);
  EXPECT_EQ(f.pose.rewards.terminal, d.pose.rewards.terminal);
  EXPECT_EQ(f.pose.rewards.refinement, d.pose.rewards.refinement);
  expectPlannersEqual(f.pose.planner, d.pose.planner, "pose.planner");
  EXPECT_EQ(f.pose.rollout_policy, d.pose.rollout_policy);
  EXPECT_EQ(f.pose.rollout_greedy_probability, d.pose.rollout_greedy_probability);
  EXPECT_EQ(f.pose.terminal_belief_share, d.pose.terminal_belief_share);
  EXPECT_EQ(f.pose.terminal_confirmations, d.pose.terminal_confirmations);
  EXPECT_EQ(f.pose.settle_views, d.pose.settle_views);
  EXPECT_EQ(f.pose.max_steps, d.pose.max_steps);
  const auto& pf = f.perception;
  const auto& pd = d.perception;
  EXPECT_EQ(pf.colours.target_hue_deg, pd.colours.target_hue_deg);
  EXPECT_EQ(pf.colours.target_hue_tolerance_deg, pd.colours.target_hue_tolerance_deg);
  EXPECT_EQ(pf.colours.min_saturation, pd.colours.min_saturation);
  EXPECT_EQ(pf.colours.max_table_value_drop, pd.colours.max_table_value_drop);
  EXPECT_EQ(pf.colours.normalise_illumination, pd.colours.normalise_illumination);
  EXPECT_EQ(pf.colours.min_reference_value, pd.colours.min_reference_value);
  EXPECT_EQ(pf.flying_pixel_max_incidence_deg, pd.flying_pixel_max_incidence_deg);
  EXPECT_EQ(pf.min_point_height_m, pd.min_point_height_m);
  EXPECT_EQ(f.shared.grid_rules.min_cell_share, d.shared.grid_rules.min_cell_share);
  EXPECT_EQ(f.shared.grid_rules.min_pixels_per_cell, d.shared.grid_rules.min_pixels_per_cell);
  EXPECT_EQ(f.shared.grid_rules.min_target_pixels, d.shared.grid_rules.min_target_pixels);
  EXPECT_EQ(pf.min_points_per_quadrant, pd.min_points_per_quadrant);
  EXPECT_EQ(pf.min_points_per_voxel, pd.min_points_per_voxel);
  EXPECT_EQ(pf.edge_margin_m, pd.edge_margin_m);
  EXPECT_EQ(f.shared.visibility.min_face_area_px, d.shared.visibility.min_face_area_px);
  EXPECT_EQ(f.shared.visibility.min_border_px, d.shared.visibility.min_border_px);
  EXPECT_EQ(f.shared.visibility.min_depth_m, d.shared.visibility.min_depth_m);
  EXPECT_EQ(f.shared.visibility.max_depth_m, d.shared.visibility.max_depth_m);
  EXPECT_EQ(f.shared.visibility.stereo_baseline_m, d.shared.visibility.stereo_baseline_m);
  EXPECT_EQ(f.shared.visibility.min_face_width_px, d.shared.visibility.min_face_width_px);
  EXPECT_EQ(pf.icp.max_iterations, pd.icp.max_iterations);
  EXPECT_EQ(pf.icp.max_correspondence_m, pd.icp.max_correspondence_m);
  EXPECT_EQ(pf.icp.downsample_leaf_m, pd.icp.downsample_leaf_m);
  EXPECT_EQ(pf.icp.model_samples_per_edge, pd.icp.model_samples_per_edge);
  EXPECT_EQ(pf.icp.max_correction_m, pd.icp.max_correction_m);
  EXPECT_EQ(pf.icp.max_correction_deg, pd.icp.max_correction_deg);
  EXPECT_EQ(pf.icp.planar, pd.icp.planar);
  EXPECT_EQ(pf.icp.basin_deg, pd.icp.basin_deg);
  EXPECT_EQ(pf.icp.basin_m, pd.icp.basin_m);
  EXPECT_EQ(pf.icp.start_step_deg, pd.icp.start_step_deg);
  // The camera is the reference one: a 5 x 5 cell footprint at 0.20 m.
  EXPECT_NEAR(kf.fx, referenceCamera(f.shared.grid).intrinsics.fx, 1e-3);
}

TEST(ConfigFiles, TheSharedKeysFillTheOneSharedSection) {
  const Configuration c = loadConfigurationString(
      "grid: {width: 30, height: 25, cell_size_m: 0.03}\n"
      "camera: {width_px: 640, height_px: 480, fov_x_deg: 36}\n"
      "error: {cell_flip_probability: 0.05}\n"
      "perception: {grid: {min_cell_share: 0.4}, binary: {min_target_pixels: 20},\n"
      "             voxels: {min_face_area_px: 9, min_points_per_voxel: 5}}\n");
  EXPECT_EQ(c.shared.grid.width, 30);
  EXPECT_EQ(c.shared.grid.height, 25);
  EXPECT_EQ(c.shared.grid.cell_size_m, 0.03);
  EXPECT_EQ(c.shared.camera.intrinsics.width, 640);
  EXPECT_NEAR(c.shared.camera.intrinsics.fx, 320.0 / std::tan(18.0 * M_PI / 180.0), 1e-9);
  EXPECT_EQ(c.shared.error.cell_flip_probability, 0.05);
  EXPECT_EQ(c.shared.grid_rules.min_cell_share, 0.4);
  EXPECT_EQ(c.shared.grid_rules.min_target_pixels, 20);
  EXPECT_EQ(c.shared.visibility.min_face_area_px, 9.0);
  EXPECT_EQ(c.perception.min_points_per_voxel, 5);  // perception's own key beside them
  // A grid without a camera keeps the reference footprint of 5 cells for its cell size.
  const Configuration g = loadConfigurationString("grid: {cell_size_m: 0.03}\n");
  EXPECT_NEAR(g.shared.camera.intrinsics.fx, referenceCamera(g.shared.grid).intrinsics.fx, 1e-9);
  // A camera that cannot serve the pose phase's voxels is refused when the file is read.
  EXPECT_THROW(loadConfigurationString("camera: {height_m: 0.09}\n"), ConfigError);
}

TEST(ConfigFiles, ThePapersPlannerDiffersWhereItSays) {
  const Configuration ours = loadConfigurationFile(kConfig + "/ape.yaml");
  const Configuration paper = loadConfigurationFile(kConfig + "/ape_paper.yaml");
  EXPECT_EQ(paper.search.planner.discount, 0.95);
  EXPECT_EQ(paper.search.planner.exploration_constant, 10.0);
  EXPECT_EQ(paper.search.rewards.exploration, 1.0);
  EXPECT_EQ(paper.search.rewards.frontier, 0.0);  // the paper has no coverage shaping
  EXPECT_EQ(paper.search.rollout_policy, RolloutPolicy::kRandom);
  EXPECT_EQ(paper.pose.rollout_policy, RolloutPolicy::kRandom);
  EXPECT_EQ(paper.pose.planner.discount, 0.95);
  EXPECT_EQ(ours.search.planner.discount, 0.90);
  EXPECT_EQ(ours.search.rollout_policy, RolloutPolicy::kCoverage);
  // The paper has no settle rule: its phases wait for the terminal rule or the budget.
  EXPECT_EQ(paper.search.settle_views, 0);
  EXPECT_EQ(paper.pose.settle_views, 0);
  EXPECT_GT(ours.search.settle_views, 0);
  EXPECT_GT(ours.pose.settle_views, 0);
  // Nor a flying-pixel filter before ICP: its camera is ideal.
  EXPECT_EQ(paper.perception.flying_pixel_max_incidence_deg, 0.0);
  EXPECT_GT(ours.perception.flying_pixel_max_incidence_deg, 0.0);
  // Nor a basin for ICP: its objects lie on the grid.
  EXPECT_EQ(paper.perception.icp.basin_deg, 0.0);
  EXPECT_GT(ours.perception.icp.basin_deg, 0.0);
  // What the paper file does not mention is ours.
  EXPECT_EQ(paper.search.planner.num_simulations, ours.search.planner.num_simulations);
  EXPECT_EQ(paper.pose.planner.reinvigoration_log_ratio,
            ours.pose.planner.reinvigoration_log_ratio);
  EXPECT_EQ(paper.pose.max_steps, ours.pose.max_steps);
}

TEST(ConfigFiles, EveryShippedSceneLoads) {
  const auto lib = ObjectLibrary::loadFile(kConfig + "/objects.yaml");
  const auto files = yamlFiles(kConfig + "/scenes");
  ASSERT_GE(files.size(), 3u);
  for (const auto& f : files) EXPECT_NO_THROW(loadSceneFile(f, lib)) << f;
}

TEST(ConfigFiles, EveryShippedYamlLoads) {
  int configurations = 0;
  for (const auto& f : yamlFiles(kConfig)) {
    if (f.find("objects.yaml") != std::string::npos) {
      EXPECT_NO_THROW(ObjectLibrary::loadFile(f)) << f;
    } else if (f.find("/ape") != std::string::npos) {
      EXPECT_NO_THROW(loadConfigurationFile(f)) << f;
      ++configurations;
    } else {
      // Node parameter files (rosparam) and the sweep: valid YAML maps.
      YAML::Node n;
      EXPECT_NO_THROW(n = YAML::LoadFile(f)) << f;
      EXPECT_TRUE(n.IsMap()) << f;
    }
  }
  EXPECT_GE(configurations, 2);
}

std::string loadError(const std::string& yaml) {
  try {
    loadConfigurationString(yaml, "test.yaml");
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

TEST(ConfigFiles, BadFilesAreRefusedNamingTheField) {
  auto names = [](const std::string& yaml, const std::string& field) {
    const std::string e = loadError(yaml);
    return e.find("test.yaml: " + field) != std::string::npos ? std::string("ok") : e;
  };
  EXPECT_EQ(names("search: {planner: {num_particles: 0}}", "search.planner.num_particles"), "ok");
  EXPECT_EQ(names("pose: {planner: {discount: 1.5}}", "pose.planner.discount"), "ok");
  EXPECT_EQ(names("search: {planner: {num_simulations: many}}", "search.planner.num_simulations"),
            "ok");
  EXPECT_EQ(names("search: {planner: {nsim: 3}}", "search.planner.nsim"), "ok");
  EXPECT_EQ(names("search: {observation: sonar}", "search.observation"), "ok");
  EXPECT_EQ(names("pose: {placement: sideways}", "pose.placement"), "ok");
  EXPECT_EQ(names("pose: {rollout_policy: coverage}", "pose.rollout_policy"), "ok");
  EXPECT_EQ(names("error: {cell_flip_probability: 0.7}", "error.cell_flip_probability"), "ok");
  EXPECT_EQ(names("grid: {width: 40, height: 40}", "grid"), "ok");
  EXPECT_EQ(names("perception: {grid: {min_cell_share: 1.5}}", "perception.grid.min_cell_share"),
            "ok");
  EXPECT_EQ(names("perception: {grid: {min_cell_sahre: 0.3}}", "perception.grid.min_cell_sahre"),
            "ok");
  EXPECT_EQ(
      names("perception: {icp: {max_correspondence_m: 0}}", "perception.icp.max_correspondence_m"),
      "ok");
  EXPECT_EQ(names("planner: {discount: 0.9}", "planner"), "ok");  // the old layout
  EXPECT_NE(loadError("search: {planner: [1, 2").find("invalid YAML"), std::string::npos);
  EXPECT_NE(loadError("").find("empty"), std::string::npos);
  EXPECT_THROW(loadConfigurationFile(kConfig + "/no_such_file.yaml"), std::runtime_error);
}

TEST(ConfigFiles, OverridesApplyToBothPhasesAndSayWhatTheyChanged) {
  Configuration c;
  ConfigOverrides o;
  o.num_simulations = 50;
  o.num_particles = 100;
  o.pose_max_steps = 20;
  o.observation = "binary";
  o.applyTo(&c);
  EXPECT_EQ(c.search.planner.num_simulations, 50);
  EXPECT_EQ(c.pose.planner.num_simulations, 50);
  EXPECT_EQ(c.pose.planner.num_particles, 100);
  EXPECT_EQ(c.pose.max_steps, 20);
  EXPECT_EQ(c.search.max_steps, 100);
  EXPECT_EQ(c.search.observation, ObservationKind::kBinary);
  EXPECT_EQ(o.describe(), "n_sim=50 particles=100 pose_max_steps=20 observation=binary");
  EXPECT_EQ(ConfigOverrides{}.describe(), "");
  ConfigOverrides bad;
  bad.num_simulations = 0;
  try {
    bad.applyTo(&c, "~");
    FAIL() << "n_sim 0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("~n_sim"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ape
