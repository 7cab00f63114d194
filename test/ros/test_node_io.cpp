// rostest of each estimator node alone (test/ros/search_node_io.test, pose_node_io.test)
// against a stand-in camera and arm: a Move service, a static TF table -> camera frame over
// the camera's cell (the passive one: TF with each view at its stamp), camera_info, and a camera
// thread that publishes images and clouds of an empty table (20 Hz, fresh stamps). The stand-in
// can also restart (the camera back at (0, 0), the service gone for a while), hang (the service
// accepts a call and never answers), or be absent (passive mode).
//
// What is asserted: bad goals and bad input are refused with the field named and nothing
// moves; a good goal is answered with moves; a restart is noticed and the episode continues
// from the camera's real cell; a hung Move server ends the episode (move_failed) within a
// bounded time and the next goal works; a cancel ends the episode at once; without a Move
// server the node estimates from the views as they come (passive), skipping copies; the pose
// node refuses bad beliefs (goal and topic: bad fields, another grid, an unknown object) and
// then starts from a good one, ignoring a second belief while it runs; what search_node
// publishes on search/belief; neither node subscribes to sim/ground_truth.
//
// Where a case says that nothing happened (no move, no episode), it first waits, with a
// generous timeout, for the event that makes it mean something -- the node's /diagnostics say
// the episode runs (passive or not), that it skipped the view, that it is still idle in the
// same episode; its /rosout says it refused the belief -- never for a fixed time, which a
// loaded machine can outlast.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <actionlib/client/simple_action_client.h>
#include <diagnostic_msgs/DiagnosticArray.h>
#include <gtest/gtest.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Log.h>
#include <sensor_msgs/Image.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>
#include <xmlrpcpp/XmlRpcClient.h>

#include "active_pose_estimation/BeliefArray.h"
#include "active_pose_estimation/EpisodeProgress.h"
#include "active_pose_estimation/EstimatePoseAction.h"
#include "active_pose_estimation/Move.h"
#include "active_pose_estimation/SearchObjectAction.h"
#include "active_pose_estimation/core/grid_moves.h"
#include "active_pose_estimation/nodes/belief_message.h"
#include "active_pose_estimation/nodes/conversions.h"
#include "active_pose_estimation/nodes/node_params.h"
#include "active_pose_estimation/pose/hand_off.h"

namespace {

using active_pose_estimation::EpisodeProgress;
using active_pose_estimation::Move;
using SearchClient = actionlib::SimpleActionClient<active_pose_estimation::SearchObjectAction>;
using PoseClient = actionlib::SimpleActionClient<active_pose_estimation::EstimatePoseAction>;
using GoalState = actionlib::SimpleClientGoalState;

const ape::GridSpec kGrid;  // 20 x 20 x 5, 0.02 m
const ape::CameraSpec kCamera = ape::referenceCamera(kGrid);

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

/// The organised cloud of the empty table seen from the camera height (x y z rgb, optical).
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

/// The stand-in: camera, TF and Move service under `ns`, camera frame `frame`. TF is static
/// (the camera's latest cell), or with `stamped_tf` sent with each view at its stamp, as a
/// robot's camera does: then a view is where TF at its stamp says, whenever the TF arrives.
class StandIn {
 public:
  enum class Mode { kNormal, kHang };

  StandIn(const std::string& ns, const std::string& frame, bool serve_moves,
          bool stamped_tf = false)
      : nh_(ns), frame_(frame), serve_moves_(serve_moves), stamped_tf_(stamped_tf) {
    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>("camera/rgb/camera_info", 1, true);
    image_pub_ = nh_.advertise<sensor_msgs::Image>("camera/rgb/image_raw", 5);
    cloud_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("camera/depth/points", 5);
    info_pub_.publish(ape_nodes::toCameraInfo(kCamera.intrinsics, header()));
    if (serve_moves_) srv_ = nh_.advertiseService("sim/move", &StandIn::onMove, this);
    publishTf();
  }
  ~StandIn() { stopCamera(); }

  /// Publishes an image and a cloud of the current cell every 50 ms (fresh stamps, and the
  /// data changes with the cell, so that a passive node takes each as a new view).
  void startCamera() {
    streaming_ = true;
    camera_ = std::thread([this] {
      while (streaming_ && ros::ok()) {
        publishView();
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    });
  }
  void stopCamera() {
    streaming_ = false;
    if (camera_.joinable()) camera_.join();
  }
  void publishView() {
    auto h = header();
    auto img = tableImage(h, "rgb8");
    auto cloud = tableCloud(h);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      // A distinct byte per cell: a real camera's views of two cells differ.
      img.data[0] = static_cast<uint8_t>(200 + (cell_.x * 7 + cell_.y) % 50);
      cloud.data[12] = img.data[0];
      if (stamped_tf_) sendTfLocked(h.stamp);
    }
    image_pub_.publish(img);
    cloud_pub_.publish(cloud);
  }
  void publish(const sensor_msgs::Image& img) { image_pub_.publish(img); }

