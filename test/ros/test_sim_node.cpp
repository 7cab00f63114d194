// rostest of sim_node (test/ros/sim_node.test): after sim/move the image, cloud and TF of the
// new view arrive, with the camera (TF table -> camera_optical_frame at the image stamp, via
// robot_state_publisher) over the new cell's centre at 0.20 m; refused moves change nothing;
// sim/reset loads scenes and refuses bad ones with a message (keeping the old scene), puts the
// camera over the scene's start cell, draws random scenes from its seed; image format and depth;
// a private parameter it does not know stops it, named (a second sim_node this test starts).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <iterator>
#include <mutex>
#include <string>
#include <vector>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <tf2_eigen/tf2_eigen.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include "active_pose_estimation/GroundTruth.h"
#include "active_pose_estimation/Move.h"
#include "active_pose_estimation/Reset.h"
#include "../temp_dir.h"

extern char** environ;

namespace {

using active_pose_estimation::GroundTruth;
using active_pose_estimation::Move;
using active_pose_estimation::Reset;

constexpr double kCell = 0.02;
constexpr double kHeight = 0.20;

/// Keeps the latest message of a topic; callbacks run on the fixture's AsyncSpinner.
template <typename M>
class Latest {
 public:
  Latest(ros::NodeHandle& nh, const std::string& topic) {
    sub_ = nh.subscribe<M>(topic, 5, [this](const boost::shared_ptr<const M>& m) {
      std::lock_guard<std::mutex> lock(mutex_);
      msgs_.push_back(m);
      if (msgs_.size() > 20) msgs_.erase(msgs_.begin());
    });
  }
  /// The first message received with a stamp >= `since` (or, when `pred` is given, the first
  /// one for which it holds); nullptr after `timeout_s`.
  boost::shared_ptr<const M> waitFor(
      const std::function<bool(const M&)>& pred, double timeout_s) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
    while (ros::ok() && ros::WallTime::now() < end) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (const auto& m : msgs_)
          if (pred(*m)) return m;
      }
      ros::WallDuration(0.005).sleep();
    }
    return nullptr;
  }
  boost::shared_ptr<const M> latest() {
    std::lock_guard<std::mutex> lock(mutex_);
    return msgs_.empty() ? nullptr : msgs_.back();
  }
  boost::shared_ptr<const M> since(const ros::Time& t, double timeout_s) {
    return waitFor([t](const M& m) { return m.header.stamp >= t; }, timeout_s);
  }

 private:
  ros::Subscriber sub_;
  std::mutex mutex_;
  std::vector<boost::shared_ptr<const M>> msgs_;
};

class SimNodeTest : public ::testing::Test {
 protected:
  SimNodeTest()
      : pnh_("~"), spinner_(2), tf_listener_(tf_buffer_), rgb_(nh_, "camera/rgb/image_raw"),
        depth_(nh_, "camera/depth/image_raw"), cloud_(nh_, "camera/depth/points"),
        truth_(nh_, "sim/ground_truth") {
    pnh_.param("pose_tolerance_m", pose_tolerance_m_, 0.001);
    pnh_.param("depth_tolerance_m", depth_tolerance_m_, 0.004);
    pnh_.param("timeout_s", timeout_s_, 5.0);
    pnh_.param("timing_moves", timing_moves_, 20);
    spinner_.start();
    move_ = nh_.serviceClient<Move>("sim/move");
    reset_ = nh_.serviceClient<Reset>("sim/reset");
  }

  // Stop the spinner's threads before the subscribers' buffers are destroyed: a callback
  // still running on a destroyed Latest<> aborted the test under load.
  ~SimNodeTest() override { spinner_.stop(); }

  void SetUp() override {
    ASSERT_TRUE(move_.waitForExistence(ros::Duration(20.0))) << "sim/move not advertised";
    ASSERT_TRUE(reset_.waitForExistence(ros::Duration(5.0)));
    // Every test starts from flat_l with the camera over cell (0, 0).
    Reset r;
    r.request.scene = "flat_l";
    ASSERT_TRUE(reset_.call(r));
    ASSERT_TRUE(r.response.success) << r.response.message;
  }

  Move::Response move(uint8_t direction) {
    Move m;
    m.request.direction = direction;
    EXPECT_TRUE(move_.call(m)) << "sim/move call failed";
    return m.response;
  }

