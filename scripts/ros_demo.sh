#!/usr/bin/env bash
# One episode of the whole pipeline through ROS, headless: roslaunch demo.launch (which
# starts its own roscore on a free port) with rviz:=false, then estimate_report prints the
# nodes' status lines, the estimate next to sim/ground_truth, and the wall time.
#
#   scripts/ros_demo.sh [scene] [object] [extra roslaunch args, e.g. seed:=3 observation:=binary]
#
# Assumes the workspace is built ($APE_WS, else <repo>/.ws) and its devel/setup.bash sourced
# by the caller (sourced here if not). Exit code: 0 success, 1 wrong estimate, 2 timeout,
# 3 setup error. Every process started here is stopped on exit.
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ws="${APE_WS:-$here/.ws}"
export PATH="/usr/bin:$PATH"  # the ROS tools need Debian's python3 first
if ! command -v roslaunch >/dev/null || ! rospack find active_pose_estimation >/dev/null 2>&1; then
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
cleanup() {
  if [ -n "$launch_pid" ] && kill -0 "$launch_pid" 2>/dev/null; then
    kill -INT "$launch_pid" 2>/dev/null
    for _ in $(seq 50); do kill -0 "$launch_pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$launch_pid" 2>/dev/null
  fi
  if [ -n "${report_pid:-}" ] && kill -0 "$report_pid" 2>/dev/null; then
    kill -INT "$report_pid" 2>/dev/null
  fi
}
trap cleanup EXIT
trap 'exit 130' INT TERM

echo "ros_demo: scene $scene, object $object, master $ROS_MASTER_URI, log $log"
start_ns=$(date +%s%N)
roslaunch -p "$port" active_pose_estimation demo.launch rviz:=false \
  scene:="$scene" object:="$object" "$@" >"$log" 2>&1 &
launch_pid=$!
# roslaunch -p starts the master itself; wait for it before starting the observer.
for _ in $(seq 100); do
  rosnode list >/dev/null 2>&1 && break
  kill -0 "$launch_pid" 2>/dev/null || { echo "ros_demo: roslaunch failed:" >&2; tail -20 "$log" >&2; exit 3; }
  sleep 0.1
done
# The built binary itself rather than rosrun: rosrun searches the package's source folder with
# find -L, which walks into .ws/src/active_pose_estimation -> . and warns of a loop.
report_bin="$(catkin_find --first-only active_pose_estimation estimate_report 2>/dev/null || true)"
[ -x "$report_bin" ] || report_bin="$ws/devel/lib/active_pose_estimation/estimate_report"
"$report_bin" _timeout_s:="$timeout_s" > >(tee "$ROS_HOME/report.log") &
report_pid=$!
# A node that dies takes roslaunch down (required="true"): stop waiting then.
while kill -0 "$report_pid" 2>/dev/null; do
  if ! kill -0 "$launch_pid" 2>/dev/null; then
    kill -INT "$report_pid" 2>/dev/null
    wait "$report_pid" 2>/dev/null
    echo "ros_demo: roslaunch ended before the estimate" >&2
    report_pid=""
    break
  fi
  sleep 0.2
done
if [ -n "$report_pid" ]; then wait "$report_pid"; rc=$?; else rc=1; fi
end_ns=$(date +%s%N)
grep -ho "phase=[a-z_]*done steps=[0-9]*.*latency_median_ms=[0-9.]*" "$ROS_HOME/report.log" \
  | sed 's/ object=.*target_points=[0-9]*//; s/^/ros_demo: /'
printf 'ros_demo: episode wall time %.2f s (roslaunch to estimate)\n' \
  "$(echo "($end_ns - $start_ns) / 1000000000" | bc -l)"
if [ "$rc" -ne 0 ]; then
  echo "ros_demo: failed (exit $rc); the last lines of $log:" >&2
  grep -E "ERROR|FATAL|WARN" "$log" | tail -10 >&2
fi
sleep 0.2  # let tee finish
[ "$rc" -eq 0 ] && [ -n "$own_home" ] && [ -z "${APE_KEEP_LOGS:-}" ] && rm -rf "$own_home"
exit "$rc"
