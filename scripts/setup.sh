#!/usr/bin/env bash
# Shared set-up of the README's commands: installs the Debian packages that are missing
# (idempotent), then builds the catkin workspace.
# Source it, then call ape_install_deps and ape_build (or ape_build_if_needed).
#
# The workspace is $APE_WS, by default a folder of the user's cache named after the clone
# (scripts/ws prints it). It is outside the clone on purpose: a workspace inside the package
# links back to the package (src/active_pose_estimation -> the clone), and rospack/rosrun walk
# that loop and warn.
set -euo pipefail

APE_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ -z "${APE_WS:-}" ]; then
  APE_WS="${XDG_CACHE_HOME:-${HOME:-/tmp}/.cache}/active_pose_estimation/$(basename "$APE_ROOT")-$(printf '%s' "$APE_ROOT" | sha1sum | cut -c1-8)"
fi
# The ROS tools are Debian's, in /usr/bin: put it first (a pyenv python may shadow it).
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:$PATH"

APE_DEBIAN_PACKAGES=(
  # build tools
  cmake g++ catkin python3-catkin-pkg catkin-lint colcon python3-colcon-ros python3-colcon-cmake
  python3-colcon-bash
  # the sanitizer and fuzzing step of scripts/test (clang with libFuzzer's runtime)
  clang libclang-rt-14-dev
  # ROS 1 (Debian's packages)
  ros-core-dev ros-base-dev ros-message-generation libroscpp-dev libroslib-dev libstd-msgs-dev libgeometry-msgs-dev
  libsensor-msgs-dev libvisualization-msgs-dev libstd-srvs-dev libtf2-dev libtf2-ros-dev
  libtf2-eigen-dev libtf2-geometry-msgs-dev libimage-transport-dev libcv-bridge-dev
  libpcl-ros-dev liburdf-dev libkdl-parser-dev ros-robot-state-publisher
  libactionlib-dev libactionlib-msgs-dev libdiagnostic-msgs-dev
  python3-rostest python3-roslaunch python3-rostopic python3-rosservice rosbash
  # the Python message modules, so that rostopic echo / rosservice call work on every topic
  python3-sensor-msgs python3-geometry-msgs python3-tf2-msgs python3-visualization-msgs
  python3-std-srvs python3-actionlib python3-actionlib-msgs python3-diagnostic-msgs
  # the passive-mode test records and plays a bag
  python3-rosbag
  # libraries
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libopencv-dev libpcl-dev
  libbullet-dev liborocos-kdl-dev libbenchmark-dev libgtest-dev libgmock-dev googletest
  python3-matplotlib python3-yaml
  # scripts/sweep.py --scheduler (Dask distributed) and its test
  python3-distributed
)

ape_log() { printf '\033[1m[ape]\033[0m %s\n' "$*" >&2; }

ape_install_deps() {
  local missing=() installed
  # One dpkg-query for all packages (one per package costs seconds).
  installed="$(dpkg-query -W -f='${Package} ${Status}\n' "${APE_DEBIAN_PACKAGES[@]}" "$@" 2>/dev/null |
    awk '$NF == "installed" && $(NF-1) == "ok" { print $1 }' || true)"
  for p in "${APE_DEBIAN_PACKAGES[@]}" "$@"; do
    grep -qxF "${p%%:*}" <<< "$installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    ape_log "Debian packages: all installed"
    return 0
  fi
  ape_log "installing ${#missing[@]} Debian packages: ${missing[*]}"
  local sudo=""
  [ "$(id -u)" -ne 0 ] && sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
}

ape_build() {
  mkdir -p "$APE_WS/src"
  ln -sfn "$APE_ROOT" "$APE_WS/src/active_pose_estimation"
  ape_log "building the catkin workspace in $APE_WS"
  (cd "$APE_WS" && catkin_make -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCMAKE_BUILD_TYPE=Release -DAPE_BUILD_NODES=ON \
      -j"$(nproc)" "$@" > "$APE_WS/build.log" 2>&1) || {
    tail -n 60 "$APE_WS/build.log" >&2
    ape_log "build failed; the whole log is $APE_WS/build.log"
    return 1
  }
  # catkin snapshots the devel space's environment at the first configure, before the build
  # made devel/lib: that snapshot (build/catkin_generated/setup_cached.sh, which ctest's
  # env_cached.sh applies to every test) then sets PYTHONPATH and LD_LIBRARY_PATH to '', and a
  # Python test cannot import the package's messages. Configure once more now that they exist.
  if grep -qx "export PYTHONPATH=''" "$APE_WS/build/catkin_generated/setup_cached.sh" 2>/dev/null; then
    (cd "$APE_WS/build" && cmake . >> "$APE_WS/build.log" 2>&1) || {
      tail -n 30 "$APE_WS/build.log" >&2
      ape_log "re-configuring failed; the whole log is $APE_WS/build.log"
      return 1
    }
  fi
  touch "$APE_WS/.ape_build_stamp"
  ape_log "build done"
}

# Builds unless the last build is newer than every file of the clone (a no-op catkin_make
# still costs 10-20 s).
ape_build_if_needed() {
  local stamp="$APE_WS/.ape_build_stamp" link
  link="$(readlink "$APE_WS/src/active_pose_estimation" 2>/dev/null || true)"
  if [ -f "$stamp" ] && [ -f "$APE_WS/devel/setup.bash" ] && [ "$link" = "$APE_ROOT" ] &&
     [ -z "$(find "$APE_ROOT" -path "$APE_ROOT/.git" -prune -o -newer "$stamp" -print -quit)" ]; then
    ape_log "workspace $APE_WS is up to date"
    return 0
  fi
  ape_build "$@"
}

ape_env() {
  # shellcheck disable=SC1091
  set +u
  source "$APE_WS/devel/setup.bash"
  set -u
}
