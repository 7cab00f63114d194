#!/usr/bin/env bash
# The layering of doc/design.md: each layer includes only the layers below it, and nothing
# below the nodes layer includes a ROS header. Prints every offending line and exits 1 if any.
#
#   core < pomcp < search < pose           the POMDPs and the planner (Eigen, std, yaml-cpp)
#   core < perception                      image / cloud -> observations, ICP (OpenCV, PCL)
#   core < sim                             Bullet world, Panda, camera (Bullet, KDL, urdf)
#   pose, perception < config              the one configuration
#   config < hierarchy                     the chain of the phases, the estimate, success
#   everything < nodes (ROS), tools (no ROS)
set -u
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

# layer -> the layers its files may include (itself included)
declare -A allowed=(
  [core]="core"
  [pomcp]="core pomcp"
  [search]="core pomcp search"
  [pose]="core pomcp search pose"
  [perception]="core perception"
  [sim]="core sim"
  [config]="core pomcp search pose perception config"
  [hierarchy]="core pomcp search pose perception config hierarchy"
  [tools]="core pomcp search pose perception sim config hierarchy tools"
  [nodes]="core pomcp search pose perception sim config hierarchy nodes"
)
order="core pomcp search pose perception sim config hierarchy tools nodes"
ros='#include[[:space:]]*[<"](ros/|sensor_msgs/|geometry_msgs/|std_msgs/|visualization_msgs/|diagnostic_msgs/|actionlib|tf2_ros/|pcl_ros/|pcl_conversions/|cv_bridge/|image_transport/|active_pose_estimation/[A-Z][A-Za-z]*\.h)'

bad=0
for layer in $order; do
  dirs=()
  [ -d "$root/include/active_pose_estimation/$layer" ] && dirs+=("$root/include/active_pose_estimation/$layer")
  [ -d "$root/src/$layer" ] && dirs+=("$root/src/$layer")
  [ ${#dirs[@]} -eq 0 ] && continue
  # Includes of the package's own layers that this layer may not use.
  while IFS= read -r line; do
    inc=$(sed -E 's|.*#include[[:space:]]*"active_pose_estimation/([a-z_]+)/.*|\1|' <<<"${line#*:*:}")
    case " ${allowed[$layer]} " in
      *" $inc "*) ;;
      *) echo "$line"; echo "  ^ $layer may include only: ${allowed[$layer]}"; bad=1 ;;
    esac
  done < <(grep -rnE '#include[[:space:]]*"active_pose_estimation/[a-z_]+/' "${dirs[@]}")
  if [ "$layer" != nodes ] && grep -rnE "$ros" "${dirs[@]}"; then
    echo "  ^ ROS headers below the nodes layer ($layer)"
    bad=1
  fi
done
if [ "$bad" -ne 0 ]; then
  echo "check_layers: the layering of doc/design.md is broken (see above)" >&2
  exit 1
fi
echo "check_layers: $(echo $order | sed 's/ /, /g'): each includes only the layers below it;" \
  "ROS only in nodes"