  /// The camera back at (0, 0) and the Move service gone for `down_s` (a simulator restart).
  void restart(double down_s) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      srv_.shutdown();
      cell_ = {0, 0};
      publishTfLocked();
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(down_s));
    std::lock_guard<std::mutex> lock(mutex_);
    srv_ = nh_.advertiseService("sim/move", &StandIn::onMove, this);
  }
  void setMode(Mode m) {
    mode_ = m;
    hang_cv_.notify_all();
  }
  void moveTo(ape::Cell2 c) {
    std::lock_guard<std::mutex> lock(mutex_);
    cell_ = c;
    publishTfLocked();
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
  std_msgs::Header header() const {
    std_msgs::Header h;
    h.frame_id = frame_;
    h.stamp = ros::Time::now();
    return h;
  }
  bool waitForSubscriber(double timeout_s) const {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
    while (ros::ok() && ros::WallTime::now() < end &&
           image_pub_.getNumSubscribers() + cloud_pub_.getNumSubscribers() == 0)
      ros::WallDuration(0.01).sleep();
    return image_pub_.getNumSubscribers() + cloud_pub_.getNumSubscribers() > 0;
  }

 private:
  bool onMove(Move::Request& req, Move::Response& res) {
    ++calls_;
    if (mode_ == Mode::kHang) {  // accepts the call and never answers (until set back)
      std::unique_lock<std::mutex> lock(hang_mutex_);
      hang_cv_.wait_for(lock, std::chrono::seconds(60), [this] { return mode_ != Mode::kHang; });
    }
    std::lock_guard<std::mutex> lock(mutex_);
    const ape::Cell2 next = ape::moveCell(cell_, req.direction);
    res.success = req.direction < 4 && kGrid.contains(next);
    if (res.success) cell_ = next;
    else res.message = "off the grid";
    res.cell_x = cell_.x;
    res.cell_y = cell_.y;
    publishTfLocked();
    return true;
  }
  void publishTf() {
    std::lock_guard<std::mutex> lock(mutex_);
    publishTfLocked();
  }
  void publishTfLocked() {
    if (stamped_tf_) return;  // sent with each view
    tf_.sendTransform(ape_nodes::toTransform(
        ape::cameraPoseOverCell(kGrid, cell_, kCamera), "table", frame_, ros::Time(0)));
  }
  void sendTfLocked(const ros::Time& stamp) {
    stamped_tf_pub_.sendTransform(ape_nodes::toTransform(
        ape::cameraPoseOverCell(kGrid, cell_, kCamera), "table", frame_, stamp));
  }

  ros::NodeHandle nh_;
  std::string frame_;
  bool serve_moves_;
  bool stamped_tf_;
  std::mutex mutex_;
  ape::Cell2 cell_{0, 0};
  std::atomic<int> calls_{0};
  std::atomic<Mode> mode_{Mode::kNormal};
  std::mutex hang_mutex_;
  std::condition_variable hang_cv_;
  std::atomic<bool> streaming_{false};
  std::thread camera_;
  ros::ServiceServer srv_;
  ros::Publisher info_pub_, image_pub_, cloud_pub_;
  tf2_ros::StaticTransformBroadcaster tf_;
  tf2_ros::TransformBroadcaster stamped_tf_pub_;
};

/// The progress messages of a node, kept.
class Progress {
 public:
  Progress(ros::NodeHandle& nh, const std::string& topic)
      : sub_(nh.subscribe<EpisodeProgress>(topic, 100, [this](const EpisodeProgress::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          all_.push_back(*m);
        })) {}
  std::vector<EpisodeProgress> all() {
    std::lock_guard<std::mutex> lock(mutex_);
    return all_;
  }
  size_t size() {
    std::lock_guard<std::mutex> lock(mutex_);
    return all_.size();
  }
  bool waitFor(const std::function<bool(const EpisodeProgress&)>& pred, double timeout_s) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
    while (ros::ok() && ros::WallTime::now() < end) {
      for (const auto& p : all())
        if (pred(p)) return true;
      ros::WallDuration(0.01).sleep();
    }
    return false;
  }

 private:
  std::mutex mutex_;
  std::vector<EpisodeProgress> all_;
  ros::Subscriber sub_;
};

bool nodeAlive(const std::string& name) {
  std::vector<std::string> nodes;
  ros::master::getNodes(nodes);
  for (const auto& n : nodes)
    if (n == name) return true;
  return false;
}

