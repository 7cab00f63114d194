#!/usr/bin/env bash
# Checks that the install space works alone: installs the built workspace ($APE_WS/install),
# then, in a private mount namespace where the source tree, the devel and the build space are
# hidden behind empty folders, runs ape_experiment (one episode per letter, both phases, the
# Bullet world) and one find_object goal through demo.launch. Called by scripts/test;
# needs root (or unprivileged user namespaces) for unshare.
#
#   scripts/check_install.sh            exit 0 when both work; the log is $APE_WS/install_check.log
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
log="$APE_WS/install_check.log"
[ "${1:-}" = "--inside" ] || (cd "$APE_WS" && catkin_make install -j"$(nproc)" > "$APE_WS/install.log" 2>&1) || {
  tail -n 30 "$APE_WS/install.log" >&2
  echo "check_install: catkin_make install failed; see $APE_WS/install.log" >&2
  exit 1
}
# The part that runs in the private namespace: a function, so that bash has read all of it
# before the script's own folder is hidden.
inside() {
empty="$(mktemp -d /tmp/ape_hidden.XXXXXX)"
case "$APE_WS/" in
  "$APE_ROOT"/*)
    # A workspace inside the clone (APE_WS=...): keep only its install space visible, at its
    # own path (its setup files name it).
    local rel="${APE_WS#"$APE_ROOT"/}/install" stash
    stash="$(mktemp -d /tmp/ape_install.XXXXXX)"
    mount --bind "$APE_WS/install" "$stash"
    mkdir -p "$empty/$rel"
    mount --bind "$empty" "$APE_ROOT"
    mount --bind "$stash" "$APE_ROOT/$rel" ;;
  *)
    for d in "$APE_ROOT" "$APE_WS/devel" "$APE_WS/build"; do mount --bind "$empty" "$d"; done ;;
esac
[ ! -e "$APE_ROOT/package.xml" ] || { echo "the source tree is still visible"; return 1; }
unset ROS_PACKAGE_PATH CMAKE_PREFIX_PATH LD_LIBRARY_PATH PYTHONPATH APE_PACKAGE_DIR
set +u
# shellcheck disable=SC1091
source "$APE_WS/install/setup.bash"
set -u
bin="$APE_WS/install/lib/active_pose_estimation"
echo "package: $(rospack find active_pose_estimation)"
cd /tmp
"$bin/ape_experiment" --episodes 1 --phase search+pose --world bullet --seed 3 > /tmp/ape_install_exp.json
echo "ape_experiment: $(tail -c 300 /tmp/ape_install_exp.json)"
port="$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("", 0)); print(s.getsockname()[1])')"
export ROS_MASTER_URI="http://localhost:$port" ROS_HOME="$empty/ros"
mkdir -p "$ROS_HOME"
roslaunch -p "$port" active_pose_estimation demo.launch autostart:=false > "$ROS_HOME/launch.log" 2>&1 &
launch=$!
trap 'kill -INT $launch 2>/dev/null; wait $launch 2>/dev/null' EXIT
"$bin/find_object_client" --object L --seed 5 --server-wait-s 60 --timeout-s 120
echo "check_install: both work from the install space alone"
}

if [ "${1:-}" = "--inside" ]; then inside; exit $?; fi
userns=(); [ "$(id -u)" -eq 0 ] || userns=(--map-root-user)
if unshare -m "${userns[@]}" bash "${BASH_SOURCE[0]}" --inside > "$log" 2>&1; then
  tail -n 1 "$log"
else
  echo "check_install: failed; the last lines of $log:" >&2
  tail -n 20 "$log" >&2
  exit 1
fi