  /// Moves, then checks the new view: image and cloud stamped after the move, and the
  /// camera pose through TF at the image stamp over the centre of (i, j).
  void expectView(int i, int j, const ros::Time& after) {
    const auto image = rgb_.since(after, timeout_s_);
    ASSERT_TRUE(image) << "no image after the move";
    const auto cloud = cloud_.since(after, timeout_s_);
    ASSERT_TRUE(cloud) << "no cloud after the move";
    EXPECT_EQ(image->header.frame_id, "camera_optical_frame");
    EXPECT_EQ(cloud->header.frame_id, "camera_optical_frame");
    geometry_msgs::TransformStamped t;
    try {
      t = tf_buffer_.lookupTransform("table", "camera_optical_frame", image->header.stamp,
                                     ros::Duration(timeout_s_));
    } catch (const tf2::TransformException& e) {
      FAIL() << "TF table -> camera_optical_frame at the image stamp: " << e.what();
    }
    const Eigen::Isometry3d T = tf2::transformToEigen(t);
    const Eigen::Vector3d expected((i + 0.5) * kCell, (j + 0.5) * kCell, kHeight);
    EXPECT_LT((T.translation() - expected).norm(), pose_tolerance_m_)
        << "camera at " << T.translation().transpose() << ", expected " << expected.transpose();
    // Looking straight down: optical z = table -z.
    EXPECT_GT((T.linear() * Eigen::Vector3d::UnitZ()).dot(-Eigen::Vector3d::UnitZ()), 0.9999);
  }

  ros::NodeHandle nh_, pnh_;
  ros::AsyncSpinner spinner_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  Latest<sensor_msgs::Image> rgb_, depth_;
  Latest<sensor_msgs::PointCloud2> cloud_;
  Latest<GroundTruth> truth_;
  ros::ServiceClient move_, reset_;
  double pose_tolerance_m_ = 0.001, depth_tolerance_m_ = 0.004, timeout_s_ = 5.0;
  int timing_moves_ = 20;
};

TEST_F(SimNodeTest, MovePublishesNewViewAndTf) {
  expectView(0, 0, ros::Time(0));
  ros::Time before = ros::Time::now();
  Move::Response r = move(Move::Request::EAST);
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.cell_x, 1);
  EXPECT_EQ(r.cell_y, 0);
  expectView(1, 0, before);

  before = ros::Time::now();
  r = move(Move::Request::NORTH);
  EXPECT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.cell_x, 1);
  EXPECT_EQ(r.cell_y, 1);
  expectView(1, 1, before);
}

TEST_F(SimNodeTest, RefusedMovesChangeNothing) {
  for (int d : {int(Move::Request::WEST), int(Move::Request::SOUTH), 7}) {
    const Move::Response r = move(static_cast<uint8_t>(d));
    EXPECT_FALSE(r.success) << "direction " << int(d);
    EXPECT_FALSE(r.message.empty());
    EXPECT_EQ(r.cell_x, 0);
    EXPECT_EQ(r.cell_y, 0);
  }
  // The camera is still over (0, 0).
  expectView(0, 0, ros::Time::now());
  const Move::Response r = move(Move::Request::NORTH);
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.cell_y, 1);
}