/// The estimators' /diagnostics (1 Hz; EstimatorNode::publishDiagnostics), by publishing node:
/// what a test waits on before it says that nothing happened -- the node has seen the views
/// (their count of skipped views grew), has begun the episode, or is still idle after a refusal.
class Diagnostics {
 public:
  using Status = diagnostic_msgs::DiagnosticStatus;
  explicit Diagnostics(ros::NodeHandle& nh) {
    // The full callback type: the message event knows the publisher.
    using Event = ros::MessageEvent<diagnostic_msgs::DiagnosticArray const>;
    ros::SubscribeOptions ops;
    ops.initByFullCallbackType<const Event&>("/diagnostics", 50, [this](const Event& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      for (const auto& st : e.getMessage()->status)
        all_.push_back({e.getPublisherName(), e.getMessage()->header.stamp, st});
    });
    sub_ = nh.subscribe(ops);
  }
  /// The first status of `node` published at or after `since` for which `pred` holds.
  std::optional<Status> waitFor(const std::string& node, const ros::Time& since,
                                const std::function<bool(const Status&)>& pred, double timeout_s) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
    while (ros::ok() && ros::WallTime::now() < end) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        for (const auto& e : all_)
          if (e.node == node && e.stamp >= since && pred(e.status)) return e.status;
      }
      ros::WallDuration(0.01).sleep();
    }
    return std::nullopt;
  }
  /// The first status of `node` published at or after `since`.
  std::optional<Status> after(const std::string& node, const ros::Time& since, double timeout_s) {
    return waitFor(node, since, [](const Status&) { return true; }, timeout_s);
  }
  /// Waits until `node` has skipped more than `skipped` views; their count, or -1.
  int waitForSkipsBeyond(const std::string& node, int skipped, double timeout_s) {
    const auto s = waitFor(node, ros::Time(0),
                           [&](const Status& st) { return skips(st) > skipped; }, timeout_s);
    return s ? skips(*s) : -1;
  }
  static std::string value(const Status& s, const std::string& key) {
    for (const auto& kv : s.values)
      if (kv.key == key) return kv.value;
    return "";
  }
  static int skips(const Status& s) { return std::stoi("0" + value(s, "views_skipped")); }

 private:
  struct Entry {
    std::string node;
    ros::Time stamp;
    Status status;
  };
  std::mutex mutex_;
  std::vector<Entry> all_;
  ros::Subscriber sub_;
};

/// The log lines of the nodes (/rosout): a refusal that leaves no other trace (a bad belief on
/// search/belief) is waited for here.
class RosLog {
 public:
  explicit RosLog(ros::NodeHandle& nh)
      : sub_(nh.subscribe<rosgraph_msgs::Log>("/rosout", 200,
                                              [this](const rosgraph_msgs::Log::ConstPtr& m) {
                                                std::lock_guard<std::mutex> lock(mutex_);
                                                all_.push_back(*m);
                                              })) {}
  /// Lines of `node` that contain `text`.
  int count(const std::string& node, const std::string& text) {
    std::lock_guard<std::mutex> lock(mutex_);
    return static_cast<int>(std::count_if(all_.begin(), all_.end(), [&](const auto& m) {
      return m.name == node && m.msg.find(text) != std::string::npos;
    }));
  }
  /// The last line of `node` that contains `text` ("" if none).
  std::string last(const std::string& node, const std::string& text) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto it = all_.rbegin(); it != all_.rend(); ++it)
      if (it->name == node && it->msg.find(text) != std::string::npos) return it->msg;
    return "";
  }
  bool waitForCount(const std::string& node, const std::string& text, int n, double timeout_s) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
    while (ros::ok() && ros::WallTime::now() < end && count(node, text) < n)
      ros::WallDuration(0.01).sleep();
    return count(node, text) >= n;
  }
  /// Waits until `node` sends its /rosout to this process (its bus info lists the connection),
  /// so that no line it logs from then on is missed.
  bool waitConnected(const std::string& node, double timeout_s) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
    while (ros::ok() && ros::WallTime::now() < end) {
      if (sendsRosoutHere(node)) return true;
      ros::WallDuration(0.05).sleep();
    }
    return false;
  }

 private:
  static bool sendsRosoutHere(const std::string& node) {
    XmlRpc::XmlRpcValue args, result, payload;
    args[0] = ros::this_node::getName();
    args[1] = node;
    if (!ros::master::execute("lookupNode", args, result, payload, false)) return false;
    std::string host;
    uint32_t port = 0;
    if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return false;
    XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
    XmlRpc::XmlRpcValue info_args, info;
    info_args[0] = ros::this_node::getName();
    if (!client.execute("getBusInfo", info_args, info) ||
        info.getType() != XmlRpc::XmlRpcValue::TypeArray || info.size() < 3)
      return false;
    XmlRpc::XmlRpcValue& links = info[2];  // [id, destination, direction, transport, topic, ...]
    for (int i = 0; i < links.size(); ++i) {
      XmlRpc::XmlRpcValue& l = links[i];
      if (l.size() >= 5 && static_cast<std::string>(l[1]) == ros::this_node::getName() &&
          static_cast<std::string>(l[2]) == "o" && static_cast<std::string>(l[4]) == "/rosout")
        return true;
    }
    return false;
  }

  std::mutex mutex_;
  std::vector<rosgraph_msgs::Log> all_;
  ros::Subscriber sub_;
};

