#include "active_pose_estimation/sim/panda.h"

#include "active_pose_estimation/core/camera.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/QR>
#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/frames.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <urdf/model.h>

namespace ape::sim {
namespace {

constexpr char kBaseLink[] = "panda_link0";
constexpr char kTipLink[] = "camera_optical_frame";
constexpr double kTwoPi = 2.0 * M_PI;

using Matrix67 = Eigen::Matrix<double, 6, kPandaJoints>;
using Vector6 = Eigen::Matrix<double, 6, 1>;

KDL::Frame toKdl(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d p = T.translation();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(p.x(), p.y(), p.z()));
}

Eigen::Isometry3d fromKdl(const KDL::Frame& F) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = F.M(r, c);
    T.translation()(r) = F.p(r);
  }
  return T;
}

KDL::JntArray toKdl(const Joints& q) {
  KDL::JntArray a(kPandaJoints);
  a.data = q;
  return a;
}

}  // namespace

struct PandaKinematics::Impl {
  KDL::Chain chain;
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
  std::unique_ptr<KDL::ChainJntToJacSolver> jac;
  std::unique_ptr<KDL::ChainIkSolverPos_LMA> lma;
  KDL::JntArray q_kdl{kPandaJoints};
  KDL::Jacobian jac_kdl{kPandaJoints};

  KDL::Frame fkBase(const Joints& q) {
    q_kdl.data = q;
    KDL::Frame F;
    fk->JntToCart(q_kdl, F);
    return F;
  }
  Matrix67 jacobian(const Joints& q) {
    q_kdl.data = q;
    jac->JntToJac(q_kdl, jac_kdl);
    return jac_kdl.data;
  }
};

PandaKinematics::PandaKinematics(const std::string& urdf_path,
                                 const Eigen::Isometry3d& table_T_base,
                                 const IkOptions& ik_options)
    : impl_(std::make_unique<Impl>()), table_T_base_(table_T_base), ik_options_(ik_options) {
  if (urdf_path.empty()) throw std::invalid_argument("urdf_path: empty path");
  {
    std::ifstream probe(urdf_path);
    if (!probe.good())
      throw std::invalid_argument("urdf_path: cannot open '" + urdf_path + "'");
  }
  if (!(ik_options_.trace_step_rad > 0.0) || ik_options_.max_trace_steps < 0 ||
      !(ik_options_.position_tolerance_m > 0.0) || !(ik_options_.orientation_tolerance_rad > 0.0))
    throw std::invalid_argument(
        "ik_options: tolerances and trace_step_rad must be > 0, max_trace_steps >= 0");
  urdf::Model model;
  if (!model.initFile(urdf_path))
    throw std::invalid_argument("urdf_path: '" + urdf_path + "' is not a valid URDF");
  KDL::Tree tree;
  if (!kdl_parser::treeFromUrdfModel(model, tree))
    throw std::runtime_error("urdf_path: '" + urdf_path + "': kdl_parser could not build a tree");
  if (!tree.getChain(kBaseLink, kTipLink, impl_->chain))
    throw std::runtime_error("urdf_path: '" + urdf_path + "' has no chain " + kBaseLink + " -> " +
                             kTipLink);
  if (impl_->chain.getNrOfJoints() != kPandaJoints)
    throw std::runtime_error("urdf_path: chain " + std::string(kBaseLink) + " -> " + kTipLink +
                             " has " + std::to_string(impl_->chain.getNrOfJoints()) +
                             " joints, expected 7");
  int k = 0;
  for (const KDL::Segment& seg : impl_->chain.segments) {
    if (seg.getJoint().getType() == KDL::Joint::None) continue;
    const std::string name = seg.getJoint().getName();
    const auto joint = model.getJoint(name);
    if (!joint || joint->type != urdf::Joint::REVOLUTE || !joint->limits)
      throw std::runtime_error("urdf_path: joint '" + name + "' must be revolute with limits");
    joint_names_[k] = name;
    lower_(k) = joint->limits->lower;
    upper_(k) = joint->limits->upper;
    if (!(lower_(k) < upper_(k)))
      throw std::runtime_error("urdf_path: joint '" + name + "' has lower >= upper limit");
    ++k;
  }
  impl_->fk = std::make_unique<KDL::ChainFkSolverPos_recursive>(impl_->chain);
  impl_->jac = std::make_unique<KDL::ChainJntToJacSolver>(impl_->chain);
  impl_->lma = std::make_unique<KDL::ChainIkSolverPos_LMA>(impl_->chain, 1e-9, 300, 1e-12);
}

