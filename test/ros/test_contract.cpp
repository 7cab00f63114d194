// rostest of the integration contract (README "Using it on a robot"): search_node,
// pose_estimation_node and find_object_node against a stand-in robot that offers only what
// the contract lists, and differs from the simulator wherever the contract lets it:
//
//   - its own renderer (ape::sim::RgbdCamera on the scene's boxes), no sim_node, no Panda, no
//     robot_state_publisher, no sim/ground_truth, no sim/reset;
//   - another camera (~width_px x ~height_px, ~fov_x_deg, ~height_m above the table), mounted
//     at an angle (~tilt_deg, ~yaw_deg) that the configuration does not know of;
//   - another table frame (~table_frame) and a TF chain of its own: table -> arm_base
//     (static) -> cam_link (moving, stamped with every frame) -> cam_optical (static);
//   - another Move service name (~move_service) that answers only when the camera has come to
//     rest over the new cell and a frame of it is out, and that keeps streaming frames of the
//     old cell while the camera is still moving (stamped after the call);
//   - letters that are not shipped (~objects, tall ones with overhangs) and a start cell that
//     is not (0, 0).
//
// The test sends ~goals find_object goals in a row (each starts where the last one left the
// camera) and checks every result against the scene's truth, which only this process knows.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>
#include <thread>

#include <actionlib/client/simple_action_client.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include "active_pose_estimation/FindObjectAction.h"
#include "active_pose_estimation/Move.h"
#include "active_pose_estimation/core/camera.h"
#include "active_pose_estimation/core/grid_moves.h"
#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/core/scene.h"
#include "active_pose_estimation/nodes/conversions.h"
#include "active_pose_estimation/nodes/estimate_check.h"
#include "active_pose_estimation/pomcp/episode.h"
#include "test_params.h"
#include "active_pose_estimation/sim/rgbd_camera.h"
#include "active_pose_estimation/sim/scene_world.h"
#include "active_pose_estimation/sim/world.h"

namespace {

using Client = actionlib::SimpleActionClient<active_pose_estimation::FindObjectAction>;

using ape_test::param;

Eigen::Isometry3d translation(double x, double y, double z) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

/// The robot side of the contract, rendered from a scene.
class StandInRobot {
 public:
  StandInRobot(const ape::Scene& scene, const ape::ObjectLibrary& library)
      : scene_(scene),
        world_(ape::sim::worldFromScene(scene, library)),
        camera_(ape::Intrinsics::fromFieldOfView(param("width_px", 96), param("height_px", 72),
                                                 param("fov_x_deg", 36.0) * M_PI / 180.0)),
        mount_(mount()),
        table_frame_(param<std::string>("table_frame", "work_table")),
        cell_(scene.agent_start) {
    camera_.reseed(param("camera_seed", 5));
    mount_.intrinsics = camera_.intrinsics();
    cells_ = ape::cameraCells(scene.grid, mount_);  // beyond the table where it is tilted
    // The optical frame over the cell's centre at the same tilt and yaw everywhere, as the
    // contract wants it, reached through frames of the robot's own: a base off the table's corner, a camera link
    // whose x axis looks down.
    table_T_base_ = translation(-0.35, 0.12, -0.02);
    link_T_optical_.setIdentity();
    link_T_optical_.linear() << 0, 1, 0,  //
        0, 0, 1,                          //
        1, 0, 0;
    static_tf_.sendTransform(
        {ape_nodes::toTransform(table_T_base_, table_frame_, "arm_base", ros::Time::now()),
         ape_nodes::toTransform(link_T_optical_, "cam_link", "cam_optical", ros::Time::now())});
    image_pub_ = nh_.advertise<sensor_msgs::Image>("camera/rgb/image_raw", 2);
    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("camera/rgb/camera_info", 2);
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("camera/depth/points", 2);
    move_srv_ = nh_.advertiseService(param<std::string>("move_service", "arm/move_camera"),
                                     &StandInRobot::onMove, this);
    streaming_ = true;
    thread_ = std::thread([this] { stream(); });
  }
  ~StandInRobot() {
    streaming_ = false;
    if (thread_.joinable()) thread_.join();
  }
  ape::Cell2 cell() {
    std::lock_guard<std::mutex> lock(mutex_);
    return cell_;
  }
  int moves() const { return moves_; }

 private:
  static ape::CameraSpec mount() {
    ape::CameraSpec m;
    m.height_m = param("height_m", 0.25);
    m.tilt_deg = param("tilt_deg", 0.0);
    m.yaw_deg = param("yaw_deg", 0.0);
    return m;
  }
  Eigen::Isometry3d opticalPose(ape::Cell2 c) const {
    return ape::cameraPoseOverCell(scene_.grid, c, mount_);
  }

  /// Frames at ~rate_hz: TF of the moving link at the frame's stamp, then image, camera_info
  /// and cloud with that stamp.
  void stream() {
    const double period_s = 1.0 / param("rate_hz", 15.0);
    while (streaming_ && ros::ok()) {
      ape::Cell2 c;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        c = shown_;
      }
      const Eigen::Isometry3d table_T_optical = opticalPose(c);
      const ape::sim::RgbdFrame frame = camera_.render(world_, table_T_optical);
      std_msgs::Header h;
      h.stamp = ros::Time::now();
      h.frame_id = "cam_optical";
      const Eigen::Isometry3d base_T_link =
          table_T_base_.inverse() * table_T_optical * link_T_optical_.inverse();
      tf_.sendTransform(ape_nodes::toTransform(base_T_link, "arm_base", "cam_link", h.stamp));
      image_pub_.publish(ape_nodes::toRgbImage(frame, h));
      info_pub_.publish(ape_nodes::toCameraInfo(frame.K, h));
      cloud_pub_.publish(ape_nodes::toPointCloud(frame, h));
      {
        std::lock_guard<std::mutex> lock(mutex_);
        ++frames_;
      }
      frame_cv_.notify_all();
      std::this_thread::sleep_for(std::chrono::duration<double>(period_s));
    }
  }

