#!/usr/bin/env bash
# The layering of doc/design.md: each layer includes only the layers below it, each library
# links only the libraries of those layers, and nothing below the nodes layer includes a ROS
# header or links a ROS library. Prints every offending line and exits 1 if any.
#
#   scripts/check_layers.sh [LINKS]   LINKS: the build's ape_links.tsv (one library a line: its
#                                     name, a tab, the libraries it links separated by ';');
#                                     default $(scripts/ws)/build/active_pose_estimation/ape_links.tsv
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

# The links: each library of a layer links only libraries of the layers it may include, and
# nothing below the nodes links a ROS library (roscpp and the packages built on it; urdf and
# kdl_parser are not, and the sim may use them).
links="${1:-}"
if [ -z "$links" ]; then
  links="$(bash "$root/scripts/ws")/build/active_pose_estimation/ape_links.tsv"
fi
if [ ! -s "$links" ]; then
  echo "check_layers: no link list at $links (build the workspace first)" >&2
  exit 1
fi
declare -A layer_of=(
  [ape_core]=core [ape_search]=search [ape_pose]=pose [ape_perception]=perception
  [ape_sim]=sim [ape_config]=config [ape_hierarchy]=hierarchy [ape_nodes]=nodes
  [ape_estimator_nodes]=nodes
)
ros_lib='(^|/|lib)(roscpp|rosconsole|roslib|rostime|tf2_ros|image_transport|cv_bridge|pcl_ros|actionlib|message_filters|class_loader)[^/]*$'
checked=0
while IFS=$'\t' read -r target deps; do
  [ -n "$target" ] || continue
  layer="${layer_of[$target]:-}"
  if [ -z "$layer" ]; then
    echo "$links: $target: a library of no known layer (add it to check_layers.sh)"
    bad=1
    continue
  fi
  checked=$((checked + 1))
  IFS=';' read -r -a list <<< "$deps"
  for dep in "${list[@]}"; do
    dep="${dep#\$<LINK_ONLY:}"
    dep="${dep%>}"
    case "$dep" in
      ape_*)
        dep_layer="${layer_of[$dep]:-}"
        case " ${allowed[$layer]} " in
          *" ${dep_layer:-?} "*) ;;
          *) echo "$target links $dep"; echo "  ^ $layer may link only: ${allowed[$layer]}"; bad=1 ;;
        esac ;;
      *)
        if [ "$layer" != nodes ] && [[ "$dep" =~ $ros_lib ]]; then
          echo "$target links $dep"; echo "  ^ a ROS library below the nodes layer ($layer)"; bad=1
        fi ;;
    esac
  done
done < "$links"
if [ "$checked" -lt 7 ]; then
  echo "check_layers: $links lists $checked libraries; expected every layer's" >&2
  bad=1
fi

if [ "$bad" -ne 0 ]; then
  echo "check_layers: the layering of doc/design.md is broken (see above)" >&2
  exit 1
fi
echo "check_layers: $(echo $order | sed 's/ /, /g'): each includes and links only the layers" \
  "below it ($checked libraries); ROS only in nodes"
