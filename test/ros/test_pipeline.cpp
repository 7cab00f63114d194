// rostest of the whole pipeline through its action (test/ros/pipeline_*.test): sim_node +
// robot_state_publisher + search_node + pose_estimation_node + find_object_node, started
// without a goal. The test sends find_object goals and checks each result against
// sim/ground_truth: both phases ended by their terminal rules (a result with a phase that spent
// its budget is no success), the estimated cells equal the true voxels, the refined pose within
// tolerance.
//
// Parameters (the .test's):
//   ~object (string)            the target's name
//   ~goals (int, 1)             goals in a row
//   ~reset (bool, false)        before each goal, sim/reset with an empty scene and seed
//                               ~reset_seed + k (the current scene, redrawn)
//   ~min_successes (int, goals) results whose cells must equal the truth
//   ~cancel (bool, false)       then: a goal cancelled mid-search must end PREEMPTED, the search
//                               stopped by the cancel (its own answer, waited for; the launch
//                               gives find_object_node a generous ~cancel_timeout_s, so that no
//                               wall-clock bound decides it), and one more goal must succeed
//   ~kill_sim_at_step (int, 0)  > 0: during the first goal, SIGKILL sim_node (the launch respawns
//                               it, the camera back at its start cell) once the search has
//                               made this many steps; the goal must still succeed
//   ~timeout_s (double, 100)    per goal
//   ~translation_tolerance_m (0.005), ~rotation_tolerance_rad (0.05)
#include <atomic>
#include <mutex>
#include <string>

#include <signal.h>

#include <actionlib/client/simple_action_client.h>
#include <gtest/gtest.h>
#include <ros/network.h>
#include <ros/ros.h>
#include <xmlrpcpp/XmlRpcClient.h>

#include "active_pose_estimation/FindObjectAction.h"
#include "active_pose_estimation/GroundTruth.h"
#include "active_pose_estimation/Reset.h"
#include "active_pose_estimation/config/configuration.h"
#include "active_pose_estimation/nodes/estimate_check.h"
#include "test_params.h"
#include "active_pose_estimation/nodes/node_params.h"

namespace {

using active_pose_estimation::GroundTruth;
using Client = actionlib::SimpleActionClient<active_pose_estimation::FindObjectAction>;

using ape_test::param;

/// The latest sim/ground_truth and how many have arrived.
class Truth {
 public:
  explicit Truth(ros::NodeHandle& nh)
      : sub_(nh.subscribe<GroundTruth>("sim/ground_truth", 1, [this](const GroundTruth::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          latest_ = m;
          ++count_;
        })) {}
  int count() {
    std::lock_guard<std::mutex> lock(mutex_);
    return count_;
  }
  GroundTruth::ConstPtr latest() {
    std::lock_guard<std::mutex> lock(mutex_);
    return latest_;
  }
  /// Waits until more than `seen` have arrived.
  bool waitBeyond(int seen, double timeout_s) {
    const ros::WallTime end = ros::WallTime::now() + ros::WallDuration(timeout_s);
    while (ros::ok() && ros::WallTime::now() < end && count() <= seen)
      ros::WallDuration(0.01).sleep();
    return count() > seen;
  }

