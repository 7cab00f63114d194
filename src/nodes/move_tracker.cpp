#include "active_pose_estimation/nodes/move_tracker.h"

#include "active_pose_estimation/core/grid_moves.h"

namespace ape_nodes {

void MoveTracker::reset() {
  state_ = State::kSettled;
  last_error_.clear();
  last_request_s_ = -1e300;
}

MoveTracker::Verdict MoveTracker::onView(ape::Cell2 view_cell, ape::Cell2 model_cell, int pending,
                                         double now_s) {
  switch (state_) {
    case State::kSettled:
      return Verdict::kUse;
    case State::kFailed:
      if (pending < 0 || view_cell == ape::moveCell(model_cell, pending)) {
        state_ = State::kSettled;  // it went through after all (or nothing waits for it)
        return Verdict::kUse;
      }
      if (view_cell == model_cell) {
        if (now_s - since_s_ > timeouts_.give_up_s) return Verdict::kGiveUp;
        return now_s - last_request_s_ < timeouts_.retry_period_s ? Verdict::kWait
                                                                   : Verdict::kRetry;
      }
      state_ = State::kSettled;  // somewhere else than the move starts from
      return Verdict::kResync;
    case State::kAwaiting:
    case State::kMismatch:
      if (view_cell == expected_) {
        state_ = State::kSettled;
        return Verdict::kUse;
      }
      if (state_ == State::kAwaiting) {
        state_ = State::kMismatch;
        since_s_ = now_s;
      }
      if (now_s - since_s_ < timeouts_.resync_s) return Verdict::kWait;
      state_ = State::kSettled;
      return Verdict::kResync;
  }
  return Verdict::kUse;
}

void MoveTracker::moved(ape::Cell2 answered) {
  state_ = State::kAwaiting;
  expected_ = answered;
}

bool MoveTracker::failed(const std::string& why, double now_s) {
  if (state_ != State::kFailed) since_s_ = now_s;
  state_ = State::kFailed;
  last_error_ = why;
  return now_s - since_s_ <= timeouts_.give_up_s;
}

const char* toString(MoveTracker::State s) {
  switch (s) {
    case MoveTracker::State::kSettled: return "settled";
    case MoveTracker::State::kAwaiting: return "awaiting";
    case MoveTracker::State::kMismatch: return "mismatch";
    case MoveTracker::State::kFailed: return "failed";
  }
  return "?";
}

}  // namespace ape_nodes