/// The topics `node` subscribes to, from the master.
std::vector<std::string> subscriptionsOf(const std::string& node) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  std::vector<std::string> out;
  if (!ros::master::execute("getSystemState", args, result, payload, true)) {
    ADD_FAILURE() << "getSystemState failed";
    return out;
  }
  XmlRpc::XmlRpcValue& subs = payload[1];
  for (int i = 0; i < subs.size(); ++i)
    for (int j = 0; j < subs[i][1].size(); ++j)
      if (static_cast<std::string>(subs[i][1][j]) == node)
        out.push_back(static_cast<std::string>(subs[i][0]));
  return out;
}

/// The estimators never read the simulator's ground truth (msg/GroundTruth.msg: evaluation
/// only): `node` does not subscribe to it, while it subscribes to its inputs.
void expectBlindToTheTruth(const std::string& node, const std::string& input) {
  const auto topics = subscriptionsOf(node);
  std::string all;
  for (const auto& t : topics) all += t + " ";
  EXPECT_NE(std::find(topics.begin(), topics.end(), input), topics.end()) << node << ": " << all;
  for (const auto& t : topics)
    EXPECT_EQ(t.find("ground_truth"), std::string::npos) << node << " subscribes to " << t;
}

/// The latest message of a topic.
template <class M>
class LatestOf {
 public:
  LatestOf(ros::NodeHandle& nh, const std::string& topic)
      : sub_(nh.subscribe<M>(topic, 5, [this](const boost::shared_ptr<const M>& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          latest_ = m;
        })) {}
  /// The latest message, once one for which `pred` holds has arrived.
  boost::shared_ptr<const M> waitFor(const std::function<bool(const M&)>& pred, double timeout_s) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
    while (ros::ok() && ros::WallTime::now() < end) {
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (latest_ && pred(*latest_)) return latest_;
      }
      ros::WallDuration(0.01).sleep();
    }
    return nullptr;
  }

 private:
  std::mutex mutex_;
  boost::shared_ptr<const M> latest_;
  ros::Subscriber sub_;
};

active_pose_estimation::SearchObjectGoal searchGoal(const std::string& object, int max_steps) {
  active_pose_estimation::SearchObjectGoal g;
  g.object = object;
  g.max_steps = max_steps;
  g.seed = 3;
  return g;
}

// ------------------------------------------------------------------------------ search_node

struct SearchFixture : testing::Test {
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner{4};
  StandIn sim{"", "camera_optical_frame", true};
  SearchClient client{nh, "search_node/search", true};
  Progress progress{nh, "search_node/progress"};
  Diagnostics diag{nh};
  void SetUp() override {
    spinner.start();
    ASSERT_TRUE(client.waitForServer(ros::Duration(20.0))) << "no search_node/search server";
    ASSERT_TRUE(sim.waitForSubscriber(10.0)) << "search_node did not subscribe";
  }
};

