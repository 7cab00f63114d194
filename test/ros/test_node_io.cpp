// rostest of each estimator node alone (test/ros/search_node_io.test, pose_node_io.test):
// this test stands in for the simulator with a fake sim/move service, a static TF
// table -> camera_optical_frame over a cell, camera_info and synthetic images or clouds of an
// empty table. search_node: bad encodings and a frame without TF are survived (no move, no
// crash), a good image is answered with a sim/move call, and the image of the new view with
// the next. pose_estimation_node: a malformed BeliefArray is rejected, a valid one plus a
// synthetic cloud is answered with a sim/move call.
#include <atomic>
#include <cmath>
#include <mutex>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include "active_pose_estimation/BeliefArray.h"
#include "active_pose_estimation/Move.h"
#include "active_pose_estimation/core/grid_moves.h"
#include "active_pose_estimation/nodes/belief_conversions.h"
#include "active_pose_estimation/nodes/conversions.h"

namespace {

using active_pose_estimation::Move;

const ape::GridSpec kGrid;  // 20 x 20 x 5, 0.02 m
const ape::CameraSpec kCamera = ape::referenceCamera(kGrid);

/// The fake simulator: a move service that answers success and keeps the camera's cell, and
/// the TF of the camera over it.
class FakeSim {
 public:
  explicit FakeSim(ros::NodeHandle& nh) {
    srv_ = nh.advertiseService("sim/move", &FakeSim::onMove, this);
    publishTf();
  }
  int calls() const { return calls_; }
  ape::Cell2 cell() {
    std::lock_guard<std::mutex> lock(mutex_);
    return cell_;
  }
  bool waitForCalls(int n, double timeout_s) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
    while (ros::ok() && ros::WallTime::now() < end && calls_ < n) ros::WallDuration(0.01).sleep();
    return calls_ >= n;
  }
  std_msgs::Header header() {
    std_msgs::Header h;
    h.frame_id = "camera_optical_frame";
    h.stamp = ros::Time::now();
    return h;
  }

 private:
  bool onMove(Move::Request& req, Move::Response& res) {
    std::lock_guard<std::mutex> lock(mutex_);
    const ape::Cell2 next = ape::moveCell(cell_, req.direction);
    res.success = req.direction < 4 && kGrid.contains(next);
    if (res.success) cell_ = next;
    else res.message = "off the grid";
    res.cell_x = cell_.x;
    res.cell_y = cell_.y;
    publishTfLocked();
    ++calls_;
    return true;
  }
  void publishTf() {
    std::lock_guard<std::mutex> lock(mutex_);
    publishTfLocked();
  }
  void publishTfLocked() {
    tf_.sendTransform(ape_nodes::toTransform(
        ape::cameraPoseOverCell(kGrid, cell_, kCamera.height_m), "table",
        "camera_optical_frame", ros::Time(0)));
  }

  std::mutex mutex_;
  ape::Cell2 cell_{0, 0};
  std::atomic<int> calls_{0};
  ros::ServiceServer srv_;
  tf2_ros::StaticTransformBroadcaster tf_;
};

/// An image of the empty table (light grey), `encoding` rgb8 / bgr8 / mono8.
sensor_msgs::Image tableImage(const std_msgs::Header& header, const std::string& encoding) {
  sensor_msgs::Image img;
  img.header = header;
  img.width = kCamera.intrinsics.width;
  img.height = kCamera.intrinsics.height;
  img.encoding = encoding;
  const int channels = encoding == "mono8" ? 1 : 3;
  img.step = img.width * channels;
  img.data.assign(img.step * img.height, 225);
  return img;
}

/// The organised cloud of the empty table seen from 0.20 m (x y z rgb, optical frame).
sensor_msgs::PointCloud2 tableCloud(const std_msgs::Header& header) {
  ape::sim::RgbdFrame frame;
  frame.K = kCamera.intrinsics;
  const int w = frame.K.width, h = frame.K.height;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const float z = static_cast<float>(kCamera.height_m);
      frame.points.emplace_back(static_cast<float>((u + 0.5 - frame.K.cx) / frame.K.fx) * z,
                                static_cast<float>((v + 0.5 - frame.K.cy) / frame.K.fy) * z, z);
      frame.point_rgb.push_back(0x00E1E1E1u);
      frame.depth.push_back(z);
    }
  frame.rgb.assign(static_cast<size_t>(w) * h * 3, 225);
  return ape_nodes::toPointCloud(frame, header);
}

bool waitForSubscriber(const ros::Publisher& pub, double timeout_s) {
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (ros::ok() && ros::WallTime::now() < end && pub.getNumSubscribers() == 0)
    ros::WallDuration(0.01).sleep();
  return pub.getNumSubscribers() > 0;
}

