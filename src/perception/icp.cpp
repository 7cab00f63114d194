// ICP pose refinement with PCL (pcl::IterativeClosestPoint, point to point). The only
// translation unit of ape_perception that includes PCL.
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/correspondence_estimation.h>
#include <pcl/registration/icp.h>
#include <pcl/registration/transformation_estimation_2D.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

#include "active_pose_estimation/perception/nearest_points.h"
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

std::vector<Eigen::Vector3f> points(const pcl::PointCloud<pcl::PointXYZ>& cloud) {
  std::vector<Eigen::Vector3f> out;
  out.reserve(cloud.size());
  for (const auto& p : cloud) out.push_back(p.getVector3fMap());
  return out;
}

// PCL's ICP (transformations in double) with the number of iterations it ran (a protected
// member of pcl::Registration).
class CountingIcp : public pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ, double> {
 public:
  int iterationsRun() const { return nr_iterations_; }
};

// ICP's correspondences (each source point to its nearest target point within the distance)
// from NearestPoints instead of PCL's default kd-tree search, whose per-query overhead
// (FLANN's matrix wrappers and OpenMP region per point) made ICP a third of a Bullet
// episode. The same pairs up to ties.
class GridCorrespondences
    : public pcl::registration::CorrespondenceEstimationBase<pcl::PointXYZ, pcl::PointXYZ, double> {
 public:
  explicit GridCorrespondences(std::shared_ptr<const NearestPoints> target)
      : target_points_(std::move(target)) {
    corr_name_ = "GridCorrespondences";
  }
  void determineCorrespondences(pcl::Correspondences& out, double max_distance) override {
    out.clear();
    if (!input_) return;
    const float max_sq = static_cast<float>(max_distance * max_distance);
    out.reserve(input_->size());
    for (int i = 0; i < static_cast<int>(input_->size()); ++i) {
      const NearestPoints::Match m = target_points_->nearest((*input_)[i].getVector3fMap());
      if (m.index < 0 || m.squared_distance > max_sq) continue;
      out.emplace_back(i, m.index, m.squared_distance);
    }
  }
  void determineReciprocalCorrespondences(pcl::Correspondences& out,
                                          double max_distance) override {
    determineCorrespondences(out, max_distance);  // not used: ICP here is not reciprocal
  }
  pcl::registration::CorrespondenceEstimationBase<pcl::PointXYZ, pcl::PointXYZ, double>::Ptr
  clone() const override {
    return std::make_shared<GridCorrespondences>(target_points_);
  }

 private:
  std::shared_ptr<const NearestPoints> target_points_;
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
                      double max_correspondence_m, bool planar) {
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
  const auto nearest = std::make_shared<const NearestPoints>(
      points(*target), static_cast<float>(max_correspondence_m));
  CountingIcp icp;
  icp.setCorrespondenceEstimation(std::make_shared<GridCorrespondences>(nearest));
  // The table frame's z is the vertical: PCL's 2D estimate turns about it and shifts along x
  // and y only (it leaves the centroids' z out, so the z shift is 0).
  if (planar)
    icp.setTransformationEstimation(
        std::make_shared<
            pcl::registration::TransformationEstimation2D<pcl::PointXYZ, pcl::PointXYZ, double>>());
  // An empty tree, never filled (force_no_recompute): the correspondences come from
  // `nearest`, and the fitness below too.
  icp.setSearchMethodTarget(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>(), true);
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
  // PCL's getFitnessScore(max_correspondence_m): the mean squared distance of the aligned
  // source points that have a target point within that distance.
  double sum_sq = 0.0;
  int matched = 0;
  for (const auto& p : aligned) {
    const NearestPoints::Match m = nearest->nearest(p.getVector3fMap());
    if (m.index < 0) continue;
    sum_sq += m.squared_distance;
    ++matched;
  }
  result.fitness = matched > 0 ? sum_sq / matched : std::numeric_limits<double>::max();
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
  const auto observed = downsample(observed_target_points, options.downsample_leaf_m);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& p : model) centroid += p;
  if (!model.empty()) centroid /= static_cast<double>(model.size());
  auto moved = [&](const Eigen::Isometry3d& T) {
    std::vector<Eigen::Vector3d> m = model;
    for (auto& p : m) p = T * p;
    return m;
  };
  // The start: the estimate itself, or, with a basin, the turn about the vertical through
  // the centroid whose coarse ICP fits best.
  Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  if (options.basin_deg > 0.0 && !observed.empty()) {
    // The starts' ICP runs on points thinned twice as much, for a third of the iterations:
    // it only has to find the basin.
    const auto coarse = downsample(observed_target_points, 2.0 * options.downsample_leaf_m);
    const int coarse_iterations = std::max(1, options.max_iterations / 3);
    const int steps =
        static_cast<int>(std::floor(options.basin_deg / options.start_step_deg + 1e-9));
    double best_inliers = -1.0;
    for (int k = 0; k <= 2 * steps; ++k) {
      const int turn = (k + 1) / 2 * (k % 2 ? 1 : -1);  // 0, +1, -1, +2, -2, ...
      const double deg = turn * options.start_step_deg;
      if (deg <= -180.0 + 1e-9) continue;  // the same start as +180
      Eigen::Isometry3d S = Eigen::Isometry3d::Identity();
      S.translate(centroid);
      S.rotate(Eigen::AngleAxisd(deg * M_PI / 180.0, Eigen::Vector3d::UnitZ()));
      S.translate(-centroid);
      const IcpResult icp = refineByIcp(coarse, moved(S), coarse_iterations,
                                        2.0 * options.max_correspondence_m, options.planar);
      const Eigen::Isometry3d T = icp.converged ? icp.correction * S : S;
      const double inliers =
          fitQuality(coarse, moved(T), options.inlier_distance_m).inlier_fraction;
      if (inliers > best_inliers + (k == 0 ? 0.0 : 0.02)) {
        best_inliers = inliers;
        start = T;
        out.start_deg = deg;
      }
    }
  }
  out.icp = refineByIcp(observed, moved(start), options.max_iterations,
                        options.max_correspondence_m, options.planar);
  const Eigen::Isometry3d correction =
      out.icp.converged ? out.icp.correction * start : start;
  // How far the correction moves the object: its centroid's shift and the rotation angle.
  out.shift_m = (correction * centroid - centroid).norm();
  out.rotation_rad = Eigen::AngleAxisd(correction.linear()).angle();
  const double max_turn_rad = (options.max_correction_deg + options.basin_deg) * M_PI / 180.0;
  out.corrected = out.icp.converged &&
                  out.shift_m <= options.max_correction_m + options.basin_m &&
                  out.rotation_rad <= max_turn_rad;
  if (out.corrected) {
    out.pose = correction * out.discrete;
    out.icp.correction = correction;
  }
  out.fit = fitQuality(observed, out.corrected ? moved(correction) : model,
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
  // Every observed point counts with its nearest model point, however far (a wrong estimate);
  // the grid's cells are sized for the inlier distance, where most points are.
  const NearestPoints tree(points(*toCloud(model, centre)),
                           4.0f * static_cast<float>(inlier_distance_m));
  double sum_sq = 0.0;
  int inliers = 0;
  for (const auto& p : observed) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3f c = (p - centre).cast<float>();
    const float sq = tree.nearest(c, std::numeric_limits<float>::infinity()).squared_distance;
    ++q.points;
    sum_sq += sq;
    if (sq <= inlier_distance_m * inlier_distance_m) ++inliers;
  }
  if (q.points > 0) {
    q.rms_m = std::sqrt(sum_sq / q.points);
    q.inlier_fraction = static_cast<double>(inliers) / q.points;
  }
  return q;
}

}  // namespace perception
}  // namespace ape
