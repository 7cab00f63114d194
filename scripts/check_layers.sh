#!/usr/bin/env bash
# The layering rule of DESIGN.md: nothing below the nodes layer includes a ROS header.
# Prints the offending lines and exits 1 if any.
set -u
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
dirs=()
for d in core pomcp search pose perception sim; do
  [ -d "$root/include/active_pose_estimation/$d" ] && dirs+=("$root/include/active_pose_estimation/$d")
  [ -d "$root/src/$d" ] && dirs+=("$root/src/$d")
done
pattern='#include[[:space:]]*[<"](ros/|sensor_msgs/|geometry_msgs/|std_msgs/|visualization_msgs/|tf2_ros/|pcl_ros/|pcl_conversions/|cv_bridge/|image_transport/|active_pose_estimation/(Move|Reset|Particle|BeliefArray|GroundTruth)[A-Za-z]*\.h)'
if grep -rnE "$pattern" "${dirs[@]}"; then
  echo "check_layers: ROS headers below the nodes layer (see DESIGN.md)" >&2
  exit 1
fi
echo "check_layers: core, search and sim are free of ROS headers"
