// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/calibration/mount_calibrator.hpp"

#include <fmt/format.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <optional>

#include "omniprof/core/errors.hpp"
#include "omniprof/core/thread_pool.hpp"
#include "surface_grid.hpp"

namespace omniprof {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

// Later rounds take correspondences within this many robust sigmas of the last round ...
constexpr double kGateSigmas = 10.0;
// ... against patches whose points lie closer than this many to their plane (RMS): a
// patch over an edge can be flat enough by its eigenvalues and still bias the mount.
constexpr double kThicknessSigmas = 2.0;
// The far patch and the point's own pass agree in normal within 10 degrees.
const double kParallel = std::cos(10.0 * std::numbers::pi / 180.0);
// Reweightings of the linearised residuals per correspondence search, at most.
constexpr int kReweightings = 100;

void validate(const MountCalibrationOptions& o) {
  const auto require = [](bool ok, const char* key, const char* what) {
    if (!ok) throw ConfigError(key, what);
  };
  require(o.min_gap >= 1, "min_gap", "must be >= 1");
  require(o.query_stride >= 1, "query_stride", "must be >= 1");
  require(o.search_radius > 0, "search_radius", "must be > 0");
  require(o.planarity > 0 && o.planarity < 1, "planarity", "must be in (0, 1)");
  require(o.max_distance > 0, "max_distance", "must be > 0");
  require(o.loss_scale > 0, "loss_scale", "must be > 0");
  require(o.point_sigma > 0, "point_sigma", "must be > 0");
  require(o.max_rounds >= 1, "max_rounds", "must be >= 1");
  require(o.tolerance > 0, "tolerance", "must be > 0");
  require(o.lever > 0, "lever", "must be > 0");
  require(o.degeneracy_ratio > 0 && o.degeneracy_ratio < 1, "degeneracy_ratio", "must be in (0, 1)");
  require(o.threads >= 1, "threads", "must be >= 1");
}

Eigen::Matrix3d rotation(const Eigen::Vector3d& w) {
  if (!(w.norm() > 0)) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(w.norm(), w / w.norm()).toRotationMatrix();
}

// (R(omega) R_start, t_start + v): rotation about the sensor's origin, lever arm in the base frame.
Eigen::Isometry3d mount_at(const Eigen::Isometry3d& start, const Vector6& x) {
  Eigen::Isometry3d m = start;
  m.linear() = rotation(x.head<3>()) * start.linear();
  m.translation() = start.translation() + x.tail<3>();
  return m;
}

// A point-to-plane residual and its Jacobian in (omega * lever, v).
struct Row {
  Vector6 j;
  double r = 0;
};

// Which correspondences a round takes, metres.
struct Gate {
  double distance = 0;   // of the point from the patch's plane
  double thickness = 0;  // RMS of the patch's points about it
};

// The residuals of one linearisation at the trial mount (step zero).
struct Residuals {
  std::vector<Row> rows;
  double rms = 0;    // unweighted, metres
  double sigma = 0;  // robust (1.4826 MAD), metres
};

// The normal equations of the linearised residuals r + J step under the Cauchy loss.
struct NormalEquations {
  Matrix6 h = Matrix6::Zero();
  Vector6 g = Vector6::Zero();
  double variance = 0;  // weighted sum of squares over (weights - parameters)
};

Residuals statistics(std::vector<Row> rows) {
  Residuals out;
  out.rows = std::move(rows);
  if (out.rows.empty()) return out;
  std::vector<double> magnitudes;
  double squares = 0;
  for (const auto& row : out.rows) {
    magnitudes.push_back(std::abs(row.r));
    squares += row.r * row.r;
  }
  out.rms = std::sqrt(squares / static_cast<double>(out.rows.size()));
  const auto middle = magnitudes.begin() + static_cast<std::ptrdiff_t>(magnitudes.size() / 2);
  std::nth_element(magnitudes.begin(), middle, magnitudes.end());
  out.sigma = 1.4826 * *middle;
  return out;
}

NormalEquations normal_equations(const std::vector<Row>& rows, const Vector6& step, double scale) {
  NormalEquations n;
  double weights = 0, weighted = 0;
  for (const auto& row : rows) {
    const double r = row.r + row.j.dot(step);
    const double w = 1.0 / (1.0 + std::pow(r / scale, 2));
    n.h += w * row.j * row.j.transpose();
    n.g += w * row.j * r;
    weights += w;
    weighted += w * r * r;
  }
  n.variance = weighted / std::max(weights - 6.0, 1.0);
  return n;
}

// The drive's points, posed at a trial mount and matched against the patches of far profiles.
class MountProblem {
 public:
  MountProblem(const std::vector<ScanProfile>& profiles, const MountCalibrationOptions& o)
      : profiles_(profiles), o_(o), grid_(o.search_radius), pool_(o.threads) {
    for (std::uint32_t f = 0; f < profiles.size(); ++f) {
      for (const auto& p : profiles[f].points) sensor_.push_back({p.cast<double>(), f});
    }
    query_.planarity = o.planarity;
    query_.gap = static_cast<std::uint32_t>(o.min_gap);
    own_.planarity = o.planarity;
    own_.gap = 0;
    own_.reach = query_.gap - 1;
  }