bool nodeAlive(const std::string& name) {
  std::vector<std::string> nodes;
  ros::master::getNodes(nodes);
  for (const auto& n : nodes)
    if (n == name) return true;
  return false;
}

TEST(SearchNodeIo, SurvivesBadInputAndAnswersImagesWithMoves) {
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  FakeSim sim(nh);
  auto info_pub = nh.advertise<sensor_msgs::CameraInfo>("camera/rgb/camera_info", 1, true);
  auto image_pub = nh.advertise<sensor_msgs::Image>("camera/rgb/image_raw", 5);
  info_pub.publish(ape_nodes::toCameraInfo(kCamera.intrinsics, sim.header()));
  ASSERT_TRUE(waitForSubscriber(image_pub, 20.0)) << "search_node did not subscribe";
  ros::WallDuration(0.5).sleep();  // camera_info in

  // Wrong encoding and a frame without TF: skipped, no move, no crash.
  for (int i = 0; i < 5; ++i) {
    image_pub.publish(tableImage(sim.header(), "mono8"));
    auto bad = tableImage(sim.header(), "rgb8");
    bad.header.frame_id = "no_such_frame";
    image_pub.publish(bad);
    ros::WallDuration(0.1).sleep();
  }
  ros::WallDuration(1.0).sleep();  // > the node's TF timeout
  EXPECT_EQ(sim.calls(), 0);
  EXPECT_TRUE(nodeAlive("/search_node"));

  // A good image: a move. bgr8 as well as rgb8 is accepted.
  image_pub.publish(tableImage(sim.header(), "bgr8"));
  ASSERT_TRUE(sim.waitForCalls(1, 5.0)) << "no sim/move call after a valid image";
  const ape::Cell2 after_first = sim.cell();
  EXPECT_NE(after_first, (ape::Cell2{0, 0}));
  // An image of the new view: the next move.
  ros::WallDuration(0.05).sleep();
  image_pub.publish(tableImage(sim.header(), "rgb8"));
  EXPECT_TRUE(sim.waitForCalls(2, 5.0)) << "no sim/move call after the second view";
}

active_pose_estimation::BeliefArray sampleBelief() {
  ape::BeliefHandOff h;
  h.object = "L";
  h.grid = kGrid;
  h.map = ape::Grid2D(kGrid.width, kGrid.height);  // all candidate
  h.agent = {0, 0};
  for (int a = 0; a < 4; ++a)
    for (int o = 0; o < 4; ++o) {
      ape::HandOffParticle p;
      p.weight = 1.0 / 16;
      p.pose.object = "L";
      p.pose.orientation = o;
      p.pose.anchor = {1 + 4 * a, 1 + 3 * a};
      h.particles.push_back(p);
    }
  std_msgs::Header header;
  header.frame_id = "table";
  header.stamp = ros::Time::now();
  return ape_nodes::toBeliefArray(h, header);
}

TEST(PoseNodeIo, RejectsMalformedBeliefAndAnswersCloudsWithMoves) {
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  FakeSim sim(nh);
  auto belief_pub = nh.advertise<active_pose_estimation::BeliefArray>("search/belief", 2, true);
  auto info_pub = nh.advertise<sensor_msgs::CameraInfo>("camera/rgb/camera_info", 1, true);
  auto cloud_pub = nh.advertise<sensor_msgs::PointCloud2>("camera/depth/points", 5);
  info_pub.publish(ape_nodes::toCameraInfo(kCamera.intrinsics, sim.header()));
  ASSERT_TRUE(waitForSubscriber(belief_pub, 20.0)) << "pose_estimation_node did not subscribe";
  ASSERT_TRUE(waitForSubscriber(cloud_pub, 5.0));

  auto bad = sampleBelief();
  bad.particles[3].orientation = 9;
  belief_pub.publish(bad);
  ros::WallDuration(0.5).sleep();
  for (int i = 0; i < 3; ++i) {  // no belief yet: clouds are ignored
    cloud_pub.publish(tableCloud(sim.header()));
    ros::WallDuration(0.1).sleep();
  }
  EXPECT_EQ(sim.calls(), 0);
  EXPECT_TRUE(nodeAlive("/pose_estimation_node"));

  belief_pub.publish(sampleBelief());
  ros::WallDuration(0.5).sleep();
  cloud_pub.publish(tableCloud(sim.header()));
  ASSERT_TRUE(sim.waitForCalls(1, 5.0)) << "no sim/move call after belief + cloud";
  ros::WallDuration(0.05).sleep();
  cloud_pub.publish(tableCloud(sim.header()));
  EXPECT_TRUE(sim.waitForCalls(2, 5.0)) << "no sim/move call after the second cloud";
  EXPECT_TRUE(nodeAlive("/pose_estimation_node"));
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_node_io");
  return RUN_ALL_TESTS();
}
