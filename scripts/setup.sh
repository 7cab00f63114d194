#!/usr/bin/env bash
# Shared set-up of the README's commands: installs the Debian packages that are missing
# (idempotent), then builds the catkin workspace in .ws/ inside the clone.
# Source it, then call ape_install_deps and ape_build.
set -euo pipefail

APE_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
APE_WS="${APE_WS:-$APE_ROOT/.ws}"
# The ROS tools are Debian's, in /usr/bin: put it first (a pyenv python may shadow it).
export PATH="/usr/bin:/bin:/usr/sbin:/sbin:$PATH"

APE_DEBIAN_PACKAGES=(
  # build tools
  cmake g++ catkin python3-catkin-pkg catkin-lint colcon python3-colcon-ros python3-colcon-cmake
  # ROS 1 (Debian's packages)
  ros-core-dev ros-base-dev ros-message-generation libroscpp-dev libroslib-dev libstd-msgs-dev libgeometry-msgs-dev
  libsensor-msgs-dev libvisualization-msgs-dev libstd-srvs-dev libtf2-dev libtf2-ros-dev
  libtf2-eigen-dev libtf2-geometry-msgs-dev libimage-transport-dev libcv-bridge-dev
  libpcl-ros-dev liburdf-dev libkdl-parser-dev ros-robot-state-publisher
  python3-rostest python3-roslaunch python3-rostopic python3-rosservice rosbash
  # the Python message modules, so that rostopic echo / rosservice call work on every topic
  python3-sensor-msgs python3-geometry-msgs python3-tf2-msgs python3-visualization-msgs
  python3-std-srvs
  # libraries
  libeigen3-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev libopencv-dev libpcl-dev
  libbullet-dev liborocos-kdl-dev libbenchmark-dev libgtest-dev libgmock-dev googletest
  python3-matplotlib python3-yaml
)

ape_log() { printf '\033[1m[ape]\033[0m %s\n' "$*" >&2; }

ape_install_deps() {
  local missing=()
  for p in "${APE_DEBIAN_PACKAGES[@]}" "$@"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
      missing+=("$p")
    fi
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
  ape_log "build done"
}

ape_env() {
  # shellcheck disable=SC1091
  set +u
  source "$APE_WS/devel/setup.bash"
  set -u
}
