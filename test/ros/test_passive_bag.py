#!/usr/bin/python3
"""rostest of passive mode from a bag (test/ros/passive_bag.test).

1. Record: demo.launch (sim + active estimators, no automatic goal) runs one find_object goal
   while `rosbag record` keeps the camera streams, camera_info, TF and sim/ground_truth.
2. Replay: the simulator is gone; estimators.launch with active:=false and /use_sim_time, a
   find_object goal, and `rosbag play --clock` of the recording. Nothing can move the camera:
   the estimators must use the views as they come.

Asserted: the replayed goal's feedback is passive, the search ends by its terminal rule, and
the estimate (the goal's result, or the latest one when the bag ends first) equals
sim/ground_truth. The bag's first seconds are the idle simulator, so the replay's client has
time to connect before the recorded episode starts.
"""
import os
import signal
import subprocess
import tempfile
import threading
import time
import unittest

import rosgraph
import rostest

PKG = "active_pose_estimation"
SCENE, OBJECT, SEED = "upright_t", "T", "5"
TOPICS = ["/tf", "/tf_static", "/camera/rgb/image_raw", "/camera/rgb/camera_info",
          "/camera/depth/points", "/sim/ground_truth"]


class Process:
    """A child process whose output is collected line by line."""

    def __init__(self, args, name):
        self.name = name
        self.lines = []
        self.proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                     text=True, start_new_session=True)
        self.reader = threading.Thread(target=self._read, daemon=True)
        self.reader.start()

    def _read(self):
        for line in self.proc.stdout:
            self.lines.append(line.rstrip("\n"))

    def text(self):
        return "\n".join(self.lines)

    def wait_for(self, needle, timeout_s):
        end = time.time() + timeout_s
        while time.time() < end:
            if any(needle in line for line in self.lines):
                return True
            if self.proc.poll() is not None:
                time.sleep(0.2)
                return any(needle in line for line in self.lines)
            time.sleep(0.05)
        return False

    def wait(self, timeout_s):
        try:
            return self.proc.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            return None

    def stop(self, timeout_s=15.0):
        if self.proc.poll() is None:
            os.killpg(self.proc.pid, signal.SIGINT)
            if self.wait(timeout_s) is None:
                os.killpg(self.proc.pid, signal.SIGKILL)
                self.proc.wait()
        self.reader.join(timeout=2.0)
        return self.proc.returncode


def wait_for_topic(master, topic, timeout_s):
    """Whether `topic` gets a publisher within timeout_s (the action server's status: ready)."""
    end = time.time() + timeout_s
    while time.time() < end:
        if any(name == topic for name, _ in master.getPublishedTopics("/")):
            return True
        time.sleep(0.2)
    return False


def wait_for_recorder(master, topics, timeout_s):
    """Whether a rosbag recorder subscribes to every topic within timeout_s."""
    end = time.time() + timeout_s
    while time.time() < end:
        _, subscribers, _ = master.getSystemState()
        subs = {topic: nodes for topic, nodes in subscribers}
        if all(any(n.startswith("/record") for n in subs.get(t, [])) for t in topics):
            return True
        time.sleep(0.2)
    return False


def client(timeout_s):
    # The built binary itself (catkin_find: devel or install space), not rosrun, whose search
    # of the package folder can find several copies.
    exe = subprocess.run(["catkin_find", "--first-only", PKG, "find_object_client"],
                         capture_output=True, text=True, check=True).stdout.strip()
    return [exe, "--object", OBJECT, "--seed", SEED,
            "--timeout-s", str(timeout_s), "--truth-wait-s", "5"]


class PassiveFromBag(unittest.TestCase):
    def test_replayed_bag_gives_the_true_pose(self):
        master = rosgraph.Master("/test_passive_bag")
        work = tempfile.mkdtemp(prefix="ape_bag_")
        bag = os.path.join(work, "views.bag")

        # 1. Record a live, active episode.
        live = Process(["roslaunch", PKG, "demo.launch", "scene:=" + SCENE, "autostart:=false"],
                       "live")
        try:
            self.assertTrue(wait_for_topic(master, "/find_object/status", 60),
                            "the live launch did not come up:\n" + live.text()[-3000:])
            record = Process(["rosbag", "record", "-O", bag] + TOPICS, "record")
            self.assertTrue(wait_for_recorder(master, TOPICS, 20), record.text())
            time.sleep(5.0)  # the idle lead-in: the replay's client connects meanwhile
            first = Process(client(120), "live client")
            self.assertEqual(first.wait(150), 0, "the live goal failed:\n" + first.text())
            time.sleep(1.0)
            record.stop()
        finally:
            live.stop()
        self.assertTrue(os.path.getsize(bag) > 0)

        # 2. Replay it to passive estimators, with the bag's clock.
        master.setParam("/use_sim_time", True)
        passive = Process(["roslaunch", PKG, "estimators.launch", "active:=false"], "passive")
        try:
            self.assertTrue(wait_for_topic(master, "/search_node/search/status", 60) or
                            wait_for_topic(master, "/search_node/progress", 1),
                            passive.text()[-3000:])
            play = Process(["rosbag", "play", "--clock", "-q", bag], "play")
            second = Process(client(60), "replay client")
            self.assertTrue(second.wait_for("goal: find", 30),
                            "the replay's client did not send its goal:\n" + second.text())
            self.assertEqual(play.wait(180), 0, "rosbag play failed:\n" + play.text())
            # The bag has ended: the result, or (passive: the pose phase may wait for more
            # views) a cancel and the latest estimate.
            if second.wait(10.0) is None:
                second.stop(20.0)
            out = second.text()
            print(out)
        finally:
            passive.stop()
            master.setParam("/use_sim_time", False)

        self.assertIn("(passive)", out, "the replayed episode was not passive")
        self.assertIn("search: ", out)
        self.assertRegex(out, r"search: +\d+ steps, ended by its terminal rule")
        self.assertIn("against sim/ground_truth: EQUAL", out)


if __name__ == "__main__":
    rostest.rosrun(PKG, "test_passive_bag", PassiveFromBag)