 private:
  std::mutex mutex_;
  GroundTruth::ConstPtr latest_;
  int count_ = 0;
  ros::Subscriber sub_;
};

struct Fixture {
  ros::NodeHandle nh;
  Truth truth{nh};
  Client client{nh, "find_object", true};
  ape::ObjectLibrary library =
      ape::ObjectLibrary::loadFile(ape_nodes::packageDirectory() + "/config/objects.yaml");
  double cell_size_m =
      ape::loadConfigurationFile(ape_nodes::packageDirectory() + "/config/ape.yaml")
          .shared.grid.cell_size_m;
};

/// Redraws the current scene with `seed` and waits for its ground truth.
void resetScene(Fixture& f, uint64_t seed) {
  const int seen = f.truth.count();
  active_pose_estimation::Reset srv;
  srv.request.scene = "";
  srv.request.seed = seed;
  ASSERT_TRUE(ros::service::waitForService("sim/reset", 10000));
  ASSERT_TRUE(ros::service::call("sim/reset", srv));
  ASSERT_TRUE(srv.response.success) << srv.response.message;
  ASSERT_TRUE(f.truth.waitBeyond(seen, 5.0)) << "no ground truth after sim/reset";
}

/// The process id of a node of this graph (its slave API's getPid); -1 if not found.
int nodePid(const std::string& node) {
  XmlRpc::XmlRpcValue args, result, payload;
  args[0] = ros::this_node::getName();
  args[1] = node;
  if (!ros::master::execute("lookupNode", args, result, payload, true)) return -1;
  std::string host;
  uint32_t port = 0;
  if (!ros::network::splitURI(static_cast<std::string>(payload), host, port)) return -1;
  XmlRpc::XmlRpcClient client(host.c_str(), static_cast<int>(port), "/");
  XmlRpc::XmlRpcValue pid_args, pid_result;
  pid_args[0] = ros::this_node::getName();
  if (!client.execute("getPid", pid_args, pid_result) || pid_result.getType() != XmlRpc::XmlRpcValue::TypeArray ||
      pid_result.size() < 3)
    return -1;
  return static_cast<int>(pid_result[2]);
}

/// Sends a goal and checks its result; true when both phases ended by their terminal rules
/// (not by spending their budgets), the cells equal the truth and the pose is within tolerance.
/// With kill_at_step > 0, sim_node is killed once the search has made that many steps.
bool runGoal(Fixture& f, const std::string& object, uint64_t seed, double timeout_s,
             int kill_at_step = 0) {
  active_pose_estimation::FindObjectGoal goal;
  goal.object = object;
  goal.seed = seed;
  const ros::WallTime start = ros::WallTime::now();
  std::atomic<int> search_step{0};
  f.client.sendGoal(goal, Client::SimpleDoneCallback(), Client::SimpleActiveCallback(),
                    [&](const active_pose_estimation::FindObjectFeedbackConstPtr& fb) {
                      if (fb->progress.phase == "search") search_step = fb->progress.step;
                    });
  if (kill_at_step > 0) {
    const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(timeout_s);
    while (ros::ok() && search_step < kill_at_step && ros::WallTime::now() < until &&
           !f.client.getState().isDone())
      ros::WallDuration(0.005).sleep();
    EXPECT_GE(search_step.load(), kill_at_step) << "the search ended before the kill";
    std::printf("killing sim_node at search step %d\n", search_step.load());
    // SIGKILL: no clean shutdown, as in a crash; roslaunch respawns it. The pid is this
    // graph's sim_node's own (asked through its XML-RPC API), not any process of that name.
    const int pid = nodePid("/sim_node");
    EXPECT_GT(pid, 0) << "no pid of /sim_node";
    if (pid <= 0) return false;
    EXPECT_EQ(::kill(pid, SIGKILL), 0);
  }
  EXPECT_TRUE(f.client.waitForResult(ros::Duration(timeout_s))) << "no result in time";
  const auto state = f.client.getState();
  const auto r = f.client.getResult();
  const GroundTruth::ConstPtr truth = f.truth.latest();
  if (!r || !truth) {
    ADD_FAILURE() << "no result or no ground truth";
    return false;
  }
  std::printf("goal %s seed %llu: %s in %.2f s: %s (search %d steps %s, pose %d steps %s, "
              "confidence %.3f)\n",
              object.c_str(), static_cast<unsigned long long>(seed), state.toString().c_str(),
              (ros::WallTime::now() - start).toSec(), r->message.c_str(), r->search_steps,
              r->search_stop.c_str(), r->pose_steps, r->pose_stop.c_str(), r->confidence);
  // The one success rule (hierarchy/success.h): both phases ended by their terminal rules
  // (a phase that spent its whole budget may still hand on the right estimate: that is not the
  // pipeline working), the voxels are the truth's, the pose within the tolerances.
  const ape::SuccessRule rule{param("translation_tolerance_m", 0.005),
                              param("rotation_tolerance_rad", 0.05)};
  const auto check = ape_nodes::checkEstimate(r->cells, r->pose, *truth, f.library, f.cell_size_m);
  std::printf("  %s\n", check.text.c_str());
  if (!ape_nodes::endToEndSucceeded(*r, check, rule)) {
    std::printf("  not a success: search stop '%s', pose stop '%s' (both must be 'terminal' or 'settled'), "
                "%s\n",
                r->search_stop.c_str(), r->pose_stop.c_str(),
                check.within(rule) ? "the estimate is right" : "the estimate is wrong");
    return false;
  }
  // A success by the rule is one that the action reports as such.
  EXPECT_TRUE(r->success) << r->message;
  EXPECT_EQ(state, actionlib::SimpleClientGoalState::SUCCEEDED);
  EXPECT_EQ(r->pose.header.frame_id, "table");
  EXPECT_GT(r->confidence, 0.0);
  EXPECT_LE(r->confidence, 1.0);
  return r->success;
}

TEST(Pipeline, GoalsThroughTheActionMatchTheGroundTruth) {
  ros::AsyncSpinner spinner(2);
  spinner.start();
  Fixture f;
  ASSERT_TRUE(f.client.waitForServer(ros::Duration(30.0))) << "no find_object server";
  ASSERT_TRUE(f.truth.waitBeyond(0, 10.0)) << "no sim/ground_truth";
  const std::string object = param<std::string>("object", "");
  ASSERT_FALSE(object.empty()) << "~object must be set";
  const int goals = param("goals", 1);
  const bool reset = param("reset", false);
  const int reset_seed = param("reset_seed", 1);
  const double timeout_s = param("timeout_s", 100.0);
  int equal = 0;
  for (int k = 0; k < goals && ros::ok(); ++k) {
    if (reset) {
      resetScene(f, static_cast<uint64_t>(reset_seed + k));
      if (HasFatalFailure()) return;
    }
    if (runGoal(f, object, static_cast<uint64_t>(1000 + k), timeout_s,
                k == 0 ? param("kill_sim_at_step", 0) : 0))
      ++equal;
  }
  std::printf("%d of %d goals ended both phases by their terminal rules with the true pose\n",
              equal, goals);
  testing::Test::RecordProperty("results_equal_to_truth", equal);
  EXPECT_GE(equal, param("min_successes", goals));

  if (!param("cancel", false)) return;
  // A goal cancelled mid-search ends at once, and the next goal still succeeds. (The scene is
  // redrawn first: the camera starts from its start cell, not beside the last target.)
  if (reset) resetScene(f, static_cast<uint64_t>(reset_seed + goals));
  active_pose_estimation::FindObjectGoal goal;
  goal.object = object;
  goal.seed = 77;
  std::mutex mutex;
  int steps_seen = 0;
  f.client.sendGoal(goal, Client::SimpleDoneCallback(), Client::SimpleActiveCallback(),
                    [&](const active_pose_estimation::FindObjectFeedbackConstPtr& fb) {
                      std::lock_guard<std::mutex> lock(mutex);
                      if (fb->progress.phase == "search") steps_seen = fb->progress.step;
                    });
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(30.0);
  while (ros::WallTime::now() < until) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (steps_seen >= 2) break;
    }
    ros::WallDuration(0.005).sleep();
  }
  ASSERT_GE(steps_seen, 2) << "the search made no progress to cancel";
  int steps_at_cancel = 0;
  {
    std::lock_guard<std::mutex> lock(mutex);
    steps_at_cancel = steps_seen;
  }
  const ros::WallTime cancelled = ros::WallTime::now();
  f.client.cancelGoal();
  // The answer is the event: waited for generously (beyond find_object_node's
  // ~cancel_timeout_s), and its time only reported -- a loaded machine decides that, not the
  // pipeline. What must hold: the search ended by the cancel itself (not by its budget, its
  // terminal rule or find_object_node giving up on it), and the pose phase never started.
  ASSERT_TRUE(f.client.waitForResult(ros::Duration(param("cancel_wait_s", 120.0))))
      << "no answer to the cancel";
  const double took_s = (ros::WallTime::now() - cancelled).toSec();
  const auto cr = f.client.getResult();
  std::printf("cancel answered in %.3f s: %s, %s (search steps %d, %d seen at the cancel)\n",
              took_s, f.client.getState().toString().c_str(), cr->message.c_str(),
              cr->search_steps, steps_at_cancel);
  testing::Test::RecordProperty("cancel_answer_ms", static_cast<int>(took_s * 1e3));
  EXPECT_EQ(f.client.getState(), actionlib::SimpleClientGoalState::PREEMPTED);
  EXPECT_FALSE(cr->success);
  EXPECT_EQ(cr->search_stop, "cancelled") << cr->message;
  EXPECT_GE(cr->search_steps, steps_at_cancel);
  EXPECT_EQ(cr->pose_steps, 0) << "the pose phase ran after the cancel";
  EXPECT_EQ(cr->pose_stop, "") << "the pose phase ran after the cancel";
  if (reset) resetScene(f, static_cast<uint64_t>(reset_seed + goals + 1));
  EXPECT_TRUE(runGoal(f, object, 5000, timeout_s)) << "the goal after a cancel failed";

}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_pipeline");
  return RUN_ALL_TESTS();
}
