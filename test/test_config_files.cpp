// Every shipped YAML loads; bad option files are refused naming the field.
#include <gtest/gtest.h>

#include <dirent.h>

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/search/search_options.h"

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

TEST(ConfigFiles, ObjectsLoadWithTheSevenLetters) {
  const auto lib = ObjectLibrary::loadFile(kConfig + "/objects.yaml");
  EXPECT_EQ(lib.names(), (std::vector<std::string>{"I", "O", "L", "T", "U", "Z", "H"}));
  EXPECT_EQ(lib.get("H").numCubes(), 7);
}

TEST(ConfigFiles, SearchOptionsMatchTheReferenceScenario) {
  const SearchOptions o = loadSearchOptionsFile(kConfig + "/search.yaml");
  EXPECT_EQ(o.grid.width, 20);
  EXPECT_EQ(o.grid.levels, 5);
  EXPECT_EQ(o.planner.num_simulations, 200);
  EXPECT_EQ(o.planner.num_particles, 200);
  EXPECT_DOUBLE_EQ(o.planner.discount, 0.90);
  const SearchOptions paper = loadSearchOptionsFile(kConfig + "/search_paper.yaml");
  EXPECT_DOUBLE_EQ(paper.planner.discount, 0.95);
  EXPECT_EQ(paper.rollout_policy, RolloutPolicy::kRandom);
  EXPECT_EQ(o.planner.max_depth, 30);
  EXPECT_DOUBLE_EQ(o.planner.exploration_constant, 20.0);
  EXPECT_DOUBLE_EQ(paper.planner.exploration_constant, 10.0);  // SPEC §1
  EXPECT_NEAR(o.camera.intrinsics.fx, 128.0, 1e-3);
  EXPECT_DOUBLE_EQ(o.rewards.discovery, 5.0);
  EXPECT_DOUBLE_EQ(o.rewards.exploration, 2.0);
  EXPECT_DOUBLE_EQ(paper.rewards.exploration, 1.0);  // SPEC §1
  EXPECT_DOUBLE_EQ(o.rewards.frontier, 4.0);
  EXPECT_DOUBLE_EQ(paper.rewards.frontier, 0.0);  // the paper has no coverage shaping
  EXPECT_EQ(o.rollout_policy, RolloutPolicy::kCoverage);
  EXPECT_EQ(o.max_steps, 100);
  // The compiled-in defaults (what a tool uses without --config) are the shipped file's.
  const SearchOptions d;
  EXPECT_DOUBLE_EQ(d.planner.discount, o.planner.discount);
  EXPECT_DOUBLE_EQ(d.planner.exploration_constant, o.planner.exploration_constant);
  EXPECT_DOUBLE_EQ(d.planner.reinvigoration_fraction, o.planner.reinvigoration_fraction);
  EXPECT_DOUBLE_EQ(d.rewards.exploration, o.rewards.exploration);
  EXPECT_DOUBLE_EQ(d.rewards.frontier, o.rewards.frontier);
  EXPECT_EQ(d.rollout_policy, o.rollout_policy);
  EXPECT_EQ(d.terminal_confirmations, o.terminal_confirmations);
  EXPECT_DOUBLE_EQ(d.terminal_belief_share, o.terminal_belief_share);
}

TEST(ConfigFiles, EveryShippedSceneLoads) {
  const auto lib = ObjectLibrary::loadFile(kConfig + "/objects.yaml");
  const auto files = yamlFiles(kConfig + "/scenes");
  ASSERT_GE(files.size(), 3u);
  for (const auto& f : files) EXPECT_NO_THROW(loadSceneFile(f, lib)) << f;
}

TEST(ConfigFiles, EveryShippedYamlParses) {
  for (const auto& f : yamlFiles(kConfig)) {
    if (f.find("objects.yaml") != std::string::npos) {
      EXPECT_NO_THROW(ObjectLibrary::loadFile(f)) << f;
    } else if (f.find("/search") != std::string::npos && f.find("_node.yaml") == std::string::npos) {
      EXPECT_NO_THROW(loadSearchOptionsFile(f)) << f;
    } else {
      // Node parameter files (rosparam): valid YAML maps.
      YAML::Node n;
      EXPECT_NO_THROW(n = YAML::LoadFile(f)) << f;
      EXPECT_TRUE(n.IsMap()) << f;
    }
  }
}

TEST(ConfigFiles, BadOptionsAreRefusedNamingTheField) {
  auto err = [](const std::string& y) {
    try {
      loadSearchOptionsString(y);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err("planner: {num_particles: 0}").find("num_particles"), std::string::npos);
  EXPECT_NE(err("planner: {discount: 1.5}").find("discount"), std::string::npos);
  EXPECT_NE(err("planner: {num_simulations: many}").find("planner.num_simulations"), std::string::npos);
  EXPECT_NE(err("planner: {nsim: 3}").find("planner.nsim"), std::string::npos);
  EXPECT_NE(err("observation: {kind: sonar}").find("observation.kind"), std::string::npos);
  EXPECT_NE(err("error: {cell_flip_probability: 0.7}").find("cell_flip_probability"), std::string::npos);
  EXPECT_NE(err("grid: {width: 40, height: 40}").find("grid"), std::string::npos);
  EXPECT_NE(err("planner: [1, 2").find("invalid YAML"), std::string::npos);
  EXPECT_NO_THROW(loadSearchOptionsFile(kConfig + "/search.yaml"));
  EXPECT_THROW(loadSearchOptionsFile(kConfig + "/no_such_file.yaml"), std::runtime_error);
}

}  // namespace
}  // namespace ape
