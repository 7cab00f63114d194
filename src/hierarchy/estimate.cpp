#include "active_pose_estimation/hierarchy/estimate.h"

#include <algorithm>
#include <cmath>
#include <exception>

namespace ape {

double PoseEstimate::positionSpreadM() const {
  return std::sqrt(std::max(0.0, covariance[0] + covariance[7] + covariance[14]));
}

namespace {

std::array<double, 36> beliefCovariance(const PoseEpisode& pose, const ObjectLibrary& lib,
                                        double cell_size_m, const Eigen::Isometry3d& estimate,
                                        double fit_rms_m) {
  Eigen::Matrix<double, 6, 6> C = Eigen::Matrix<double, 6, 6>::Zero();
  const auto& belief = pose.episode().planner().belief();
  for (size_t i = 0; i < belief.particles.size(); ++i) {
    const Eigen::Isometry3d p =
        perception::objectPose(pose.poses()[belief.particles[i].hypothesis].pose, lib, cell_size_m);
    Eigen::Matrix<double, 6, 1> d;
    d.head<3>() = p.translation() - estimate.translation();
    const Eigen::AngleAxisd r(estimate.linear().transpose() * p.linear());
    d.tail<3>() = r.angle() * r.axis();
    C += belief.weights[i] * d * d.transpose();
  }
  const double var_t = fit_rms_m * fit_rms_m;
  for (int k = 0; k < 3; ++k) {
    C(k, k) += var_t;
    C(k + 3, k + 3) += var_t / (cell_size_m * cell_size_m);
  }
  std::array<double, 36> out{};
  for (int r = 0; r < 6; ++r)
    for (int c = 0; c < 6; ++c) out[6 * r + c] = C(r, c);
  return out;
}

// The points within half a cell of the voxels' cubes (metres, table frame; cells of
// `cell_size_m`): with objects of the target's colour a free cell apart, none of theirs.
std::vector<Eigen::Vector3d> pointsNear(const std::vector<Eigen::Vector3d>& points,
                                        const std::vector<Cell3>& voxels, double cell_size_m) {
  std::vector<Eigen::Vector3d> out;
  for (const Eigen::Vector3d& p : points) {
    const Eigen::Vector3d c = p / cell_size_m;  // in cells
    for (const Cell3& v : voxels) {
      if (std::abs(c.x() - (v.x + 0.5)) <= 1.0 && std::abs(c.y() - (v.y + 0.5)) <= 1.0 &&
          std::abs(c.z() - (v.z + 0.5)) <= 1.0) {
        out.push_back(p);
        break;
      }
    }
  }
  return out;
}

}  // namespace

std::optional<PoseEstimate> finalEstimate(const PoseEpisode& pose, const ObjectLibrary& lib,
                                          double cell_size_m,
                                          const std::vector<Eigen::Vector3d>& target_points,
                                          const perception::IcpOptions& icp) {
  const pomcp::BeliefSummary summary = pose.episode().summary();
  if (summary.top_hypothesis < 0) return std::nullopt;
  PoseEstimate e;
  e.discrete = pose.estimatedPose();
  e.voxels = pose.estimatedVoxels(lib);
  e.top_share = summary.top_share;
  e.refined.discrete = e.refined.pose = perception::objectPose(e.discrete, lib, cell_size_m);
  // Other objects may show the target's colour: the refinement takes the estimate's points.
  const bool same_colour = pose.model().shared().error.same_colour_distractors;
  const std::vector<Eigen::Vector3d> near = same_colour
                                                ? pointsNear(target_points, e.voxels, cell_size_m)
                                                : std::vector<Eigen::Vector3d>{};
  try {
    e.refined = perception::refineEstimate(e.discrete, lib, cell_size_m,
                                           same_colour ? near : target_points, icp);
  } catch (const std::exception& ex) {
    e.refinement_error = ex.what();
  }
  e.covariance = beliefCovariance(pose, lib, cell_size_m, e.refined.pose, e.refined.fit.rms_m);
  // A share summed from normalised weights can exceed 1 by a rounding error (1 + 2e-16 seen).
  e.confidence = std::clamp(e.top_share * e.refined.fit.inlier_fraction, 0.0, 1.0);
  return e;
}

}  // namespace ape
