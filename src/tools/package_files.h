// Where the tools (ape_experiment, ape_bench) find the package's shipped files at run time
// (config/objects.yaml, urdf/panda.urdf), from the source, devel or install space alike. No
// path is compiled in: an installed program must not read (or miss) the build machine's
// source tree.
//
// The package directory is the first of:
//   1. $APE_PACKAGE_DIR, when set: used as given;
//   2. an entry of $ROS_PACKAGE_PATH that is the package, or holds it as
//      active_pose_estimation/ (what a sourced devel or install setup.bash sets); unlike
//      rospack, no deeper search;
//   3. next to the running program, <prefix>/lib/active_pose_estimation/<tool>: catkin's
//      install layout <prefix>/share/active_pose_estimation, or in a devel space the source
//      spaces its <prefix>/.catkin lists (so that <workspace>/devel/lib/... runs unsourced).
// A directory is the package when its package.xml names active_pose_estimation. A tool's
// explicit option (--objects, --urdf) comes before all of this. ros::package::getPath would
// do much the same through rospack, but the tools are ROS-free (doc/design.md section 4).
#pragma once

#include <string>

namespace ape {

// The package directory; throws std::runtime_error saying where it looked.
std::string packageDirectory();

// packageDirectory() + "/" + relative, which must exist. Throws std::runtime_error naming
// `option` (the option that would have given the file, e.g. "--objects"; empty: none) and why.
std::string packageFile(const std::string& relative, const std::string& option = "");

}  // namespace ape