TEST_F(SearchFixture, RefusesBadGoalsAndInputThenMovesOnGoodViews) {
  // Goals naming an unknown object or observation kind: aborted, the field named.
  client.sendGoal(searchGoal("NO_SUCH_LETTER", 5));
  ASSERT_TRUE(client.waitForResult(ros::Duration(5.0)));
  EXPECT_EQ(client.getState(), GoalState::ABORTED);
  EXPECT_NE(client.getResult()->message.find("goal.object"), std::string::npos)
      << client.getResult()->message;
  auto bad = searchGoal("L", 5);
  bad.observation = "telepathy";
  client.sendGoal(bad);
  ASSERT_TRUE(client.waitForResult(ros::Duration(5.0)));
  EXPECT_EQ(client.getState(), GoalState::ABORTED);
  EXPECT_NE(client.getResult()->message.find("observation"), std::string::npos)
      << client.getResult()->message;

  // A good goal; then a wrong encoding and a frame without TF: skipped, no move, no crash.
  // "No move" is asserted once the node has begun the episode (its diagnostics say running)
  // and has skipped each bad view (its count of skipped views grew by one for each; one at a
  // time, as the node's queue holds two views): no wall-clock wait decides it.
  const ros::Time goal_sent = ros::Time::now();
  client.sendGoal(searchGoal("L", 3));
  const auto running = diag.waitFor("/search_node", goal_sent,
                                    [](const Diagnostics::Status& st) { return st.message == "running"; },
                                    20.0);
  ASSERT_TRUE(running) << "search_node's diagnostics never said that the episode runs";
  int skipped = Diagnostics::skips(*running);
  for (int i = 0; i < 2; ++i) {
    sim.publish(tableImage(sim.header(), "mono8"));
    const int after_mono = diag.waitForSkipsBeyond("/search_node", skipped, 20.0);
    ASSERT_EQ(after_mono, skipped + 1) << "a mono8 image was not skipped (round " << i << ")";
    auto no_tf = tableImage(sim.header(), "rgb8");
    no_tf.header.frame_id = "no_such_frame";
    sim.publish(no_tf);
    skipped = diag.waitForSkipsBeyond("/search_node", after_mono, 20.0);
    ASSERT_EQ(skipped, after_mono + 1) << "a view without TF was not skipped (round " << i << ")";
  }
  EXPECT_EQ(sim.calls(), 0);
  EXPECT_TRUE(nodeAlive("/search_node"));
  EXPECT_FALSE(client.getState().isDone());

  // Good views (bgr8 is accepted too): a move per view until the budget of 3 ends it. The
  // belief it publishes is stamped at the episode's end: a latched one of an earlier episode
  // is older than this goal.
  LatestOf<active_pose_estimation::BeliefArray> published(nh, "search/belief");
  sim.publish(tableImage(sim.header(), "bgr8"));
  ASSERT_TRUE(sim.waitForCalls(1, 5.0)) << "no sim/move call after a valid image";
  expectBlindToTheTruth("/search_node", "/camera/rgb/image_raw");
  sim.startCamera();
  ASSERT_TRUE(client.waitForResult(ros::Duration(20.0)));
  sim.stopCamera();
  EXPECT_EQ(client.getState(), GoalState::ABORTED);  // an empty table: the budget ends it
  const auto result = client.getResult();
  EXPECT_EQ(result->stop, "budget");
  EXPECT_EQ(result->steps, 3);
  EXPECT_EQ(sim.calls(), 3);
  ASSERT_FALSE(result->belief.particles.empty());

  // What search/belief carries: the result's belief, of the goal's object on the node's grid,
  // from the camera's last cell, its weights a distribution, every particle's pose on the grid
  // and consistent with the map the views built (nothing seen: no cell is object).
  const auto b = published.waitFor(
      [&](const active_pose_estimation::BeliefArray& m) { return m.header.stamp > goal_sent; },
      10.0);
  ASSERT_TRUE(b) << "nothing published on search/belief at the end of the episode";
  EXPECT_EQ(b->header.frame_id, "table");
  EXPECT_EQ(b->object, "L");
  EXPECT_EQ(b->grid_width, static_cast<uint32_t>(kGrid.width));
  EXPECT_EQ(b->grid_height, static_cast<uint32_t>(kGrid.height));
  EXPECT_EQ(b->grid_levels, static_cast<uint32_t>(kGrid.levels));
  EXPECT_DOUBLE_EQ(b->cell_size_m, kGrid.cell_size_m);
  EXPECT_EQ(b->agent_x, sim.cell().x);
  EXPECT_EQ(b->agent_y, sim.cell().y);
  ASSERT_EQ(b->map.size(), static_cast<size_t>(kGrid.numCells()));
  EXPECT_EQ(b->particles.size(), result->belief.particles.size());
  EXPECT_EQ(b->map, result->belief.map);
  double sum = 0;
  for (const auto& p : b->particles) {
    EXPECT_GE(p.weight, 0.0);
    sum += p.weight;
  }
  EXPECT_NEAR(sum, 1.0, 1e-6);
  int empty_seen = 0;
  for (uint8_t v : b->map) {
    EXPECT_NE(v, 2) << "an object cell on an empty table";
    empty_seen += v == 0;
  }
  EXPECT_GT(empty_seen, 0) << "four views of an empty table marked no cell empty";
  // And it is a hand-off the pose estimation accepts.
  const ape::ObjectLibrary lib = ape::ObjectLibrary::loadFile(
      ape_nodes::packageDirectory() + "/config/objects.yaml");
  EXPECT_NO_THROW(ape::validateHandOff(ape_nodes::fromBeliefArray(*b), lib, kGrid));
}

TEST_F(SearchFixture, ContinuesFromTheRealCellAfterARestart) {
  client.sendGoal(searchGoal("L", 500));
  sim.startCamera();
  ASSERT_TRUE(sim.waitForCalls(6, 20.0)) << "the search does not move";
  const int before = sim.calls();
  const size_t steps_before = progress.size();
  ASSERT_NE(sim.cell(), (ape::Cell2{0, 0}));
  sim.restart(1.0);  // camera back at (0, 0); no Move service for 1 s
  // The node notices, continues from (0, 0) and moves on; the episode is not ended.
  EXPECT_TRUE(sim.waitForCalls(before + 4, 20.0)) << "no moves after the restart";
  bool resumed_at_origin = false;
  const auto all = progress.all();
  for (size_t i = steps_before; i < all.size(); ++i)
    if (all[i].cell_x == 0 && all[i].cell_y == 0) resumed_at_origin = true;
  EXPECT_TRUE(resumed_at_origin) << "no step from the camera's real cell (0, 0)";
  EXPECT_FALSE(client.getState().isDone()) << client.getState().toString();
  // A cancel ends it at once.
  const ros::WallTime t = ros::WallTime::now();
  client.cancelGoal();
  ASSERT_TRUE(client.waitForResult(ros::Duration(5.0)));
  EXPECT_EQ(client.getState(), GoalState::PREEMPTED);
  EXPECT_EQ(client.getResult()->stop, "cancelled");
  std::printf("cancel answered in %.3f s\n", (ros::WallTime::now() - t).toSec());
  sim.stopCamera();
}