  Residuals linearise(const Eigen::Isometry3d& mount, const Gate& gate) {
    pose(mount);
    grid_.patches(queries_, query_, pool_, patches_);
    // A point must lie on a flat surface as its own pass saw it: a floor point by a wall,
    // matched to the wall as another pass saw it, is not an error of the mount.
    grid_.patches(queries_, own_, pool_, own_patches_);
    rows_.assign(queries_.size(), std::nullopt);
    const std::size_t chunks =
        std::min<std::size_t>(queries_.size(), static_cast<std::size_t>(pool_.size()) * 8);
    pool_.parallel_for(chunks, [&](std::size_t c) {
      std::vector<calib::PatchMember> members;
      for (std::size_t i = c * queries_.size() / chunks; i < (c + 1) * queries_.size() / chunks; ++i) {
        if (patches_[i] && own_patches_[i] &&
            std::abs(patches_[i]->normal.dot(own_patches_[i]->normal)) > kParallel)
          rows_[i] = row(i, *patches_[i], mount, gate, members);
      }
    });
    std::vector<Row> rows;
    for (const auto& r : rows_) {
      if (r) rows.push_back(*r);
    }
    return statistics(std::move(rows));
  }

 private:
  struct SensorPoint {
    Eigen::Vector3d point;
    std::uint32_t frame;
  };

  void pose(const Eigen::Isometry3d& mount) {
    std::vector<Eigen::Isometry3d> world_sensor;
    for (const auto& p : profiles_) world_sensor.push_back(p.world_base * mount);
    grid_.clear();
    queries_.clear();
    for (std::size_t i = 0; i < sensor_.size(); ++i) {
      const calib::PatchPoint p{world_sensor[sensor_[i].frame] * sensor_[i].point, sensor_[i].frame};
      grid_.add(p.point, p.frame);
      if (i % static_cast<std::size_t>(o_.query_stride) == 0) queries_.push_back(p);
    }
    grid_.build();
  }

  // d(world point)/d(omega, v) projected on the patch normal, for a point of frame f
  // whose offset from the sensor's origin is `arm` (base frame).
  Vector6 projected(const Eigen::Vector3d& n, std::uint32_t f, const Eigen::Vector3d& arm) const {
    const Eigen::Vector3d a = profiles_[f].world_base.linear().transpose() * n;
    Vector6 j;
    j << arm.cross(a), a;
    return j;
  }

  Eigen::Vector3d arm(const Eigen::Vector3d& world, std::uint32_t f, const Eigen::Isometry3d& mount) const {
    return profiles_[f].world_base.inverse() * world - mount.translation();
  }

  // The point's residual and its Jacobian, in which the patch moves with the mount too:
  // its points move differently (each with its own pose), so the plane is displaced by a
  // linear fit of their normal motion over the patch, read at the point (which also tilts
  // the plane; a rigid turn of the patch would miss the shear of a pass along it).
  std::optional<Row> row(std::size_t i, const calib::PlanePatch& patch, const Eigen::Isometry3d& mount,
                         const Gate& gate, std::vector<calib::PatchMember>& members) const {
    const Eigen::Vector3d& n = patch.normal;
    const Eigen::Vector3d d = queries_[i].point - patch.centroid;
    const double r = n.dot(d);
    if (!(std::abs(r) <= gate.distance)) return std::nullopt;
    grid_.members(queries_[i], query_, members);
    const Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    Eigen::Matrix<double, 3, 6> rhs = Eigen::Matrix<double, 3, 6>::Zero();
    double thickness = 0;
    for (const auto& m : members) {
      thickness += std::pow(n.dot(m.point - patch.centroid), 2);
      const Eigen::Vector3d at(1, e1.dot(m.point - patch.centroid), e2.dot(m.point - patch.centroid));
      normal += at * at.transpose();
      rhs += at * projected(n, m.frame, arm(m.point, m.frame, mount)).transpose();
    }
    if (!(thickness <= std::pow(gate.thickness, 2) * static_cast<double>(members.size())))
      return std::nullopt;
    const Eigen::LDLT<Eigen::Matrix3d> fit(normal);
    if (fit.info() != Eigen::Success || !(fit.rcond() > 1e-9)) return std::nullopt;
    const Eigen::Vector3d at(1, e1.dot(d), e2.dot(d));
    const std::uint32_t f = queries_[i].frame;
    Vector6 j =
        projected(n, f, arm(queries_[i].point, f, mount)) - (at.transpose() * fit.solve(rhs)).transpose();
    j.head<3>() /= o_.lever;
    return Row{j, r};
  }

