#!/usr/bin/python3
"""rostest of the Python example client, nodes/find_object_client.py
(test/ros/find_object_client_py.test: demo.launch on config/scenes/flat_l.yaml, no automatic
goal). The client runs as a program, the way a user runs it (the built script, through
catkin_find), and this node listens to the action's result and sim/ground_truth beside it.

1. A goal for L: exit 0, a feedback line per step of both phases, the result printed (its
   steps as the action's result has them, the truth beside the estimate), and the result
   right: SUCCEEDED, both phases terminal, the true voxels, and the pose within the
   tolerances of pipeline_flat_l.test (5 mm, 0.05 rad). L has no symmetric placement (none of
   its 8 orientations shares its voxels), so the error of hierarchy/success.h, minimised over
   the frames of the true voxels, is the error to sim/ground_truth's pose itself.
2. An unknown object: exit 1, the server's refusal printed, within seconds.
3. Two objects: refused on the command line (exit 2), naming why.
4. No server: exit 2 after --server-wait-s, naming the action.
5. Ctrl-C during the search: the goal is cancelled (PREEMPTED, the search stopped by the
   cancel), exit 130. The scene is reset first, so that the search starts far from the
   letter again, and the launch slows the moves down (min_step_period_s): a whole episode
   takes under 2 s otherwise, and the goal could end before the signal arrives. Last, so that
   a slow answer to the cancel cannot touch the other cases.
"""
import math
import os
import re
import signal
import subprocess
import time
import unittest

import rosgraph
import rospy
import rostest
from active_pose_estimation.msg import FindObjectActionResult, GroundTruth
from active_pose_estimation.srv import Reset
from actionlib_msgs.msg import GoalStatus

# The child-process helper and the wait for a topic of the other Python rostest (its folder
# is this script's, the first on sys.path).
from test_passive_bag import Process, wait_for_topic

PKG = "active_pose_estimation"
OBJECT, SEED = "L", "5"
# pipeline_flat_l.test's tolerances (its translation_tolerance_m, rotation_tolerance_rad).
MAX_TRANSLATION_M, MAX_ROTATION_RAD = 0.005, 0.05
FEEDBACK = re.compile(r"^\[ *\d+\.\d+ s\] (search|pose) ")


def client(*args):
    # The built script itself (catkin_find: devel or install space), not rosrun, whose search
    # of the package folder can find several copies.
    exe = subprocess.run(["catkin_find", "--first-only", PKG, "find_object_client.py"],
                         capture_output=True, text=True, check=True).stdout.strip()
    return [exe] + list(args)


def rotation_between(q1, q2):
    """The angle (rad) of the rotation between two unit quaternions."""
    dot = abs(q1.x * q2.x + q1.y * q2.y + q1.z * q2.z + q1.w * q2.w)
    return 2.0 * math.acos(min(1.0, dot))


