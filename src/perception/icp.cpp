// ICP pose refinement with PCL (pcl::IterativeClosestPoint, point to point). The only
// translation unit of ape_perception that includes PCL.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/registration/icp.h>

#include <cmath>
#include <stdexcept>


#include "active_pose_estimation/perception/perception.h"

namespace ape {
namespace perception {

namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr toCloud(const std::vector<Eigen::Vector3d>& points,
                                            const Eigen::Vector3d& origin) {
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZ>);
  cloud->reserve(points.size());
  for (const auto& p : points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3d q = p - origin;  // centred: float precision stays well below 1 um
    cloud->push_back(pcl::PointXYZ(static_cast<float>(q.x()), static_cast<float>(q.y()),
                                   static_cast<float>(q.z())));
  }
  return cloud;
}

// PCL's ICP (transformations in double) with the number of iterations it ran (a protected
// member of pcl::Registration).
class CountingIcp : public pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ, double> {
 public:
  int iterationsRun() const { return nr_iterations_; }
};

// The mean of the finite points (zero when there is none); *count: how many.
Eigen::Vector3d finiteCentroid(const std::vector<Eigen::Vector3d>& points, int* count) {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  int n = 0;
  for (const auto& p : points)
    if (p.allFinite()) {
      centre += p;
      ++n;
    }
  *count = n;
  return n > 0 ? Eigen::Vector3d(centre / n) : centre;
}
}  // namespace

IcpResult refineByIcp(const std::vector<Eigen::Vector3d>& observed,
                      const std::vector<Eigen::Vector3d>& model, int max_iterations,
                      double max_correspondence_m) {
  if (max_iterations < 1) throw std::invalid_argument("refineByIcp: max_iterations must be >= 1");
  if (!(max_correspondence_m > 0))
    throw std::invalid_argument("refineByIcp: max_correspondence_m must be > 0");
  IcpResult result;
  // Work about the model's centroid, in float (PCL's point type).
  int n = 0;
  const Eigen::Vector3d centre = finiteCentroid(model, &n);
  const auto source = toCloud(observed, centre);
  const auto target = toCloud(model, centre);
  if (source->size() < 3 || target->size() < 3) return result;

  // Observed points onto the model: every observed point lies on a model face.
  CountingIcp icp;
  icp.setInputSource(source);
  icp.setInputTarget(target);
  icp.setMaximumIterations(max_iterations);
  icp.setMaxCorrespondenceDistance(max_correspondence_m);
  icp.setTransformationEpsilon(1e-12);
  icp.setEuclideanFitnessEpsilon(1e-12);
  // Stop on a settled transformation or relative error, not on an absolute change of the error
  // (PCL's absolute criterion, 1e-12 m^2 by default, would stop mid-way at our scale.)
  icp.getConvergeCriteria()->setAbsoluteMSE(0.0);
  pcl::PointCloud<pcl::PointXYZ> aligned;
  icp.align(aligned);
  result.converged = icp.hasConverged();
  result.fitness = icp.getFitnessScore(max_correspondence_m);
  result.iterations = icp.iterationsRun();
  if (!result.converged) return result;
  // T maps observed (centred) to model (centred); the model's correction is its inverse,
  // conjugated back to the table frame.
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  const Eigen::Matrix4d M = icp.getFinalTransformation();
  T.linear() = M.topLeftCorner<3, 3>();
  T.translation() = M.topRightCorner<3, 1>();
  // Re-orthonormalise (float accumulation).
  const Eigen::Quaterniond qn(T.linear());
  T.linear() = qn.normalized().toRotationMatrix();
  Eigen::Isometry3d shift = Eigen::Isometry3d::Identity();
  shift.translation() = centre;
  result.correction = shift * T.inverse() * shift.inverse();
  return result;
}

RefinedPose refineEstimate(const PlacedObject& estimate, const ObjectLibrary& lib,
                           double cell_size_m,
                           const std::vector<Eigen::Vector3d>& observed_target_points,
                           const IcpOptions& options) {
  RefinedPose out;
  out.discrete = objectPose(estimate, lib, cell_size_m);
  out.pose = out.discrete;
  const auto model = modelCloud(estimate.voxels(lib), cell_size_m, options.model_samples_per_edge);
  out.icp = refineByIcp(downsample(observed_target_points, options.downsample_leaf_m), model,
                        options.max_iterations, options.max_correspondence_m);
  // How far the correction moves the object: its centroid's shift and the rotation angle.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : model) centroid += p;
  if (!model.empty()) centroid /= static_cast<double>(model.size());
  out.shift_m = (out.icp.correction * centroid - centroid).norm();
  out.rotation_rad = Eigen::AngleAxisd(out.icp.correction.linear()).angle();
  out.corrected = out.icp.converged && out.shift_m <= options.max_correction_m &&
                  out.rotation_rad <= options.max_correction_deg * M_PI / 180.0;
  if (out.corrected) out.pose = out.icp.correction * out.discrete;
  std::vector<Eigen::Vector3d> final_model = model;
  if (out.corrected)
    for (auto& p : final_model) p = out.icp.correction * p;
  out.fit = fitQuality(downsample(observed_target_points, options.downsample_leaf_m), final_model,
                       options.inlier_distance_m);
  return out;
}

FitQuality fitQuality(const std::vector<Eigen::Vector3d>& observed,
                      const std::vector<Eigen::Vector3d>& model, double inlier_distance_m) {
  if (!(inlier_distance_m > 0))
    throw std::invalid_argument("fitQuality: inlier_distance_m must be > 0");
  FitQuality q;
  int n = 0;
  const Eigen::Vector3d centre = finiteCentroid(model, &n);
  if (n == 0) return q;
  pcl::KdTreeFLANN<pcl::PointXYZ> tree;
  tree.setInputCloud(toCloud(model, centre));
  std::vector<int> index(1);
  std::vector<float> sq(1);
  double sum_sq = 0.0;
  int inliers = 0;
  for (const auto& p : observed) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3d c = p - centre;
    const pcl::PointXYZ query(static_cast<float>(c.x()), static_cast<float>(c.y()),
                              static_cast<float>(c.z()));
    if (tree.nearestKSearch(query, 1, index, sq) < 1) continue;
    ++q.points;
    sum_sq += sq[0];
    if (sq[0] <= inlier_distance_m * inlier_distance_m) ++inliers;
  }
  if (q.points > 0) {
    q.rms_m = std::sqrt(sum_sq / q.points);
    q.inlier_fraction = static_cast<double>(inliers) / q.points;
  }
  return q;
}

}  // namespace perception
}  // namespace ape