  /// Moves one cell: the camera is "in motion" for ~settle_s (frames keep showing the old
  /// cell), then rests over the new one; the answer follows the first frame of it.
  bool onMove(active_pose_estimation::Move::Request& req,
              active_pose_estimation::Move::Response& res) {
    std::unique_lock<std::mutex> lock(mutex_);
    res.cell_x = cell_.x;
    res.cell_y = cell_.y;
    if (req.direction > 3) {
      res.message = "bad direction";
      return true;
    }
    const ape::Cell2 next = ape::moveCell(cell_, req.direction);
    if (!cells_.contains(next)) {
      res.message = "off the cells the camera may be over";
      return true;
    }
    lock.unlock();
    std::this_thread::sleep_for(std::chrono::duration<double>(param("settle_s", 0.05)));
    lock.lock();
    cell_ = next;
    shown_ = next;
    // The answer waits for the frame of the new cell (the event), not for a fixed time: a
    // loaded machine may take long to render it, and an answer before it would break the
    // contract this stand-in is to keep. 30 s is a generous bound for one frame.
    const int seen = frames_;
    if (!frame_cv_.wait_for(lock, std::chrono::seconds(30), [&] { return frames_ > seen; }))
      ADD_FAILURE() << "the stand-in streamed no frame of cell (" << next.x << ", " << next.y
                    << ") within 30 s of the move";
    ++moves_;
    res.success = true;
    res.cell_x = cell_.x;
    res.cell_y = cell_.y;
    return true;
  }

  ros::NodeHandle nh_;
  ape::Scene scene_;
  ape::sim::World world_;
  ape::sim::RgbdCamera camera_;
  ape::CameraSpec mount_;  // where the camera is over its cell, and camera_'s intrinsics
  ape::CameraCells cells_;
  std::string table_frame_;
  Eigen::Isometry3d table_T_base_, link_T_optical_;
  tf2_ros::TransformBroadcaster tf_;
  tf2_ros::StaticTransformBroadcaster static_tf_;
  ros::Publisher image_pub_, info_pub_, cloud_pub_;
  ros::ServiceServer move_srv_;
  std::mutex mutex_;
  std::condition_variable frame_cv_;
  ape::Cell2 cell_;           ///< where the arm is (or is going)
  ape::Cell2 shown_ = cell_;  ///< where the frames are taken
  int frames_ = 0;
  std::atomic<int> moves_{0};
  std::atomic<bool> streaming_{false};
  std::thread thread_;
};

TEST(Contract, EstimatorsMeetAStandInThatOffersOnlyTheContract) {
  ros::AsyncSpinner spinner(3);
  spinner.start();
  const ape::ObjectLibrary library = ape::ObjectLibrary::loadFile(param<std::string>("objects", ""));
  const ape::Scene scene = ape::loadSceneFile(param<std::string>("scene", ""), library);
  ASSERT_NE(scene.agent_start, (ape::Cell2{0, 0})) << "the contract scene should start elsewhere";
  StandInRobot robot(scene, library);
  std_msgs::Header truth_header;
  truth_header.frame_id = param<std::string>("table_frame", "work_table");
  const auto truth = ape_nodes::toGroundTruth(scene, library, truth_header);

  ros::NodeHandle nh;
  Client client(nh, "find_object", true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(30.0))) << "no find_object server";
  const int goals = param("goals", 2);
  for (int k = 0; k < goals; ++k) {
    const ape::Cell2 start = robot.cell();
    const int moves_before = robot.moves();
    active_pose_estimation::FindObjectGoal goal;
    goal.object = scene.target.object;
    goal.seed = 300 + k;
    client.sendGoal(goal);
    ASSERT_TRUE(client.waitForResult(ros::Duration(param("timeout_s", 90.0)))) << "no result";
    const auto r = client.getResult();
    std::printf("goal %d from (%d, %d): %s: %s (search %d steps %s, pose %d steps %s, "
                "confidence %.3f, %d moves)\n",
                k, start.x, start.y, client.getState().toString().c_str(), r->message.c_str(),
                r->search_steps, r->search_stop.c_str(), r->pose_steps, r->pose_stop.c_str(),
                r->confidence, robot.moves() - moves_before);
    ASSERT_EQ(client.getState(), actionlib::SimpleClientGoalState::SUCCEEDED) << r->message;
    EXPECT_TRUE(r->success);
    EXPECT_TRUE(ape::pomcp::concluded(r->search_stop)) << r->search_stop;
    EXPECT_TRUE(ape::pomcp::concluded(r->pose_stop)) << r->pose_stop;
    EXPECT_GT(robot.moves(), moves_before) << "the estimators never moved the stand-in";
    EXPECT_EQ(r->pose.header.frame_id, truth_header.frame_id);
    const auto check =
        ape_nodes::checkEstimate(r->cells, r->pose, truth, library, scene.grid.cell_size_m);
    std::printf("  %s\n", check.text.c_str());
    EXPECT_TRUE(ape_nodes::endToEndSucceeded(*r, check, ape::SuccessRule{})) << check.text;
  }
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_contract");
  return RUN_ALL_TESTS();
}
