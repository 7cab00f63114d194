// rostest of the whole pipeline (test/ros/pipeline_*.test): sim_node + robot_state_publisher +
// search_node + pose_estimation_node on one scene. Waits for pose/estimate and checks that
// the estimated cells equal sim/ground_truth's voxels and the pose is within tolerance
// (~translation_tolerance_m, ~rotation_tolerance_rad, ~timeout_s are the .test's params).
#include <mutex>
#include <string>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include "active_pose_estimation/nodes/estimate_check.h"
#include "active_pose_estimation/nodes/node_params.h"

namespace {

using active_pose_estimation::GroundTruth;

double param(const std::string& name, double fallback) {
  double v = fallback;
  ros::NodeHandle("~").param(name, v, fallback);
  return v;
}

/// The number after `key=` in a status line, or -1.
double field(const std::string& line, const std::string& key) {
  const auto p = line.find(key + "=");
  return p == std::string::npos ? -1.0 : std::stod(line.substr(p + key.size() + 1));
}

TEST(Pipeline, EstimateMatchesGroundTruth) {
  ros::NodeHandle nh;
  std::mutex mutex;
  geometry_msgs::PoseStamped::ConstPtr estimate;
  GroundTruth::ConstPtr cells, truth;
  std::string search_done, pose_done;
  auto keep = [&](auto* slot) {
    return [&, slot](const auto& m) {
      std::lock_guard<std::mutex> lock(mutex);
      *slot = m;
    };
  };
  auto s1 = nh.subscribe<geometry_msgs::PoseStamped>("pose/estimate", 1, keep(&estimate));
  auto s2 = nh.subscribe<GroundTruth>("pose/estimate_cells", 1, keep(&cells));
  auto s3 = nh.subscribe<GroundTruth>("sim/ground_truth", 1, keep(&truth));
  auto s4 = nh.subscribe<std_msgs::String>("search_node/status", 50,
                                           [&](const std_msgs::String::ConstPtr& m) {
                                             std::lock_guard<std::mutex> lock(mutex);
                                             if (m->data.rfind("phase=search_done", 0) == 0)
                                               search_done = m->data;
                                           });
  auto s5 = nh.subscribe<std_msgs::String>("pose_estimation_node/status", 50,
                                           [&](const std_msgs::String::ConstPtr& m) {
                                             std::lock_guard<std::mutex> lock(mutex);
                                             if (m->data.rfind("phase=pose_done", 0) == 0)
                                               pose_done = m->data;
                                           });
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const ros::WallTime start = ros::WallTime::now();
  const ros::WallTime end = start + ros::WallDuration(param("timeout_s", 100.0));
  bool all = false;
  while (ros::ok() && ros::WallTime::now() < end && !all) {
    ros::WallDuration(0.05).sleep();
    std::lock_guard<std::mutex> lock(mutex);
    all = estimate && cells && truth;
  }
  ros::WallDuration(0.3).sleep();  // the final status lines
  ASSERT_TRUE(all) << "no pose/estimate (or ground truth) within the time limit";
  std::lock_guard<std::mutex> lock(mutex);
  const auto library = ape::ObjectLibrary::loadFile(ape_nodes::packageDirectory() +
                                                    "/config/objects.yaml");
  const auto check =
      ape_nodes::checkEstimate(*cells, *estimate, *truth, library, param("cell_size_m", 0.02));
  std::printf("%s\nsearch: %s\npose: %s\nwall time to the estimate %.2f s\n", check.text.c_str(),
              search_done.c_str(), pose_done.c_str(), (ros::WallTime::now() - start).toSec());
  EXPECT_EQ(estimate->header.frame_id, "table");
  EXPECT_TRUE(check.cells_equal) << check.text;
  EXPECT_LE(check.translation_m, param("translation_tolerance_m", 0.005)) << check.text;
  EXPECT_LE(check.rotation_rad, param("rotation_tolerance_rad", 0.05)) << check.text;
  // Reported in the test's XML, not asserted: speed is measured (ape_bench, the experiment
  // tool), and a loaded CI machine must not fail a correct pipeline.
  const double latency = field(search_done, "latency_median_ms");
  if (latency >= 0)
    testing::Test::RecordProperty("search_latency_median_us", static_cast<int>(latency * 1e3));
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_pipeline");
  return RUN_ALL_TESTS();
}
