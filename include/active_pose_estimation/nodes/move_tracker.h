// What an active estimator knows about its camera between a move request and the views that
// show where the move went: the one state of EstimatorNode's move handling (README "ROS",
// doc/design.md section 10). No ROS in here: times are seconds on any monotonic clock, so the
// rules are tested without a roscore (test/ros/test_move_tracker.cpp).
//
//   settled    no move is outstanding: every view is used where it was taken
//   awaiting   a move answered with its cell: views of that cell are used; a view of another
//              cell is waited on (views in flight) ...
//   mismatch   ... since the first such view, for resync_s, then believed: the episode goes
//              on from where the camera really is (a simulator that restarted, an arm moved
//              by hand)
//   failed     the last move call did not go through: a view of the cell the move would
//              reach means it went through after all; a view of the cell it starts from has
//              the move retried, at most once per retry_period_s, until it has failed for
//              give_up_s; a view of any other cell is believed
#pragma once

#include <string>

#include "active_pose_estimation/core/grid.h"

namespace ape_nodes {

class MoveTracker {
 public:
  struct Timeouts {
    double resync_s = 2.0;        ///< believe a view of an unexpected cell after this
    double give_up_s = 30.0;      ///< end the episode when moves fail this long
    double retry_period_s = 0.5;  ///< retry a failed move at most this often
  };
  enum class State { kSettled, kAwaiting, kMismatch, kFailed };
  /// What to do with a view.
  enum class Verdict {
    kUse,     ///< it shows what the model expects: update with it
    kResync,  ///< the camera is elsewhere: update with it from where it is
    kWait,    ///< skip it: a view of the expected cell may still come, or no retry is due
    kRetry,   ///< skip it, and call the failed move again (then moved() or failed())
    kGiveUp,  ///< moves have failed for longer than give_up_s: end the episode
  };

  MoveTracker() = default;
  explicit MoveTracker(const Timeouts& timeouts) : timeouts_(timeouts) {}

  /// A new episode: settled, nothing outstanding.
  void reset();
  /// A view of `view_cell` while the model is at `model_cell` and waits for `pending` (the
  /// action it chose, -1 for none) to be carried out, at `now_s`.
  Verdict onView(ape::Cell2 view_cell, ape::Cell2 model_cell, int pending, double now_s);
  /// A move call is about to be made (a first call or a retry).
  void requested(double now_s) { last_request_s_ = now_s; }
  /// The move went through: views should show `answered`.
  void moved(ape::Cell2 answered);
  /// The move call did not go through (`why`). False when moves have now failed for longer
  /// than give_up_s (the episode ends).
  bool failed(const std::string& why, double now_s);

  State state() const { return state_; }
  ape::Cell2 expected() const { return expected_; }
  const std::string& lastError() const { return last_error_; }
  const Timeouts& timeouts() const { return timeouts_; }

 private:
  Timeouts timeouts_;
  State state_ = State::kSettled;
  ape::Cell2 expected_;         ///< awaiting, mismatch: the cell the move answered
  double since_s_ = 0.0;        ///< mismatch: the first view of another cell; failed: the first failure
  double last_request_s_ = -1e300;
  std::string last_error_;      ///< failed: why the last call did not go through
};

const char* toString(MoveTracker::State s);

}  // namespace ape_nodes
