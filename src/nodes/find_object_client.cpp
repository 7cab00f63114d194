// find_object_client: sends one find_object goal and prints what comes back: each step's
// feedback as it arrives, the result, and, when a simulator publishes sim/ground_truth, the
// estimate next to the truth. Used by scripts/demo; a template for a robot's own client.
//
//   rosrun active_pose_estimation find_object_client --object L [--seed 3] [--observation binary]
//
// Ctrl-C cancels the goal (and waits up to 5 s for its answer). Exit code: 0 the goal
// succeeded (and, with a ground truth, its cells equal the truth and the pose is within the
// tolerances), 1 it failed or the estimate is wrong, 2 no server or no result in time,
// 130 interrupted.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <mutex>
#include <string>

#include <actionlib/client/simple_action_client.h>
#include <ros/ros.h>

#include "active_pose_estimation/FindObjectAction.h"
#include "active_pose_estimation/GroundTruth.h"
#include "active_pose_estimation/config/configuration.h"
#include "active_pose_estimation/core/object_library.h"
#include "active_pose_estimation/nodes/estimate_check.h"
#include "active_pose_estimation/nodes/node_params.h"

namespace {

volatile std::sig_atomic_t g_interrupted = 0;
void onSignal(int) {
  g_interrupted = 1;
}

using Client = actionlib::SimpleActionClient<active_pose_estimation::FindObjectAction>;

void printProgress(const active_pose_estimation::EpisodeProgress& p, double t) {
  std::printf(
      "[%7.2f s] %-6s %s step %3d/%d cell (%2d, %2d)  top share %.3f (%u distinct)  "
      "entropy %5.2f bit  planning %7.2f ms%s%s\n",
      t, p.phase.c_str(), p.active ? "" : "(passive)", p.step, p.max_steps, p.cell_x, p.cell_y,
      p.top_share, p.distinct, p.entropy_bits, p.planning_ms, p.stop.empty() ? "" : "  -> ",
      p.stop.c_str());
  std::fflush(stdout);
}

const char* stopInWords(const std::string& stop) {
  if (stop == "terminal") return "its terminal rule";
  if (stop == "settled") return "its settle rule (the views changed nothing any more)";
  if (stop == "budget") return "the step budget (not its terminal rule)";
  if (stop == "move_failed") return "a move that failed";
  if (stop == "cancelled") return "a cancel";
  if (stop == "error") return "an error";
  if (stop == "refuted") return "an object of the target's colour and another shape";
  return "-";
}

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "find_object_client",
            ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
  CLI::App app{"Sends one find_object goal and prints its feedback and result"};
  active_pose_estimation::FindObjectGoal goal;
  std::string action = "find_object", config_file, objects_file;
  double server_wait_s = 60.0, timeout_s = 600.0, truth_wait_s = 2.0;
  double translation_tolerance_m = 0.005, rotation_tolerance_rad = 0.05;
  int max_search = 0, max_pose = 0;
  uint64_t seed = 0;
  app.add_option("--object", goal.object, "the object to find (a name in the object library)")
      ->required();
  app.add_option("--observation", goal.observation, "grid | binary (default: the nodes')");
  app.add_option("--max-search-steps", max_search, "search step budget; 0: the nodes'")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-pose-steps", max_pose, "pose step budget; 0: the nodes'")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--seed", seed, "seed of both phases; 0: the nodes' own");
  app.add_option("--action", action, "the action's name")->capture_default_str();
  app.add_option("--server-wait-s", server_wait_s, "wait this long for the action server")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--timeout-s", timeout_s, "cancel the goal after this long")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--truth-wait-s", truth_wait_s, "wait this long for sim/ground_truth")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--config", config_file, "the configuration (its grid's cell size)");
  app.add_option("--objects", objects_file, "the object library (to compare with the truth)");
  app.add_option("--translation-tolerance-m", translation_tolerance_m)->capture_default_str();
  app.add_option("--rotation-tolerance-rad", rotation_tolerance_rad)->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  goal.max_search_steps = max_search;
  goal.max_pose_steps = max_pose;
  goal.seed = seed;
  std::signal(SIGINT, onSignal);
  std::signal(SIGTERM, onSignal);

  ape::ObjectLibrary library;
  double cell_size_m = 0.0;
  try {
    library = ape::ObjectLibrary::loadFile(
        ape_nodes::resolveConfigPath("objects", objects_file, "config/objects.yaml"));
    cell_size_m = ape::loadConfigurationFile(
                      ape_nodes::resolveConfigPath("config", config_file, "config/ape.yaml"))
                      .shared.grid.cell_size_m;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "find_object_client: %s\n", e.what());
    return 2;
  }

  ros::NodeHandle nh;
  std::mutex mutex;
  active_pose_estimation::GroundTruth::ConstPtr truth;
  ros::Subscriber truth_sub = nh.subscribe<active_pose_estimation::GroundTruth>(
      "sim/ground_truth", 1, [&](const active_pose_estimation::GroundTruth::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        truth = m;
      });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  Client client(nh, action, true);
  const ros::WallTime start = ros::WallTime::now();
  std::printf("find_object_client: waiting for %s\n", nh.resolveName(action).c_str());
  std::fflush(stdout);
  // Wall-clock waits throughout: with /use_sim_time (a bag played with --clock) ROS time stands
  // still until the clock starts.
  while (!client.isServerConnected()) {
    ros::WallDuration(0.1).sleep();
    if (g_interrupted || !ros::ok()) return 130;
    if ((ros::WallTime::now() - start).toSec() > server_wait_s) {
      std::printf("find_object_client: no %s server within %.0f s\n", action.c_str(),
                  server_wait_s);
      return 2;
    }
  }
  const ros::WallTime sent = ros::WallTime::now();
  std::printf("find_object_client: goal: find '%s'%s%s\n", goal.object.c_str(),
              seed ? (", seed " + std::to_string(seed)).c_str() : "",
              goal.observation.empty() ? "" : (", " + goal.observation + " observations").c_str());
  std::fflush(stdout);
  client.sendGoal(goal, Client::SimpleDoneCallback(), Client::SimpleActiveCallback(),
                  [&](const active_pose_estimation::FindObjectFeedbackConstPtr& f) {
                    printProgress(f->progress, (ros::WallTime::now() - sent).toSec());
                  });
  bool interrupted = false, timed_out = false;
  ros::WallTime cancelled;
  while (!client.getState().isDone()) {
    if ((g_interrupted && !interrupted) ||
        (!timed_out && !interrupted && (ros::WallTime::now() - sent).toSec() > timeout_s)) {
      interrupted = g_interrupted;
      timed_out = !interrupted;
      if (interrupted)
        std::printf("find_object_client: interrupted; cancelling the goal\n");
      else
        std::printf("find_object_client: no result within %.0f s; cancelling the goal\n",
                    timeout_s);
      std::fflush(stdout);
      client.cancelGoal();
      cancelled = ros::WallTime::now();
    }
    if ((interrupted || timed_out) && (ros::WallTime::now() - cancelled).toSec() > 5.0) break;
    ros::WallDuration(0.02).sleep();
  }
  const double wall_s = (ros::WallTime::now() - sent).toSec();
  if (!client.getState().isDone()) {
    std::printf("find_object_client: no answer from the server\n");
    return interrupted ? 130 : 2;
  }
  const auto result = client.getResult();
  std::printf("find_object_client: %s after %.2f s: %s\n", client.getState().toString().c_str(),
              wall_s, result->message.c_str());
  std::printf("  search: %d steps, ended by %s\n", result->search_steps,
              stopInWords(result->search_stop));
  if (!result->pose_stop.empty())
    std::printf("  pose:   %d steps, ended by %s\n", result->pose_steps,
                stopInWords(result->pose_stop));
  int code = result->success ? 0 : 1;
  if (!result->cells.voxel_x.empty()) {
    const auto& p = result->pose.pose;
    std::printf(
        "  estimate: %s anchor (%d, %d) orientation %d, at (%.4f, %.4f, %.4f) m in %s, "
        "confidence %.3f\n",
        result->cells.object.c_str(), result->cells.anchor_x, result->cells.anchor_y,
        result->cells.orientation, p.position.x, p.position.y, p.position.z,
        result->pose.header.frame_id.c_str(), result->confidence);
    // The truth, when a simulator publishes one (a real robot has none).
    const ros::WallTime wait_end = ros::WallTime::now() + ros::WallDuration(truth_wait_s);
    active_pose_estimation::GroundTruth::ConstPtr t;
    while (ros::WallTime::now() < wait_end) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        t = truth;
      }
      if (t) break;
      ros::WallDuration(0.05).sleep();
    }
    if (t) {
      try {
        const auto c =
            ape_nodes::checkEstimate(result->cells, result->pose, *t, library, cell_size_m);
        const bool ok = ape_nodes::endToEndSucceeded(
            *result, c, ape::SuccessRule{translation_tolerance_m, rotation_tolerance_rad});
        std::printf("  against sim/ground_truth: %s\n  %s\n", ok ? "EQUAL" : "WRONG",
                    c.text.c_str());
        if (!ok) code = 1;
      } catch (const std::exception& e) {
        std::printf("  cannot compare with sim/ground_truth: %s\n", e.what());
        code = 1;
      }
    } else {
      std::printf("  (no sim/ground_truth to compare with)\n");
    }
  }
  std::printf("result: %s\n", code == 0 ? "SUCCESS" : "FAILURE");
  std::fflush(stdout);
  if (interrupted) return 130;
  if (timed_out) return 2;
  return code;
}
