// EstimatorNode's move handling (nodes/move_tracker.h), without a roscore: which views are
// used, waited on, believed elsewhere, and when a failed move is retried or given up.
#include <gtest/gtest.h>

#include "active_pose_estimation/core/grid_moves.h"
#include "active_pose_estimation/nodes/move_tracker.h"

namespace ape_nodes {
namespace {

using State = MoveTracker::State;
using Verdict = MoveTracker::Verdict;
using ape::Cell2;

MoveTracker tracker() {
  MoveTracker::Timeouts t;
  t.resync_s = 2.0;
  t.give_up_s = 30.0;
  t.retry_period_s = 0.5;
  return MoveTracker(t);
}

TEST(MoveTracker, ASettledCameraUsesEveryView) {
  MoveTracker m = tracker();
  EXPECT_EQ(m.state(), State::kSettled);
  EXPECT_EQ(m.onView(Cell2{3, 3}, Cell2{3, 3}, -1, 0.0), Verdict::kUse);
  EXPECT_EQ(m.onView(Cell2{9, 1}, Cell2{3, 3}, ape::kEast, 1.0), Verdict::kUse);
}

TEST(MoveTracker, AViewOfAnotherCellThanTheMoveAnsweredIsWaitedOnThenBelieved) {
  MoveTracker m = tracker();
  m.requested(10.0);
  m.moved(Cell2{4, 3});
  EXPECT_EQ(m.state(), State::kAwaiting);
  // A view of the old cell still in flight: wait (the clock of the wait starts here).
  EXPECT_EQ(m.onView(Cell2{3, 3}, Cell2{4, 3}, -1, 10.1), Verdict::kWait);
  EXPECT_EQ(m.state(), State::kMismatch);
  EXPECT_EQ(m.onView(Cell2{3, 3}, Cell2{4, 3}, -1, 12.0), Verdict::kWait);
  // Past resync_s since the first such view: believed.
  EXPECT_EQ(m.onView(Cell2{3, 3}, Cell2{4, 3}, -1, 12.2), Verdict::kResync);
  EXPECT_EQ(m.state(), State::kSettled);
  // The expected cell ends the wait at once.
  m.moved(Cell2{5, 3});
  EXPECT_EQ(m.onView(Cell2{4, 3}, Cell2{5, 3}, -1, 20.0), Verdict::kWait);
  EXPECT_EQ(m.onView(Cell2{5, 3}, Cell2{5, 3}, -1, 20.1), Verdict::kUse);
  EXPECT_EQ(m.state(), State::kSettled);
  // A new move starts its own wait: the first mismatch of the earlier one does not count.
  m.moved(Cell2{6, 3});
  EXPECT_EQ(m.onView(Cell2{5, 3}, Cell2{6, 3}, -1, 21.9), Verdict::kWait);
  EXPECT_EQ(m.onView(Cell2{5, 3}, Cell2{6, 3}, -1, 23.0), Verdict::kWait);
}

TEST(MoveTracker, AFailedMoveIsRetriedFromItsStartAtMostOncePerPeriodThenGivenUp) {
  MoveTracker m = tracker();
  const Cell2 at{7, 7};
  m.requested(100.0);
  EXPECT_TRUE(m.failed("timeout", 100.0));
  EXPECT_EQ(m.state(), State::kFailed);
  EXPECT_EQ(m.lastError(), "timeout");
  EXPECT_EQ(m.onView(at, at, ape::kNorth, 100.2), Verdict::kWait) << "not before the period";
  EXPECT_EQ(m.onView(at, at, ape::kNorth, 100.6), Verdict::kRetry);
  m.requested(100.6);
  EXPECT_TRUE(m.failed("still down", 100.6));
  EXPECT_EQ(m.onView(at, at, ape::kNorth, 100.9), Verdict::kWait);
  // Failing counts from the first failure, not the last.
  EXPECT_TRUE(m.failed("still down", 129.9));
  EXPECT_FALSE(m.failed("still down", 130.1)) << "30 s of failed moves";
  EXPECT_EQ(m.onView(at, at, ape::kNorth, 130.2), Verdict::kGiveUp);
  EXPECT_EQ(m.lastError(), "still down");
}

TEST(MoveTracker, AFailedMoveThatWentThroughOrACameraElsewhereEndsTheFailure) {
  MoveTracker m = tracker();
  const Cell2 at{7, 7};
  m.requested(0.0);
  m.failed("no answer", 0.0);
  // The view shows the cell the move leads to: it went through after all.
  EXPECT_EQ(m.onView(ape::moveCell(at, ape::kNorth), at, ape::kNorth, 1.0), Verdict::kUse);
  EXPECT_EQ(m.state(), State::kSettled);
  m.failed("no answer", 2.0);
  // Somewhere else altogether (a restart, a hand): believed at once.
  EXPECT_EQ(m.onView(Cell2{0, 0}, at, ape::kNorth, 2.1), Verdict::kResync);
  EXPECT_EQ(m.state(), State::kSettled);
  // A later failure starts its own give-up clock.
  m.failed("no answer", 50.0);
  EXPECT_EQ(m.onView(at, at, ape::kNorth, 51.0), Verdict::kRetry);
  m.reset();
  EXPECT_EQ(m.state(), State::kSettled);
  EXPECT_EQ(m.onView(at, at, ape::kNorth, 52.0), Verdict::kUse);
}

}  // namespace
}  // namespace ape_nodes
