#!/usr/bin/python3
"""find_object_client.py: the find_object action from Python (rospy + actionlib).

Sends one FindObject goal and prints what comes back: each step's feedback as it arrives, the
result (state, message, each phase's stop and steps, the estimated pose) and, when a simulator
publishes sim/ground_truth, the truth next to the estimate. A template for a robot's own
Python client; find_object_client (C++) is the same client with a verdict on the estimate.

  rosrun active_pose_estimation find_object_client.py L [--seed 3] [--observation binary]

The command line takes objects (plural) so that several can be given once the goal can hold
a list; FindObject's goal names one object today (its field `object`), so more than one is
refused.

This client does not judge the estimate against the truth: the rule (the voxels equal, the
pose within the rule's tolerances of the nearest frame of the true voxels, for symmetric
letters too) is in one place, hierarchy/success.h, and find_object_client applies it. Here the
two are printed side by side.

Ctrl-C (or SIGTERM) cancels the goal and waits up to 5 s for its answer. Exit code: 0 the goal
SUCCEEDED with success true, 1 it ended otherwise (ABORTED, PREEMPTED, ...), 2 a refused
command line, no server or no result in time, 130 interrupted.
"""
import argparse
import signal
import sys
import threading
import time

import actionlib
import rosgraph
import rospy
from actionlib_msgs.msg import GoalStatus

from active_pose_estimation.msg import FindObjectAction, FindObjectGoal, GroundTruth

CANCEL_WAIT_S = 5.0  # after a cancel, how long the server's answer is waited for
# GoalStatus's numbers by name, for printing a state.
STATE_NAMES = {getattr(GoalStatus, n): n for n in (
    "PENDING", "ACTIVE", "PREEMPTED", "SUCCEEDED", "ABORTED", "REJECTED", "PREEMPTING",
    "RECALLING", "RECALLED", "LOST")}


def parse_args(argv):
    ap = argparse.ArgumentParser(
        prog="find_object_client.py",
        description="Sends one find_object goal and prints its feedback and result.")
    ap.add_argument("objects", nargs="+", metavar="OBJECT",
                    help="the object to find (a name in the object library); one for now")
    ap.add_argument("--observation", default="", help="grid | binary (default: the nodes')")
    ap.add_argument("--max-search-steps", type=int, default=0,
                    help="search step budget; 0: the nodes'")
    ap.add_argument("--max-pose-steps", type=int, default=0, help="pose step budget; 0: the nodes'")
    ap.add_argument("--seed", type=int, default=0, help="seed of both phases; 0: the nodes' own")
    ap.add_argument("--action", default="find_object",
                    help="the action's name (default: %(default)s)")
    ap.add_argument("--server-wait-s", type=float, default=60.0,
                    help="wait this long for the action server (default: %(default)s)")
    ap.add_argument("--timeout-s", type=float, default=600.0,
                    help="cancel the goal after this long (default: %(default)s)")
    ap.add_argument("--truth-wait-s", type=float, default=2.0,
                    help="wait this long for sim/ground_truth; 0: do not look "
                    "(default: %(default)s)")
    a = ap.parse_args(argv)
    if len(a.objects) > 1:
        ap.error(f"{len(a.objects)} objects given ({' '.join(a.objects)}), but FindObject's goal "
                 "names one (its field `object`): several objects need a list in the goal, "
                 "which it does not have yet")
    for name in ("max_search_steps", "max_pose_steps", "seed"):
        if getattr(a, name) < 0:
            ap.error(f"--{name.replace('_', '-')}: must be >= 0")
    for name in ("server_wait_s", "timeout_s"):
        if not getattr(a, name) > 0:
            ap.error(f"--{name.replace('_', '-')}: must be > 0")
    if not a.truth_wait_s >= 0:
        ap.error("--truth-wait-s: must be >= 0")
    return a


def print_progress(p, t):
    """One feedback line, as find_object_client (C++) prints it."""
    print(f"[{t:7.2f} s] {p.phase:<6} {'' if p.active else '(passive)'} step {p.step:3d}/"
          f"{p.max_steps} cell ({p.cell_x:2d}, {p.cell_y:2d})  top share {p.top_share:.3f} "
          f"({p.distinct} distinct)  entropy {p.entropy_bits:5.2f} bit  planning "
          f"{p.planning_ms:7.2f} ms{'  -> ' + p.stop if p.stop else ''}")


def describe(cells, pose):
    """A discrete pose (ObjectCells or GroundTruth), its frame's position and its voxel count,
    on one line."""
    p = pose.position
    return (f"{cells.object} anchor ({cells.anchor_x}, {cells.anchor_y}) orientation "
            f"{cells.orientation}, at ({p.x:.4f}, {p.y:.4f}, {p.z:.4f}) m, "
            f"{len(cells.voxel_x)} voxels")