TEST_F(SimNodeTest, ResetLoadsScenesAndRefusesBadOnes) {
  const auto l = truth_.waitFor([](const GroundTruth& g) { return g.object == "L"; }, timeout_s_);
  ASSERT_TRUE(l) << "no ground truth for flat_l";
  EXPECT_EQ(l->header.frame_id, "table");
  EXPECT_EQ(l->voxel_x.size(), 4u);

  Reset r;
  r.request.scene = "upright_t";
  ASSERT_TRUE(reset_.call(r));
  EXPECT_TRUE(r.response.success) << r.response.message;
  const auto t = truth_.waitFor([](const GroundTruth& g) { return g.object == "T"; }, timeout_s_);
  ASSERT_TRUE(t) << "ground truth did not change to T";
  EXPECT_EQ(t->anchor_x, 9);
  EXPECT_EQ(t->anchor_y, 14);
  EXPECT_GE(t->orientation, 4);  // upright
  EXPECT_GT(*std::max_element(t->voxel_z.begin(), t->voxel_z.end()), 0);

  r.request.scene = "no_such_scene";
  ASSERT_TRUE(reset_.call(r));
  EXPECT_FALSE(r.response.success);
  EXPECT_NE(r.response.message.find("no_such_scene"), std::string::npos) << r.response.message;

  // A file under an allowed folder (~scene_folders, sim_node.test) that is not a valid scene.
  ::mkdir("/tmp/ape_test_scenes", 0755);
  const std::string bad =
      "/tmp/ape_test_scenes/bad_scene_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(bad) << "seed: 1\ntarget: {object: Q, placement: flat, x: 3, y: 3, yaw_deg: 0}\n"
                        "agent_start: [0, 0]\n";
  r.request.scene = bad;
  ASSERT_TRUE(reset_.call(r));
  EXPECT_FALSE(r.response.success);
  EXPECT_NE(r.response.message.find("target"), std::string::npos) << r.response.message;
  std::remove(bad.c_str());

  // Files outside the allowed folders are not read at all (a device that never ends, a
  // system file): refused at once with the reason.
  for (const char* outside : {"/dev/zero", "/etc/passwd", "/proc/self/mem"}) {
    r.request.scene = outside;
    const ros::WallTime t0 = ros::WallTime::now();
    ASSERT_TRUE(reset_.call(r));
    EXPECT_FALSE(r.response.success) << outside;
    EXPECT_NE(r.response.message.find("outside the folders"), std::string::npos)
        << r.response.message;
    EXPECT_LT((ros::WallTime::now() - t0).toSec(), 2.0) << outside << " blocked the service";
  }

  // An empty scene: the current scene (upright_t) again, redrawn from a given or a new seed.
  r.request.scene = "";
  r.request.seed = 0;
  ASSERT_TRUE(reset_.call(r));
  EXPECT_TRUE(r.response.success) << r.response.message;
  EXPECT_NE(r.response.message.find("upright_t"), std::string::npos) << r.response.message;
  const std::string first = r.response.message;
  ASSERT_TRUE(reset_.call(r));
  EXPECT_TRUE(r.response.success) << r.response.message;
  EXPECT_NE(r.response.message, first) << "two resets with seed 0 drew the same seed";
  r.request.seed = 42;
  ASSERT_TRUE(reset_.call(r));
  EXPECT_NE(r.response.message.find("seed 42"), std::string::npos) << r.response.message;

  // The node still serves the last good scene.
  const Move::Response m = move(Move::Request::EAST);
  EXPECT_TRUE(m.success) << m.message;
}

TEST_F(SimNodeTest, ResetsWithASeedAStartCellAndAFailureThatKeepsTheOldScene) {
  // A scene with its own start cell, (3, 5): after the reset the view is over that cell, and a
  // move goes on from it.
  ::mkdir("/tmp/ape_test_scenes", 0755);
  const std::string path =
      "/tmp/ape_test_scenes/start_cell_" + std::to_string(::getpid()) + ".yaml";
  std::ofstream(path) << "seed: 3\ntarget: {object: Z, placement: flat, x: 12, y: 9, "
                         "yaw_deg: 0}\nagent_start: [3, 5]\n";
  Reset r;
  r.request.scene = path;
  ros::Time after = ros::Time::now();
  ASSERT_TRUE(reset_.call(r));
  std::remove(path.c_str());
  ASSERT_TRUE(r.response.success) << r.response.message;
  expectView(3, 5, after);
  auto isZ = [&](const GroundTruth& g) {
    return g.header.stamp >= after && g.object == "Z" && g.anchor_x == 12 && g.anchor_y == 9;
  };
  ASSERT_TRUE(truth_.waitFor(isZ, timeout_s_)) << "no ground truth of the new scene";
  after = ros::Time::now();
  Move::Response m = move(Move::Request::EAST);
  EXPECT_TRUE(m.success) << m.message;
  EXPECT_EQ(m.cell_x, 4);
  EXPECT_EQ(m.cell_y, 5);
  expectView(4, 5, after);

  // A failed reset keeps the scene, its truth and the camera where they were.
  r.request.scene = "no_such_scene";
  ASSERT_TRUE(reset_.call(r));
  EXPECT_FALSE(r.response.success);
  after = ros::Time::now();
  ros::WallDuration(0.5).sleep();  // a ground truth of another scene would have arrived
  const auto kept = truth_.latest();
  ASSERT_TRUE(kept);
  EXPECT_EQ(kept->object, "Z");
  EXPECT_EQ(kept->anchor_x, 12);
  EXPECT_EQ(kept->anchor_y, 9);
  expectView(4, 5, after);

  // A seed draws the random fields: the same seed the same scene, another seed another one.
  auto truthAfterReset = [&](uint64_t seed) -> GroundTruth::ConstPtr {
    Reset rr;
    rr.request.scene = "random";
    rr.request.seed = seed;
    const ros::Time t0 = ros::Time::now();
    EXPECT_TRUE(reset_.call(rr));
    EXPECT_TRUE(rr.response.success) << rr.response.message;
    EXPECT_NE(rr.response.message.find("seed " + std::to_string(seed)), std::string::npos)
        << rr.response.message;
    expectView(0, 0, t0);  // random.yaml starts over (0, 0)
    return truth_.waitFor(
        [t0](const GroundTruth& g) { return g.header.stamp >= t0 && g.object == "U"; },
        timeout_s_);
  };
  auto cells = [](const GroundTruth& g) {
    std::vector<std::array<int, 3>> v;
    for (size_t i = 0; i < g.voxel_x.size(); ++i) v.push_back({g.voxel_x[i], g.voxel_y[i], g.voxel_z[i]});
    std::sort(v.begin(), v.end());
    return v;
  };
  const auto a = truthAfterReset(42), b = truthAfterReset(42);
  ASSERT_TRUE(a && b) << "no ground truth after a seeded reset";
  EXPECT_EQ(cells(*a), cells(*b)) << "the same seed drew two scenes";
  int differing = 0;
  for (uint64_t seed : {43, 44, 45}) {
    const auto c = truthAfterReset(seed);
    ASSERT_TRUE(c);
    differing += cells(*c) != cells(*a);
  }
  EXPECT_GE(differing, 2) << "other seeds drew the scene of seed 42";
}