TEST_F(SearchFixture, EndsWhenTheMoveServerHangsAndServesTheNextGoal) {
  client.sendGoal(searchGoal("L", 500));
  sim.startCamera();
  ASSERT_TRUE(sim.waitForCalls(2, 20.0)) << "the search does not move";
  sim.setMode(StandIn::Mode::kHang);
  const ros::WallTime hung = ros::WallTime::now();
  // ~move_timeout_s 0.5 and ~move_give_up_s 2 (search_node_io.test): aborted, move_failed.
  ASSERT_TRUE(client.waitForResult(ros::Duration(15.0))) << "the episode hangs with the server";
  const double took_s = (ros::WallTime::now() - hung).toSec();
  std::printf("ended %.2f s after the Move server hung: %s\n", took_s,
              client.getResult()->message.c_str());
  EXPECT_EQ(client.getState(), GoalState::ABORTED);
  EXPECT_EQ(client.getResult()->stop, "move_failed");
  sim.setMode(StandIn::Mode::kNormal);
  // The next goal is served.
  const int before = sim.calls();
  client.sendGoal(searchGoal("L", 3));
  EXPECT_TRUE(sim.waitForCalls(before + 2, 20.0)) << "no moves in the next goal";
  ASSERT_TRUE(client.waitForResult(ros::Duration(20.0)));
  EXPECT_EQ(client.getResult()->stop, "budget");
  sim.stopCamera();
}

TEST(SearchPassive, UsesEveryFreshViewWithoutAMoveServer) {
  // search_node_passive (namespace passive/) has ~move_service passive/absent: no server.
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(2);
  spinner.start();
  // TF with each view at its stamp: the cell of a view is decided by TF, not by how soon the
  // node hears of the camera's move.
  StandIn camera("passive", "passive_camera", false, true);
  SearchClient client(nh, "passive/search_node/search", true);
  Progress progress(nh, "passive/search_node/progress");
  Diagnostics diag(nh);
  ASSERT_TRUE(client.waitForServer(ros::Duration(20.0)));
  ASSERT_TRUE(camera.waitForSubscriber(10.0));
  const ros::Time goal_sent = ros::Time::now();
  client.sendGoal(searchGoal("L", 4));
  // The node waits ~move_wait_s for a Move server, then runs the episode passive: its
  // diagnostics say so before any view is sent.
  const auto passive = diag.waitFor(
      "/passive/search_node", goal_sent,
      [](const Diagnostics::Status& st) { return st.message == "running (passive)"; }, 20.0);
  ASSERT_TRUE(passive) << "the node never said it runs the episode passive";
  int skipped = Diagnostics::skips(*passive);
  // The camera moved by someone else: views from five cells, each used (a step) before the
  // next; each but the last sent again, the same bytes with a newer stamp: that copy is
  // skipped (the node's count of skipped views grows by one). The last view ends the episode.
  const std::vector<ape::Cell2> cells = {{0, 0}, {1, 0}, {1, 1}, {2, 1}, {3, 1}};
  for (size_t i = 0; i < cells.size(); ++i) {
    camera.moveTo(cells[i]);
    camera.publishView();
    ASSERT_TRUE(progress.waitFor([&](const EpisodeProgress& p) {
      return p.step == static_cast<int>(i);
    }, 20.0)) << "the view of cell " << i << " was not used";
    if (i + 1 == cells.size()) break;
    camera.publishView();
    const int now_skipped = diag.waitForSkipsBeyond("/passive/search_node", skipped, 20.0);
    ASSERT_EQ(now_skipped, skipped + 1) << "the copy of view " << i << " was not skipped";
    skipped = now_skipped;
  }
  ASSERT_TRUE(client.waitForResult(ros::Duration(20.0))) << "the passive episode does not end";
  EXPECT_EQ(client.getResult()->stop, "budget");
  EXPECT_EQ(client.getResult()->steps, 4);
  const auto all = progress.all();
  ASSERT_EQ(all.size(), cells.size());
  for (size_t i = 0; i < all.size(); ++i) {
    EXPECT_FALSE(all[i].active);
    EXPECT_EQ(all[i].cell_x, cells[i].x);
    EXPECT_EQ(all[i].cell_y, cells[i].y);
  }
}

// ------------------------------------------------------------------- pose_estimation_node

ape::BeliefHandOff sampleHandOff() {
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
  return h;
}

active_pose_estimation::BeliefArray toMsg(const ape::BeliefHandOff& h) {
  std_msgs::Header header;
  header.frame_id = "table";
  header.stamp = ros::Time::now();
  return ape_nodes::toBeliefArray(h, header);
}

