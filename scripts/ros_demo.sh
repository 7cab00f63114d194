#!/usr/bin/env bash
# One episode of the whole pipeline through ROS, headless: roslaunch demo.launch (which
# starts its own roscore on a free port) with autostart:=false rviz:=false, then one
# find_object goal through the action (find_object_client): it prints every feedback step,
# the result, and the estimate next to sim/ground_truth. Because the goal is sent by the
# client itself, no step can be missed by a late observer.
#
#   scripts/ros_demo.sh [scene] [object] [extra roslaunch args, e.g. sim_seed:=3 observation:=binary]
#
# Assumes the workspace is built and its devel/setup.bash sourced by the caller (sourced here
# from $APE_WS if not). Exit code: 0 success, 1 wrong estimate or failed goal, 2 timeout,
# 3 setup error, 130 interrupted. Every process started here is stopped on exit.
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="/usr/bin:$PATH"  # the ROS tools need Debian's python3 first
if ! command -v roslaunch >/dev/null || ! rospack find active_pose_estimation >/dev/null 2>&1; then
  ws="${APE_WS:-$(bash "$here/scripts/ws")}"
  if [ -f "$ws/devel/setup.bash" ]; then
    # shellcheck disable=SC1091
    source "$ws/devel/setup.bash"
  else
    echo "ros_demo: source a built workspace (no $ws/devel/setup.bash)" >&2
    exit 3
  fi
fi
scene="${1:-flat_l}"
object="${2:-}"
shift $(( $# > 2 ? 2 : $# ))
if [ -z "$object" ]; then
  # The letter to look for, as a user would name it: the scene's target (the estimator
  # nodes themselves never read the scene or the ground truth).
  scene_file="$scene"
  [ -f "$scene_file" ] || scene_file="$here/config/scenes/${scene%.yaml}.yaml"
  object="$(/usr/bin/python3 -c 'import sys, yaml; print(yaml.safe_load(open(sys.argv[1]))["target"]["object"])' "$scene_file" 2>/dev/null)"
  if [ -z "$object" ]; then
    echo "ros_demo: cannot read the target of scene '$scene'; give the object" >&2
    exit 3
  fi
fi
timeout_s="${APE_DEMO_TIMEOUT_S:-180}"

# A private master on a free port, so that a running roscore is never touched.
port="$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("", 0)); print(s.getsockname()[1])')"
export ROS_MASTER_URI="http://localhost:$port"
own_home=""
if [ -z "${ROS_HOME:-}" ]; then own_home="$(mktemp -d /tmp/ros_demo.XXXXXX)"; export ROS_HOME="$own_home"; fi
log="$ROS_HOME/roslaunch.log"
launch_pid=""
client_pid=""
cleanup() {
  if [ -n "$client_pid" ] && kill -0 "$client_pid" 2>/dev/null; then
    kill -INT "$client_pid" 2>/dev/null   # cancels the goal
    for _ in $(seq 30); do kill -0 "$client_pid" 2>/dev/null || break; sleep 0.1; done
  fi
  if [ -n "$launch_pid" ] && kill -0 "$launch_pid" 2>/dev/null; then
    kill -INT "$launch_pid" 2>/dev/null
    for _ in $(seq 50); do kill -0 "$launch_pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$launch_pid" 2>/dev/null
  fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM

echo "ros_demo: scene $scene, object $object, master $ROS_MASTER_URI, log $log"
start_ns=$(date +%s%N)
roslaunch -p "$port" active_pose_estimation demo.launch rviz:=false autostart:=false \
  scene:="$scene" "$@" >"$log" 2>&1 &
launch_pid=$!
# roslaunch -p starts the master itself; wait for it before starting the client.
for _ in $(seq 100); do
  rosnode list >/dev/null 2>&1 && break
  kill -0 "$launch_pid" 2>/dev/null || { echo "ros_demo: roslaunch failed:" >&2; tail -20 "$log" >&2; exit 3; }
  sleep 0.1
done
# The built binary itself: rosrun would only add a shell around it.
client_bin="$(catkin_find --first-only active_pose_estimation find_object_client 2>/dev/null || true)"
if [ ! -x "$client_bin" ]; then echo "ros_demo: find_object_client not found" >&2; exit 3; fi
"$client_bin" --object "$object" --timeout-s "$timeout_s" &
client_pid=$!
# A launch that dies ends the wait too (the client would only time out).
while kill -0 "$client_pid" 2>/dev/null; do
  if ! kill -0 "$launch_pid" 2>/dev/null; then
    echo "ros_demo: roslaunch ended during the episode" >&2
    break
  fi
  sleep 0.2
done
if kill -0 "$client_pid" 2>/dev/null; then rc=1; else wait "$client_pid"; rc=$?; fi
end_ns=$(date +%s%N)
printf 'ros_demo: wall time %.2f s (roslaunch to result)\n' \
  "$(echo "($end_ns - $start_ns) / 1000000000" | bc -l)"
if [ "$rc" -ne 0 ]; then
  echo "ros_demo: failed (exit $rc); the last warnings of $log:" >&2
  grep -E "ERROR|FATAL|WARN" "$log" | tail -10 >&2
fi
[ "$rc" -eq 0 ] && [ -n "$own_home" ] && [ -z "${APE_KEEP_LOGS:-}" ] && rm -rf "$own_home"
exit "$rc"