TEST_F(SimNodeTest, ImageFormatAndDepthOverEmptyTable) {
  const ros::Time after = ros::Time::now();
  const auto image = rgb_.since(after, timeout_s_);
  ASSERT_TRUE(image);
  EXPECT_EQ(image->encoding, "rgb8");
  EXPECT_EQ(image->width, 64u);
  EXPECT_EQ(image->height, 64u);
  EXPECT_EQ(image->step, 3u * 64u);
  EXPECT_EQ(image->data.size(), 64u * 64u * 3u);
  const ros::Time stamp = image->header.stamp;
  const auto depth = depth_.waitFor(
      [stamp](const sensor_msgs::Image& d) { return d.header.stamp == stamp; }, timeout_s_);
  ASSERT_TRUE(depth) << "no depth image with the rgb image's stamp";
  EXPECT_EQ(depth->encoding, "32FC1");
  ASSERT_EQ(depth->width, 64u);
  ASSERT_EQ(depth->height, 64u);
  ASSERT_EQ(depth->data.size(), 64u * 64u * 4u);
  std::vector<float> d(64 * 64);
  std::memcpy(d.data(), depth->data.data(), depth->data.size());
  // The four pixels around the optical axis; cell (0, 0) of flat_l has nothing on it.
  for (int v = 31; v <= 32; ++v)
    for (int u = 31; u <= 32; ++u)
      EXPECT_NEAR(d[v * 64 + u], kHeight, depth_tolerance_m_) << "pixel " << u << ", " << v;
}

TEST_F(SimNodeTest, MoveRoundTripTime) {
  std::vector<double> ms;
  for (int k = 0; k < timing_moves_; ++k) {
    const ros::WallTime t0 = ros::WallTime::now();
    const Move::Response r = move(k % 2 == 0 ? Move::Request::EAST : Move::Request::WEST);
    ms.push_back((ros::WallTime::now() - t0).toSec() * 1e3);
    ASSERT_TRUE(r.success) << r.message;
  }
  std::sort(ms.begin(), ms.end());
  const double median = ms[ms.size() / 2];
  std::printf("sim/move round trip over %d calls: median %.2f ms, min %.2f ms, max %.2f ms\n",
              timing_moves_, median, ms.front(), ms.back());
  ROS_INFO("sim/move round trip: median %.2f ms (min %.2f, max %.2f) over %d calls", median,
           ms.front(), ms.back(), timing_moves_);
  EXPECT_LT(median, 1000.0);
}