/// Sends an EstimatePose goal with `belief`; the final state and message.
std::pair<GoalState, std::string> refusedGoal(PoseClient& client,
                                              const active_pose_estimation::BeliefArray& belief) {
  active_pose_estimation::EstimatePoseGoal g;
  g.belief = belief;
  client.sendGoal(g);
  if (!client.waitForResult(ros::Duration(5.0)))
    return {GoalState(GoalState::LOST), "no result"};
  return {client.getState(), client.getResult()->message};
}

const char* const kPoseNode = "/pose_estimation_node";
const char* const kTopicRefusal = "search/belief belief rejected";

/// The pose node is idle, in the episode it was in before (`episode`), according to its
/// diagnostics published after now: a refusal started nothing.
void expectStillIdle(Diagnostics& diag, const std::string& episode, const std::string& what) {
  const auto st = diag.after(kPoseNode, ros::Time::now(), 20.0);
  ASSERT_TRUE(st) << "no diagnostics of " << kPoseNode;
  EXPECT_EQ(st->message.rfind("idle", 0), 0u) << what << ": " << st->message;
  EXPECT_EQ(Diagnostics::value(*st, "episode"), episode) << what << " started an episode";
}

TEST(PoseNodeIo, RefusesBadBeliefsThenEstimatesFromAGoodOne) {
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(4);
  spinner.start();
  StandIn sim("", "camera_optical_frame", true);
  PoseClient client(nh, "pose_estimation_node/estimate", true);
  Diagnostics diag(nh);
  RosLog log(nh);
  auto belief_pub = nh.advertise<active_pose_estimation::BeliefArray>("search/belief", 2, true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(20.0)));
  ASSERT_TRUE(sim.waitForSubscriber(10.0));
  ASSERT_TRUE(log.waitConnected(kPoseNode, 20.0)) << "no /rosout of the pose node here";
  const auto idle = diag.after(kPoseNode, ros::Time(0), 20.0);
  ASSERT_TRUE(idle) << "no diagnostics of " << kPoseNode;
  const std::string idle_episode = Diagnostics::value(*idle, "episode");
  sim.startCamera();

  // Through the action: each bad belief aborts its goal with the field named; nothing moves.
  auto msg = toMsg(sampleHandOff());
  msg.particles[3].orientation = 9;
  auto r = refusedGoal(client, msg);
  EXPECT_EQ(r.first, GoalState::ABORTED);
  EXPECT_NE(r.second.find("orientation"), std::string::npos) << r.second;

  ape::BeliefHandOff off = sampleHandOff();
  for (auto& p : off.particles) p.pose.anchor = {kGrid.width + 3, 2};
  r = refusedGoal(client, toMsg(off));
  EXPECT_EQ(r.first, GoalState::ABORTED);
  EXPECT_NE(r.second.find("anchor"), std::string::npos) << r.second;

  msg = toMsg(sampleHandOff());
  msg.particles.resize(1000000, msg.particles[0]);
  r = refusedGoal(client, msg);
  EXPECT_EQ(r.first, GoalState::ABORTED);
  EXPECT_NE(r.second.find("at most"), std::string::npos) << r.second;

  msg = toMsg(sampleHandOff());
  msg.particles[0].weight = std::numeric_limits<double>::quiet_NaN();
  r = refusedGoal(client, msg);
  EXPECT_EQ(r.first, GoalState::ABORTED);
  EXPECT_NE(r.second.find("weight"), std::string::npos) << r.second;
  expectStillIdle(diag, idle_episode, "a refused goal");
  EXPECT_EQ(sim.calls(), 0);
  EXPECT_TRUE(nodeAlive("/pose_estimation_node"));

  // On search/belief (~start_on_belief): a bad one is refused (the node logs it, naming the
  // field) and the node waits for the next; a good one starts an episode, which moves the camera.
  const int refusals = log.count(kPoseNode, kTopicRefusal);
  belief_pub.publish(toMsg(off));
  ASSERT_TRUE(log.waitForCount(kPoseNode, kTopicRefusal, refusals + 1, 20.0))
      << "the bad belief on search/belief was not refused";
  EXPECT_NE(log.last(kPoseNode, kTopicRefusal).find("anchor"), std::string::npos)
      << log.last(kPoseNode, kTopicRefusal);
  expectStillIdle(diag, idle_episode, "a refused search/belief");
  EXPECT_EQ(sim.calls(), 0);
  belief_pub.publish(toMsg(sampleHandOff()));
  EXPECT_TRUE(sim.waitForCalls(2, 10.0)) << "no moves after a good search/belief";
  expectBlindToTheTruth("/pose_estimation_node", "/camera/depth/points");

  // A goal takes over from the topic's episode, and is served.
  active_pose_estimation::EstimatePoseGoal g;
  g.belief = toMsg(sampleHandOff());
  g.max_steps = 3;
  const int before = sim.calls();
  client.sendGoal(g);
  ASSERT_TRUE(client.waitForResult(ros::Duration(20.0)));
  EXPECT_GE(sim.calls(), before + 1);
  EXPECT_GE(client.getResult()->steps, 1);
  // Its own episode's end, not the cancelled topic episode's.
  EXPECT_NE(client.getResult()->stop, "error") << client.getResult()->message;
  EXPECT_NE(client.getResult()->stop, "cancelled") << client.getResult()->message;
  EXPECT_NE(client.getState(), GoalState::PREEMPTED) << client.getResult()->message;
  sim.stopCamera();
  EXPECT_TRUE(nodeAlive("/pose_estimation_node"));
}