class PythonClient(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        rospy.init_node("test_find_object_client_py", anonymous=True)
        cls.results = []
        cls.truth = None
        rospy.Subscriber("find_object/result", FindObjectActionResult, cls.results.append)
        rospy.Subscriber("sim/ground_truth", GroundTruth, cls._on_truth)
        master = rosgraph.Master("/test_find_object_client_py")
        assert wait_for_topic(master, "/find_object/status", 60), "find_object_node is not up"

    @classmethod
    def _on_truth(cls, msg):
        cls.truth = msg

    def wait_for_result(self, timeout_s=10.0):
        """The action's result message of the case's goal (the client has seen it first)."""
        end = time.time() + timeout_s
        while not self.results and time.time() < end:
            time.sleep(0.05)
        self.assertTrue(self.results, "no message on find_object/result")
        return self.results[-1]

    def run_client(self, args, timeout_s):
        """Runs the client to its end: (exit code, output, seconds)."""
        del self.results[:]
        start = time.time()
        p = Process(client(*args), "client")
        rc = p.wait(timeout_s)
        if rc is None:
            p.stop()
            self.fail(f"the client did not end within {timeout_s} s:\n{p.text()}")
        p.reader.join(timeout=2.0)
        out = p.text()
        print(out)
        return rc, out, time.time() - start

    def test_1_finds_the_object(self):
        rc, out, _ = self.run_client([OBJECT, "--seed", SEED, "--timeout-s", "150",
                                      "--truth-wait-s", "5"], 200)
        self.assertEqual(rc, 0, out)
        lines = out.splitlines()
        phases = {FEEDBACK.match(line).group(1) for line in lines if FEEDBACK.match(line)}
        self.assertEqual(phases, {"search", "pose"}, "no feedback of both phases:\n" + out)
        self.assertIn("find_object_client.py: SUCCEEDED after", out)
        self.assertIn("result: SUCCESS", out)

        msg = self.wait_for_result()
        self.assertEqual(msg.status.status, GoalStatus.SUCCEEDED)
        r = msg.result
        self.assertTrue(r.success, r.message)
        self.assertIn(r.search_stop, ("terminal", "settled"))
        self.assertIn(r.pose_stop, ("terminal", "settled"))
        # What was printed is the result.
        self.assertIn(f"  search: {r.search_steps} steps, stop {r.search_stop}", lines)
        self.assertIn(f"  pose:   {r.pose_steps} steps, stop {r.pose_stop}", lines)
        self.assertTrue(any(line.startswith("  estimate: L anchor") for line in lines), out)
        self.assertTrue(any(line.startswith("  truth:    L anchor") for line in lines), out)

        # The estimate against the truth.
        t = self.truth
        self.assertIsNotNone(t, "no sim/ground_truth")
        self.assertEqual(r.cells.object, t.object)
        self.assertEqual(set(zip(r.cells.voxel_x, r.cells.voxel_y, r.cells.voxel_z)),
                         set(zip(t.voxel_x, t.voxel_y, t.voxel_z)), "the voxels differ")
        e, g = r.pose.pose.position, t.pose.position
        translation = math.sqrt((e.x - g.x) ** 2 + (e.y - g.y) ** 2 + (e.z - g.z) ** 2)
        self.assertLessEqual(translation, MAX_TRANSLATION_M)
        self.assertLessEqual(rotation_between(r.pose.pose.orientation, t.pose.orientation),
                             MAX_ROTATION_RAD)

    def test_2_unknown_object_is_refused(self):
        rc, out, seconds = self.run_client(["NoSuchLetter", "--timeout-s", "60"], 90)
        self.assertEqual(rc, 1, out)
        self.assertIn("find_object_client.py: ABORTED after", out)
        self.assertIn("'NoSuchLetter' is not in", out)  # the search's refusal, passed on
        self.assertIn("result: FAILURE", out)
        self.assertLess(seconds, 30.0, "the refusal took too long")

    def test_3_several_objects_are_refused(self):
        rc, out, _ = self.run_client(["L", "T"], 30)
        self.assertEqual(rc, 2, out)
        self.assertIn("2 objects given (L T), but FindObject's goal names one", out)

    def test_4_no_server(self):
        rc, out, seconds = self.run_client(["L", "--action", "no_such_action",
                                            "--server-wait-s", "2"], 30)
        self.assertEqual(rc, 2, out)
        self.assertIn("no /no_such_action server within 2 s", out)
        self.assertLess(seconds, 20.0)

    def test_5_ctrl_c_cancels_the_goal(self):
        rospy.wait_for_service("sim/reset", 10)
        answer = rospy.ServiceProxy("sim/reset", Reset)(scene="flat_l", seed=0)
        self.assertTrue(answer.success, answer.message)
        del self.results[:]
        p = Process(client(OBJECT, "--timeout-s", "150"), "client")
        try:
            self.assertTrue(p.wait_for("] search ", 60), "no feedback:\n" + p.text())
            os.killpg(p.proc.pid, signal.SIGINT)  # what a terminal's Ctrl-C does
            rc = p.wait(30)
        finally:
            p.stop()
        out = p.text()
        print(out)
        self.assertEqual(rc, 130, out)
        self.assertIn("find_object_client.py: interrupted; cancelling the goal", out)
        self.assertIn("find_object_client.py: PREEMPTED after", out)
        msg = self.wait_for_result()
        self.assertEqual(msg.status.status, GoalStatus.PREEMPTED)
        self.assertEqual((msg.result.message, msg.result.search_stop),
                         ("cancelled during the search", "cancelled"))


if __name__ == "__main__":
    rostest.rosrun(PKG, "test_find_object_client_py", PythonClient)