/// Runs `program` with `args` in this test's environment (the rostest's master), stdout and
/// stderr into `log`; waits up to `timeout_s` for it to end. The exit code, or -1 when it was
/// still running (then it is killed) or did not exit normally.
int runAndWait(const std::string& program, const std::vector<std::string>& args,
               const std::string& log, double timeout_s) {
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&files, STDOUT_FILENO, STDERR_FILENO);
  std::vector<std::string> argv_strings = args;
  argv_strings.insert(argv_strings.begin(), program);
  std::vector<char*> argv;
  for (std::string& a : argv_strings) argv.push_back(&a[0]);
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, program.c_str(), &files, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  if (rc != 0) {
    ADD_FAILURE() << "cannot start " << program << ": " << std::strerror(rc);
    return -1;
  }
  int status = 0;
  const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (ros::WallTime::now() > end) {
      kill(pid, SIGKILL);  // this test's own child, by its pid
      waitpid(pid, &status, 0);
      return -1;
    }
    ros::WallDuration(0.02).sleep();
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// Starts `program` as node `name` in its own namespace (should it run, it serves nothing the
/// other cases use) with the private parameters `params` (_key:=value), expects it to stop
/// with exit code 1 within 30 s, and returns what it printed.
std::string expectRefusedAtStart(const std::string& program, const std::string& name,
                                 const std::vector<std::string>& params) {
  ape::testing::TempDir dir;
  const std::string log = dir.file(name + ".log");
  const std::string ns = "/param_check";
  std::vector<std::string> args = {"__name:=" + name, "__ns:=" + ns};
  args.insert(args.end(), params.begin(), params.end());
  const int code = runAndWait(program, args, log, 30.0);
  std::ifstream in(log);
  const std::string out((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ros::param::del(ns + "/" + name);
  EXPECT_EQ(code, 1) << name << " "
                     << (code < 0 ? "ran on (killed after 30 s)" : "exited with another code")
                     << "; its output:\n" << out;
  return out;
}

// A private parameter sim_node does not read (a typo, another node's) stops it with exit code 1
// and one line naming the parameter and the ones it knows, as search_node does; it does not run
// on as if nothing were wrong. (Known ones are accepted: this launch's sim_node runs with four.)
TEST(SimNodeParams, AnUnknownPrivateParameterStopsTheNodeNamingIt) {
  const std::string out = expectRefusedAtStart(APE_SIM_NODE_BIN, "sim_node_bogus",
                                               {"_bogus_param:=1", "_scene:=flat_l"});
  EXPECT_NE(out.find("~bogus_param: unknown parameter"), std::string::npos) << out;
  EXPECT_NE(out.find("scene_folders"), std::string::npos) << "the known ones are not named: "
                                                          << out;
}

// A sensor profile that cannot be loaded stops sim_node naming ~sensor and what it tried; a
// constant depth noise given beside a stereo profile (whose noise grows with the range) is
// refused rather than ignored.
TEST(SimNodeParams, ABadSensorProfileStopsTheNodeNamingIt) {
  std::string out = expectRefusedAtStart(APE_SIM_NODE_BIN, "sim_node_no_sensor",
                                         {"_sensor:=no_such_sensor", "_scene:=flat_l"});
  EXPECT_NE(out.find("~sensor: sensor: 'no_such_sensor' is neither a readable file nor a profile"),
            std::string::npos)
      << out;
  out = expectRefusedAtStart(APE_SIM_NODE_BIN, "sim_node_stereo_sigma",
                             {"_sensor:=d405", "_depth_noise_sigma_m:=0.001", "_scene:=flat_l"});
  EXPECT_NE(out.find("~depth_noise_sigma_m: the sensor 'd405' has a stereo depth model"),
            std::string::npos)
      << out;
}

// An estimator told to assume a sensor profile it cannot load stops at start naming ~sensor
// and what it tried, instead of planning on a model the camera does not have.
TEST(SearchNodeParams, ABadSensorProfileStopsTheEstimatorNamingIt) {
  const std::string out = expectRefusedAtStart(APE_SEARCH_NODE_BIN, "search_node_no_sensor",
                                               {"_sensor:=no_such_sensor"});
  EXPECT_NE(out.find("~sensor: sensor: 'no_such_sensor' is neither a readable file nor a profile"),
            std::string::npos)
      << out;
}

// The oracle policy walks to the true pose, which an estimator never sees: search_node
// refuses it at start (exit 1, naming it) instead of failing at the first goal.
TEST(SearchNodeParams, TheOraclePolicyIsRefusedAtStart) {
  const std::string out =
      expectRefusedAtStart(APE_SEARCH_NODE_BIN, "search_node_oracle", {"_policy:=oracle"});
  EXPECT_NE(out.find("oracle walks to the target's true pose"), std::string::npos) << out;
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_sim_node");
  return RUN_ALL_TESTS();
}