TEST(PoseNodeIo, RefusesAnotherGridAndAnUnknownObjectAndIgnoresASecondBelief) {
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(4);
  spinner.start();
  StandIn sim("", "camera_optical_frame", true);
  PoseClient client(nh, "pose_estimation_node/estimate", true);
  Progress progress(nh, "pose_estimation_node/progress");
  Diagnostics diag(nh);
  RosLog log(nh);
  auto belief_pub = nh.advertise<active_pose_estimation::BeliefArray>("search/belief", 2, true);
  ASSERT_TRUE(client.waitForServer(ros::Duration(20.0)));
  ASSERT_TRUE(sim.waitForSubscriber(10.0));
  ASSERT_TRUE(log.waitConnected(kPoseNode, 20.0)) << "no /rosout of the pose node here";
  const auto idle = diag.after(kPoseNode, ros::Time(0), 20.0);
  ASSERT_TRUE(idle) << "no diagnostics of " << kPoseNode;
  const std::string idle_episode = Diagnostics::value(*idle, "episode");
  sim.startCamera();

  // A belief built on another grid (size, or cell size), and one of an object the library
  // does not have: refused by goal with the field named, ignored on the topic; nothing moves.
  ape::BeliefHandOff small = sampleHandOff();
  small.grid.width = small.grid.height = 10;
  small.map = ape::Grid2D(10, 10);
  for (auto& p : small.particles) p.pose.anchor = {2, 2};
  ape::BeliefHandOff coarse = sampleHandOff();
  coarse.grid.cell_size_m = 0.03;
  ape::BeliefHandOff unknown = sampleHandOff();
  unknown.object = "Q";
  for (auto& p : unknown.particles) p.pose.object = "Q";
  // Each belief on the topic is waited for until the node has logged its refusal (its queue
  // holds one); then its diagnostics say it is still idle, in the same episode.
  const int calls0 = sim.calls();
  for (const auto& [h, field] : {std::pair{small, "grid"}, std::pair{coarse, "grid"},
                                 std::pair{unknown, "object"}}) {
    const auto r = refusedGoal(client, toMsg(h));
    EXPECT_EQ(r.first, GoalState::ABORTED) << field;
    EXPECT_NE(r.second.find(field), std::string::npos) << r.second;
    const int refusals = log.count(kPoseNode, kTopicRefusal);
    belief_pub.publish(toMsg(h));
    ASSERT_TRUE(log.waitForCount(kPoseNode, kTopicRefusal, refusals + 1, 20.0))
        << "a belief of another " << field << " on search/belief was not refused";
    EXPECT_NE(log.last(kPoseNode, kTopicRefusal).find(field), std::string::npos)
        << log.last(kPoseNode, kTopicRefusal);
  }
  expectStillIdle(diag, idle_episode, "a refused belief");
  EXPECT_EQ(sim.calls(), calls0) << "a refused belief moved the camera";
  EXPECT_TRUE(nodeAlive("/pose_estimation_node"));

  // A good belief starts an episode; a second one while it runs is ignored: the episode goes
  // on (same episode number, not cancelled) and no new one starts.
  belief_pub.publish(toMsg(sampleHandOff()));
  ASSERT_TRUE(sim.waitForCalls(calls0 + 2, 10.0)) << "no moves after a good search/belief";
  ASSERT_TRUE(progress.waitFor([](const EpisodeProgress& p) { return p.step >= 1; }, 5.0));
  const uint32_t episode = progress.all().back().episode;
  ape::BeliefHandOff second = sampleHandOff();
  second.object = "T";
  for (auto& p : second.particles) p.pose.object = "T";
  const size_t seen = progress.size();
  belief_pub.publish(toMsg(second));
  const int calls1 = sim.calls();
  EXPECT_TRUE(sim.waitForCalls(calls1 + 2, 10.0)) << "the episode stopped at a second belief";
  const auto all = progress.all();
  ASSERT_GT(all.size(), seen);
  for (size_t i = seen; i < all.size(); ++i) {
    EXPECT_EQ(all[i].episode, episode) << "a second belief started another episode";
    EXPECT_NE(all[i].stop, "cancelled");
  }
  sim.stopCamera();
  EXPECT_TRUE(nodeAlive("/pose_estimation_node"));
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_node_io");
  return RUN_ALL_TESTS();
}
