#!/usr/bin/env bash
# A soak run through ROS: one launch of demo.launch (autostart:=false, private roscore), then
# N episodes in a row, each a sim/reset of the current scene with a new seed and one
# find_object goal sent by find_object_client. Prints per episode its exit code and time, and
# at the end the resident memory (RSS) of every node at the start, its peak and at the end,
# and how many episodes succeeded, failed or got no answer. Not part of the tests (it takes
# minutes); scripts/test runs the short pipeline_goals rostest instead.
#
#   scripts/soak_ros.sh [EPISODES [SCENE [roslaunch args]]]      e.g. scripts/soak_ros.sh 200 random
#
# Exit code: 0 when every episode ended with a result (success or not) and no node died.
set -u
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="/usr/bin:$PATH"
episodes="${1:-200}"
scene="${2:-random}"
shift $(( $# > 2 ? 2 : $# ))
if ! rospack find active_pose_estimation >/dev/null 2>&1; then
  ws="${APE_WS:-$(bash "$here/scripts/ws")}"
  [ -f "$ws/devel/setup.bash" ] || { echo "soak: build first (no $ws/devel/setup.bash)" >&2; exit 3; }
  set +u
  # shellcheck disable=SC1091
  source "$ws/devel/setup.bash"
  set -u
fi
port="$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("", 0)); print(s.getsockname()[1])')"
export ROS_MASTER_URI="http://localhost:$port"
export ROS_HOME="${ROS_HOME:-$(mktemp -d /tmp/soak_ros.XXXXXX)}"
log="$ROS_HOME/roslaunch.log"
roslaunch -p "$port" active_pose_estimation demo.launch autostart:=false scene:="$scene" "$@" \
  > "$log" 2>&1 &
launch_pid=$!
trap 'kill -INT $launch_pid 2>/dev/null; wait $launch_pid 2>/dev/null' EXIT
trap 'exit 130' INT TERM
client="$(catkin_find --first-only active_pose_estimation find_object_client)"
nodes=(sim_node search_node pose_estimation_node find_object_node)
declare -A pid start peak
for _ in $(seq 300); do
  rosnode list 2>/dev/null | grep -q find_object_node && break
  sleep 0.2
done
for n in "${nodes[@]}"; do
  pid[$n]="$(rosnode info "/$n" 2>/dev/null | sed -n 's/^Pid: //p')"
  [ -n "${pid[$n]}" ] || { echo "soak: no pid of /$n" >&2; exit 3; }
done
rss() { awk '/^VmRSS/ { print $2 }' "/proc/$1/status" 2>/dev/null || echo 0; }
sample() {
  for n in "${nodes[@]}"; do
    local r; r="$(rss "${pid[$n]}")"
    [ -z "${start[$n]:-}" ] && start[$n]=$r
    [ "${r:-0}" -gt "${peak[$n]:-0}" ] && peak[$n]=$r
  done
}
object="$(/usr/bin/python3 -c 'import sys, yaml; print(yaml.safe_load(open(sys.argv[1]))["target"]["object"])' \
  "$here/config/scenes/${scene%.yaml}.yaml" 2>/dev/null || true)"
[ -n "$object" ] || object=U
sample
ok=0 failed=0 timeouts=0 died=0
t0=$(date +%s)
for k in $(seq 1 "$episodes"); do
  rosservice call /sim/reset "{scene: '', seed: $((1000 + k))}" > /dev/null 2>&1 ||
    echo "soak: episode $k: sim/reset failed" >&2
  # The random scene draws its target too: read it back from the ground truth.
  obj="$(timeout 5 rostopic echo -n 1 /sim/ground_truth/object 2>/dev/null | head -1 | sed 's/^data: //; s/"//g')"
  [ -n "$obj" ] || obj="$object"
  s=$(date +%s.%N)
  "$client" --object "$obj" --seed "$((5000 + k))" --timeout-s 120 > "$ROS_HOME/episode.log" 2>&1
  rc=$?
  case $rc in 0) ok=$((ok + 1)) ;; 2) timeouts=$((timeouts + 1)) ;; *) failed=$((failed + 1)) ;; esac
  sample
  printf 'soak: episode %d %s: exit %d in %.1f s\n' "$k" "$obj" "$rc" "$(echo "$(date +%s.%N) - $s" | bc -l)"
  for n in "${nodes[@]}"; do
    kill -0 "${pid[$n]}" 2>/dev/null || { echo "soak: /$n died" >&2; died=1; }
  done
  [ "$died" -eq 0 ] || break
done
echo "soak: $episodes episodes in $(( $(date +%s) - t0 )) s: $ok equal to the truth, $failed not, $timeouts without an answer"
for n in "${nodes[@]}"; do
  printf 'soak: %-22s RSS start %6d kB, peak %6d kB, end %6d kB\n' "$n" "${start[$n]}" "${peak[$n]}" "$(rss "${pid[$n]}")"
done
[ "$died" -eq 0 ] && [ "$timeouts" -eq 0 ]