PandaKinematics::~PandaKinematics() = default;
PandaKinematics::PandaKinematics(PandaKinematics&&) noexcept = default;
PandaKinematics& PandaKinematics::operator=(PandaKinematics&&) noexcept = default;

Eigen::Isometry3d PandaKinematics::basePose(const Eigen::Vector3d& position_m, double yaw_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = position_m;
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

Eigen::Isometry3d PandaKinematics::cameraDownPose(double x_m, double y_m, double height_m) {
  CameraSpec down;
  down.height_m = height_m;
  return cameraPoseAt(x_m, y_m, down);
}

Eigen::Isometry3d PandaKinematics::forwardKinematics(const Joints& q) const {
  return table_T_base_ * fromKdl(impl_->fkBase(q));
}

double PandaKinematics::limitMargin(const Joints& q) const {
  return (q - lower_).cwiseMin(upper_ - q).minCoeff();
}

Joints PandaKinematics::homeJoints() const {
  Joints q;
  q << 0.0, -0.3, 0.0, -2.2, 0.0, 2.0, M_PI / 4;
  return q.cwiseMax(lower_).cwiseMin(upper_);
}

namespace {

// Everything the IK needs while solving one target, kept out of the header.
class IkWork {
 public:
  IkWork(PandaKinematics::Impl& impl, const KDL::Frame& target, const IkOptions& options,
         const Joints& lower, const Joints& upper)
      : impl_(impl), target_(target), options_(options), lower_(lower), upper_(upper) {}

  // Each joint's angle modulo 2 pi, nearest the middle of its range.
  Joints wrapped(const Joints& q) const {
    Joints out = q;
    for (int i = 0; i < kPandaJoints; ++i) {
      const double mid = 0.5 * (lower_(i) + upper_(i));
      out(i) = q(i) - kTwoPi * std::round((q(i) - mid) / kTwoPi);
    }
    return out;
  }
  double margin(const Joints& q) const {
    const Joints w = wrapped(q);
    return (w - lower_).cwiseMin(upper_ - w).minCoeff();
  }

  Vector6 error(const Joints& q) {
    const KDL::Twist t = KDL::diff(impl_.fkBase(q), target_);
    Vector6 e;
    e << t.vel.x(), t.vel.y(), t.vel.z(), t.rot.x(), t.rot.y(), t.rot.z();
    return e;
  }
  bool converged(const Vector6& e) const {
    return e.head<3>().norm() <= options_.position_tolerance_m &&
           e.tail<3>().norm() <= options_.orientation_tolerance_rad;
  }

  // Gauss-Newton back onto the target pose (damped least squares, minimum-norm steps).
  bool correct(Joints& q, int max_iterations = 12) {
    for (int it = 0; it < max_iterations; ++it) {
      const Vector6 e = error(q);
      if (converged(e)) return true;
      const Matrix67 J = impl_.jacobian(q);
      Eigen::Matrix<double, 6, 6> JJt = J * J.transpose();
      JJt.diagonal().array() += 1e-10;
      q += J.transpose() * JJt.ldlt().solve(e);
    }
    return converged(error(q));
  }

  // Unit vector spanning the null space of the Jacobian (the self-motion direction): the
  // last column of Q in J^T = Q R.
  Joints nullDirection(const Joints& q) {
    const Eigen::Matrix<double, kPandaJoints, 6> Jt = impl_.jacobian(q).transpose();
    Eigen::HouseholderQR<Eigen::Matrix<double, kPandaJoints, 6>> qr(Jt);
    Joints e = Joints::Zero();
    e(kPandaJoints - 1) = 1.0;
    return qr.householderQ() * e;
  }

  // True if q (wrapped) lies within `radius` of a point already visited by a walk.
  bool visitedNear(const Joints& q, double radius) const {
    const Joints w = wrapped(q);
    for (const Joints& v : visited_)
      if ((v - w).norm() < radius) return true;
    return false;
  }

  // Walks the self-motion manifold through q0 in both directions and returns the point with
  // the largest limit margin, refined by a shrinking-step local search.
  Joints bestOnSelfMotion(const Joints& q0) {
    Joints best = q0;
    double best_margin = margin(q0);
    const double h = options_.trace_step_rad;
    const double exit_margin = std::min(options_.trace_exit_margin_rad, best_margin - h);
    for (int dir : {+1, -1}) {
      Joints q = q0;
      Joints n_prev = dir * nullDirection(q0);
      for (int s = 0; s < options_.max_trace_steps; ++s) {
        Joints n = nullDirection(q);
        if (n.dot(n_prev) < 0.0) n = -n;
        Joints next = q + h * n;
        if (!correct(next)) break;
        n_prev = n;
        q = next;
        const double m = margin(q);
        if (m > best_margin) {
          best_margin = m;
          best = q;
        }
        visited_.push_back(wrapped(q));
        if (m < exit_margin) break;  // left the joint limits (or got worse than the start)
        if (s > 4 && (wrapped(q) - wrapped(q0)).norm() < 0.75 * h) break;  // closed the loop
      }
    }
    // Local refinement around the best sample.
    for (double step = 0.5 * h; step > 1e-4; step *= 0.5) {
      bool improved = true;
      while (improved) {
        improved = false;
        const Joints n = nullDirection(best);
        for (int dir : {+1, -1}) {
          Joints cand = best + dir * step * n;
          if (!correct(cand)) continue;
          const double m = margin(cand);
          if (m > best_margin) {
            best_margin = m;
            best = cand;
            improved = true;
            break;
          }
        }
      }
    }
    return best;
  }

  // LMA from `seed`, polished; nullopt if it does not converge.
  std::optional<Joints> solveFrom(const Joints& seed) {
    KDL::JntArray out(kPandaJoints);
    impl_.lma->CartToJnt(toKdl(seed), target_, out);
    Joints q = out.data;
    if (!q.allFinite()) return std::nullopt;
    if (!correct(q, 30)) return std::nullopt;
    return q;
  }

 private:
  PandaKinematics::Impl& impl_;
  KDL::Frame target_;
  const IkOptions& options_;
  const Joints& lower_;
  const Joints& upper_;
  std::vector<Joints> visited_;  ///< wrapped points of all walks so far
};

}  // namespace

std::optional<Joints> PandaKinematics::solveCameraOver(double x_m, double y_m, double height_m,
                                                       const Joints& seed) const {
  return solve(cameraDownPose(x_m, y_m, height_m), seed);
}

std::optional<Joints> PandaKinematics::solve(const Eigen::Isometry3d& table_T_camera,
                                             const Joints& seed) const {
  try {
    if (!seed.allFinite() || !table_T_camera.matrix().allFinite()) return std::nullopt;
    const KDL::Frame target = toKdl(table_T_base_.inverse() * table_T_camera);
    IkWork work(*impl_, target, ik_options_, lower_, upper_);

    std::vector<Joints> seeds{seed};
    // Extra seeds: elbow up, swung to either side, and with the wrist flipped; they land on
    // the other branches of the self-motion that a single seed cannot reach.
    const double kSeeds[][kPandaJoints] = {
        {0.0, -0.3, 0.0, -2.2, 0.0, 2.0, M_PI / 4},  {1.2, -0.3, -1.2, -2.2, 0.0, 2.0, 0.0},
        {-1.2, -0.3, 1.2, -2.2, 0.0, 2.0, 0.0},      {0.0, 0.3, 0.0, -1.8, 0.0, 2.2, 0.0},
        {1.0, 0.2, 1.0, -2.0, -1.5, 1.5, 0.0},       {-1.0, 0.2, -1.0, -2.0, 1.5, 1.5, 0.0}};
    for (const auto& s : kSeeds) seeds.push_back(Eigen::Map<const Joints>(s));

    std::optional<Joints> best;
    double best_margin = -1e9;
    std::vector<Joints> visited;
    for (std::size_t k = 0; k < seeds.size(); ++k) {
      const std::optional<Joints> start = work.solveFrom(seeds[k]);
      if (!start) continue;
      // A start on a self-motion curve already walked adds nothing.
      if (k > 0 && work.visitedNear(*start, 1.5 * ik_options_.trace_step_rad)) continue;
      const Joints q = work.wrapped(work.bestOnSelfMotion(*start));
      const double m = work.margin(q);
      // The caller's seed (k == 0) keeps its branch unless another is clearly better.
      const double bonus = (k == 0) ? ik_options_.continuity_slack_rad : 0.0;
      if (m + bonus > best_margin) {
        best_margin = m + bonus;
        best = q;
      }
    }
    if (!best || !withinLimits(*best)) return std::nullopt;
    if (!work.converged(work.error(*best))) return std::nullopt;
    return best;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

}  // namespace ape::sim