  const std::vector<ScanProfile>& profiles_;
  const MountCalibrationOptions& o_;
  calib::SurfaceGrid grid_;
  ThreadPool pool_;
  calib::PatchQuery query_, own_;
  std::vector<SensorPoint> sensor_;
  std::vector<calib::PatchPoint> queries_;  // the points whose residuals are taken
  std::vector<std::optional<calib::PlanePatch>> patches_, own_patches_;
  std::vector<std::optional<Row>> rows_;
};

// The eigen-analysis of the normal equations: the determined directions, the step in
// them, and which named parameters the rest are.
struct Subspace {
  Vector6 step = Vector6::Zero();     // (omega * lever, v)
  Matrix6 inverse = Matrix6::Zero();  // pseudo-inverse of h over the determined directions
  std::array<bool, 6> determined{};
  std::vector<std::string> held;
};

Subspace solve(const NormalEquations& l, double ratio) {
  const Eigen::SelfAdjointEigenSolver<Matrix6> eig(l.h);
  const double largest = eig.eigenvalues()(5);
  Subspace s;
  s.determined.fill(true);
  for (int k = 0; k < 6; ++k) {
    const Vector6 e = eig.eigenvectors().col(k);
    const double lambda = eig.eigenvalues()(k);
    if (lambda > ratio * largest && largest > 0) {
      s.step -= e * e.dot(l.g) / lambda;
      s.inverse += e * e.transpose() / lambda;
      continue;
    }
    int dominant = 0;
    e.cwiseAbs().maxCoeff(&dominant);
    s.determined[static_cast<std::size_t>(dominant)] = false;
    s.held.emplace_back(kMountParameters[static_cast<std::size_t>(dominant)]);
  }
  return s;
}

// A step's length in predicted sigmas of the mount (Mahalanobis).
double sigmas(const Vector6& step, const NormalEquations& n) {
  return std::sqrt(step.dot(n.h * step) / std::max(n.variance, 1e-300));
}

// The step of one linearisation: iteratively reweighted least squares on its linear
// residuals (cheap, so the robust weights settle before the next, costly, correspondence
// search). Also the final normal equations and their subspace.
struct Step {
  Vector6 x = Vector6::Zero();  // (omega * lever, v)
  NormalEquations normal;
  Subspace subspace;
};

Step robust_step(const Residuals& r, const MountCalibrationOptions& o) {
  // Not below the stated noise: the residuals that carry a weak direction are larger
  // than the bulk until it is solved, and a tighter loss would discount them.
  const double scale = o.loss_scale * std::max(r.sigma, o.point_sigma);
  Step s;
  for (int i = 0; i < kReweightings; ++i) {
    s.normal = normal_equations(r.rows, s.x, scale);
    s.subspace = solve(s.normal, o.degeneracy_ratio);
    s.x += s.subspace.step;
    if (sigmas(s.subspace.step, s.normal) < o.tolerance) break;
  }
  return s;
}

Vector6 compose(const Vector6& x, Vector6 step, double lever) {
  step.head<3>() /= lever;
  const Eigen::AngleAxisd turned(rotation(step.head<3>()) * rotation(x.head<3>()));
  Vector6 out;
  out << turned.angle() * turned.axis(), x.tail<3>() + step.tail<3>();
  return out;
}

}  // namespace

MountCalibrator::MountCalibrator(MountCalibrationOptions options) : options_(options) { validate(options_); }

MountCalibration MountCalibrator::calibrate(const std::vector<ScanProfile>& profiles,
                                            const Eigen::Isometry3d& start) const {
  const auto t0 = std::chrono::steady_clock::now();
  MountProblem problem(profiles, options_);
  MountCalibration out;
  out.start = start;
  Vector6 x = Vector6::Zero();
  Gate gate{options_.max_distance, options_.max_distance};
  Residuals r;
  Step s;
  for (out.rounds = 1;; ++out.rounds) {
    if (options_.stop != nullptr && options_.stop->load()) {
      throw Interrupted(fmt::format("interrupted while calibrating the mount (round {})", out.rounds));
    }
    r = problem.linearise(mount_at(start, x), gate);
    if (out.rounds == 1) out.rms_before = r.rms;
    s = robust_step(r, options_);
    if (r.rows.empty() || s.subspace.held.size() == 6) {
      throw CalibrationError(
          "the drive determines none of the mount's parameters: no flat surface is seen again from elsewhere "
          "(a straight drive, or odometry too rough for one pass to look flat: process --refine); drive with "
          "turns past walls, floor and ceiling");
    }
    x = compose(x, s.x, options_.lever);
    gate.distance = std::min(options_.max_distance, kGateSigmas * std::max(r.sigma, options_.point_sigma));
    gate.thickness = kThicknessSigmas * r.sigma;
    if (sigmas(s.x, s.normal) < options_.tolerance) break;
    if (out.rounds == options_.max_rounds || !x.allFinite()) {
      throw CalibrationError(fmt::format("the mount did not converge in {} rounds (last step {:.3g} sigmas)",
                                         out.rounds, sigmas(s.x, s.normal)));
    }
  }
  out.correction = x;
  out.base_sensor = mount_at(start, x);
  Matrix6 unscale = Matrix6::Identity();
  unscale.topLeftCorner<3, 3>() /= options_.lever;
  out.covariance = s.normal.variance * unscale * s.subspace.inverse * unscale;
  out.determined = s.subspace.determined;
  out.held = s.subspace.held;
  out.residuals = r.rows.size();
  out.rms_after = r.rms;
  out.residual_sigma = r.sigma;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace omniprof
