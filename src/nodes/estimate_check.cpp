#include "active_pose_estimation/nodes/estimate_check.h"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

#include "active_pose_estimation/perception/perception.h"

namespace ape_nodes {
namespace {

std::vector<ape::Cell3> voxelsOf(const active_pose_estimation::GroundTruth& m) {
  if (m.voxel_x.size() != m.voxel_y.size() || m.voxel_x.size() != m.voxel_z.size())
    throw std::invalid_argument("voxel_x, voxel_y, voxel_z differ in length");
  std::vector<ape::Cell3> v;
  for (size_t i = 0; i < m.voxel_x.size(); ++i) v.push_back({m.voxel_x[i], m.voxel_y[i], m.voxel_z[i]});
  std::sort(v.begin(), v.end());
  return v;
}

std::string describe(const active_pose_estimation::GroundTruth& m, const geometry_msgs::Pose& p) {
  char buf[256];
  std::snprintf(buf, sizeof(buf), "%s anchor (%d, %d) orientation %d at (%.4f, %.4f, %.4f) m, %zu voxels",
                m.object.c_str(), m.anchor_x, m.anchor_y, m.orientation, p.position.x,
                p.position.y, p.position.z, m.voxel_x.size());
  return buf;
}

}  // namespace

EstimateCheck checkEstimate(const active_pose_estimation::GroundTruth& estimate_cells,
                            const geometry_msgs::PoseStamped& estimate,
                            const active_pose_estimation::GroundTruth& truth,
                            const ape::ObjectLibrary& library, double cell_size_m) {
  EstimateCheck c;
  c.cells_equal = voxelsOf(estimate_cells) == voxelsOf(truth);
  ape::PlacedObject t;
  t.object = truth.object;
  t.orientation = truth.orientation;
  t.anchor = {truth.anchor_x, truth.anchor_y};
  library.get(t.object);  // throws for an unknown object
  Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
  const auto& q = estimate.pose.orientation;
  e.linear() = Eigen::Quaterniond(q.w, q.x, q.y, q.z).normalized().toRotationMatrix();
  e.translation() = Eigen::Vector3d(estimate.pose.position.x, estimate.pose.position.y,
                                    estimate.pose.position.z);
  const auto err = ape::perception::poseError(e, t, library, cell_size_m);
  c.translation_m = err.translation_m;
  c.rotation_rad = err.rotation_rad;
  std::ostringstream s;
  s << "estimate: " << describe(estimate_cells, estimate.pose) << " | truth: "
    << describe(truth, truth.pose) << " | cells " << (c.cells_equal ? "equal" : "DIFFER")
    << ", error " << c.translation_m * 1e3 << " mm, " << c.rotation_rad << " rad";
  c.text = s.str();
  return c;
}

EstimateCheck checkEstimate(const active_pose_estimation::ObjectCells& cells,
                            const geometry_msgs::PoseStamped& estimate,
                            const active_pose_estimation::GroundTruth& truth,
                            const ape::ObjectLibrary& library, double cell_size_m) {
  active_pose_estimation::GroundTruth as_truth;
  as_truth.header = estimate.header;
  as_truth.object = cells.object;
  as_truth.anchor_x = cells.anchor_x;
  as_truth.anchor_y = cells.anchor_y;
  as_truth.orientation = cells.orientation;
  as_truth.pose = estimate.pose;
  as_truth.voxel_x = cells.voxel_x;
  as_truth.voxel_y = cells.voxel_y;
  as_truth.voxel_z = cells.voxel_z;
  return checkEstimate(as_truth, estimate, truth, library, cell_size_m);
}

}  // namespace ape_nodes