class Truth:
    """The latest sim/ground_truth (latched), or None."""

    def __init__(self):
        self.msg = None
        self.sub = rospy.Subscriber("sim/ground_truth", GroundTruth, self._cb, queue_size=1)

    def _cb(self, msg):
        self.msg = msg

    def wait(self, timeout_s):
        end = time.monotonic() + timeout_s
        while self.msg is None and time.monotonic() < end:
            time.sleep(0.05)
        return self.msg


def wait_for_server(client, timeout_s, interrupted):
    """Whether the server is up within timeout_s of wall-clock time (with /use_sim_time, ROS
    time stands still until a clock starts, and actionlib's own timeout with it)."""
    ready = threading.Event()

    def wait():
        if client.wait_for_server():  # no timeout: returns at the server or at shutdown
            ready.set()
    threading.Thread(target=wait, daemon=True).start()
    end = time.monotonic() + timeout_s
    while not ready.wait(0.1):
        if interrupted.is_set() or time.monotonic() > end:
            return False
    return True


def main(argv):
    a = parse_args(rospy.myargv(argv)[1:])
    sys.stdout.reconfigure(line_buffering=True)  # each line as it comes, also into a pipe
    interrupted = threading.Event()
    signal.signal(signal.SIGINT, lambda *_: interrupted.set())
    signal.signal(signal.SIGTERM, lambda *_: interrupted.set())
    # rospy.init_node would wait for a master forever: the server's wait covers the master's.
    end = time.monotonic() + a.server_wait_s
    while not rosgraph.is_master_online():
        if interrupted.is_set():
            return 130
        if time.monotonic() > end:
            print(f"find_object_client.py: no ROS master at {rosgraph.get_master_uri()} within "
                  f"{a.server_wait_s:g} s", file=sys.stderr)
            return 2
        time.sleep(0.2)
    rospy.init_node("find_object_client_py", anonymous=True, disable_signals=True)

    truth = Truth() if a.truth_wait_s > 0 else None
    client = actionlib.SimpleActionClient(a.action, FindObjectAction)
    resolved = rospy.resolve_name(a.action)
    print(f"find_object_client.py: waiting for {resolved}")
    if not wait_for_server(client, end - time.monotonic(), interrupted):
        if interrupted.is_set():
            return 130
        print(f"find_object_client.py: no {resolved} server within {a.server_wait_s:g} s",
              file=sys.stderr)
        return 2

    goal = FindObjectGoal(object=a.objects[0], observation=a.observation,
                          max_search_steps=a.max_search_steps, max_pose_steps=a.max_pose_steps,
                          seed=a.seed)
    print(f"find_object_client.py: goal: find '{goal.object}'"
          f"{f', seed {a.seed}' if a.seed else ''}"
          f"{f', {a.observation} observations' if a.observation else ''}")
    done = threading.Event()
    sent = time.monotonic()
    client.send_goal(goal, done_cb=lambda state, result: done.set(),
                     feedback_cb=lambda f: print_progress(f.progress, time.monotonic() - sent))

    # Wait for the result; a signal or the timeout cancels the goal, whose answer is then
    # waited for CANCEL_WAIT_S at most.
    timed_out = False
    cancelled_at = None
    while not done.wait(0.02):
        if cancelled_at is None and (interrupted.is_set() or
                                     time.monotonic() - sent > a.timeout_s):
            timed_out = not interrupted.is_set()
            print("find_object_client.py: " + (
                f"no result within {a.timeout_s:g} s" if timed_out else "interrupted") +
                "; cancelling the goal")
            client.cancel_goal()
            cancelled_at = time.monotonic()
        if cancelled_at is not None and time.monotonic() - cancelled_at > CANCEL_WAIT_S:
            print("find_object_client.py: no answer from the server", file=sys.stderr)
            return 2 if timed_out else 130
    wall_s = time.monotonic() - sent

    state, result = client.get_state(), client.get_result()
    print(f"find_object_client.py: {STATE_NAMES.get(state, state)} after {wall_s:.2f} s: "
          f"{result.message if result else client.get_goal_status_text()}")
    code = 0 if state == GoalStatus.SUCCEEDED and result and result.success else 1
    if result:
        print(f"  search: {result.search_steps} steps, stop {result.search_stop or '-'}")
        if result.pose_stop:
            print(f"  pose:   {result.pose_steps} steps, stop {result.pose_stop}")
        if result.cells.voxel_x:
            print(f"  estimate: {describe(result.cells, result.pose.pose)} in "
                  f"{result.pose.header.frame_id}, confidence {result.confidence:.3f}")
            # The truth, when a simulator publishes one (a real robot has none); not judged.
            t = truth.wait(a.truth_wait_s) if truth else None
            if t:
                print(f"  truth:    {describe(t, t.pose)} in {t.header.frame_id}")
            elif truth:
                print("  (no sim/ground_truth to compare with)")
    print(f"result: {'SUCCESS' if code == 0 else 'FAILURE'}")
    if interrupted.is_set():
        return 130
    return 2 if timed_out else code


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv))
    finally:
        rospy.signal_shutdown("find_object_client.py: done")
