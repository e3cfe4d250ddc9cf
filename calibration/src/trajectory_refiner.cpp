// SPDX-License-Identifier: BSD-3-Clause
#include "omniprof/calibration/trajectory_refiner.hpp"

#include <fmt/format.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numbers>

#include "chain_problem.hpp"
#include "heading_bias.hpp"
#include "omniprof/core/errors.hpp"
#include "omniprof/core/thread_pool.hpp"
#include "surface_grid.hpp"

namespace omniprof {
namespace {

using calib::Knot;
using calib::Vector6;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr const char* kDirectionNames[6] = {"roll", "pitch", "yaw", "x", "y", "z"};
constexpr double kSettled = 0.05;  // point sigmas: a round that moves no knot more ends the window

Eigen::Isometry3d correction(const Knot& x) {
  const Eigen::Vector3d w(x[0], x[1], x[2]);
  Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
  if (w.norm() > 0) e.linear() = Eigen::AngleAxisd(w.norm(), w / w.norm()).toRotationMatrix();
  e.translation() = Eigen::Vector3d(x[3], x[4], x[5]);
  return e;
}

struct Correspondence {
  std::size_t frame;
  const Eigen::Vector3d* q;  // base frame
  calib::PlanePatch patch;
};

// The drive being refined: odometry, the profiles' points in the base frame, the knots.
class Drive {
 public:
  // `odometry`: the profiles' poses as the refinement starts from them.
  Drive(const std::vector<ScanProfile>& profiles, std::vector<Eigen::Isometry3d> odometry,
        const Eigen::Isometry3d& base_sensor, int spacing)
      : odometry_(std::move(odometry)), spacing_(spacing) {
    points_.resize(profiles.size());
    for (std::size_t f = 0; f < profiles.size(); ++f) {
      for (const auto& p : profiles[f].points) points_[f].push_back(base_sensor * p.cast<double>());
    }
    knots_.assign((profiles.size() - 1) / spacing + 2, Knot{});
  }

  std::size_t frames() const { return odometry_.size(); }
  std::size_t knots() const { return (frames() - 1) / spacing_ + ((frames() - 1) % spacing_ ? 2 : 1); }
  std::size_t knot_frame(std::size_t j) const { return std::min(j * spacing_, frames() - 1); }
  const Eigen::Isometry3d& odometry(std::size_t f) const { return odometry_[f]; }
  const std::vector<Eigen::Vector3d>& points(std::size_t f) const { return points_[f]; }
  Knot& knot(std::size_t j) { return knots_[j]; }
  std::vector<Knot>& knot_values() { return knots_; }

  // The knot before a frame and the weight of the one after it.
  std::pair<std::size_t, double> segment(std::size_t f) const {
    const std::size_t j = f / spacing_;
    const std::size_t f0 = knot_frame(j);
    if (f == f0) return {j, 0.0};
    return {j, static_cast<double>(f - f0) / static_cast<double>(knot_frame(j + 1) - f0)};
  }
  Eigen::Isometry3d pose(std::size_t f) const {
    const auto [j, s] = segment(f);
    Knot x = knots_[j];
    if (s > 0) {
      for (int i = 0; i < 6; ++i) x[i] = (1 - s) * knots_[j][i] + s * knots_[j + 1][i];
    }
    return odometry(f) * correction(x);
  }

 private:
  std::vector<Eigen::Isometry3d> odometry_;
  std::size_t spacing_;
  std::vector<std::vector<Eigen::Vector3d>> points_;
  std::vector<Knot> knots_;
};

void validate(const RefinerOptions& o) {
  const auto require = [](bool ok, const char* key, const char* what) {
    if (!ok) throw ConfigError(key, what);
  };
  require(o.window_frames >= 2, "window_frames", "must be >= 2");
  require(o.knot_spacing >= 1 && o.knot_spacing <= o.window_frames, "knot_spacing",
          "must be between 1 and window_frames");
  require(o.neighbour_frames >= 1, "neighbour_frames", "must be >= 1");
  require(o.passes >= 1 && o.rounds >= 1 && o.max_iterations >= 1, "passes",
          "passes, rounds, iterations >= 1");
  require(o.significance >= 0, "significance", "must be >= 0");
  require(o.planarity > 0 && o.planarity < 1, "planarity", "must be in (0, 1)");
  require(o.search_radius > 0 && o.max_distance > 0 && o.point_sigma > 0 && o.loss_scale > 0, "search_radius",
          "radii, sigmas and the loss scale must be > 0");
  require(o.jitter_position > 0 && o.jitter_rotation_deg > 0 && o.drift_position >= 0 &&
              o.drift_rotation_deg >= 0,
          "jitter_position", "the odometry jitter must be > 0 and its drift >= 0");
  require(o.lever > 0 && o.degeneracy_ratio > 0 && o.degeneracy_ratio < 1 && o.knot_degeneracy_ratio > 0 &&
              o.knot_degeneracy_ratio < 1,
          "degeneracy_ratio", "must be in (0, 1); the lever > 0");
  require(o.threads >= 1, "threads", "must be >= 1");
}

std::size_t rank(const std::vector<Vector6>& directions) {
  if (directions.empty()) return 0;
  Eigen::MatrixXd m(directions.size(), 6);
  for (std::size_t i = 0; i < directions.size(); ++i)
    m.row(static_cast<Eigen::Index>(i)) = directions[i].normalized();
  Eigen::FullPivLU<Eigen::MatrixXd> lu(m);
  lu.setThreshold(1e-6);
  return static_cast<std::size_t>(lu.rank());
}

class WindowSolver {
 public:
  WindowSolver(Drive& drive, const RefinerOptions& o)
      : drive_(drive), o_(o), grid_(o.search_radius), pool_(o.threads) {}

  RefinerWindow solve(std::size_t first_knot, std::size_t end_knot) {
    RefinerWindow w;
    const std::size_t fa = drive_.knot_frame(first_knot);
    const std::size_t fb = end_knot >= drive_.knots() ? drive_.frames() : drive_.knot_frame(end_knot);
    w.first = fa;
    w.count = fb - fa;
    const std::size_t end = std::min(end_knot, drive_.knots());
    const std::vector<Knot> start(&drive_.knot(first_knot), &drive_.knot(first_knot) + (end - first_knot));
    std::vector<Correspondence> matches;
    std::size_t free_parameters = 0;
    for (int round = 0; round < o_.rounds; ++round) {
      if (o_.stop != nullptr && o_.stop->load()) {
        throw Interrupted(fmt::format("interrupted while refining the trajectory at profile {} of {}", fa,
                                      drive_.frames()));
      }
      matches = correspond(fa, fb);
      if (round == 0) w.rms_before = rms(matches);
      w.residuals = matches.size();
      if (matches.size() < 6) break;
      const auto locks = degenerate(matches, first_knot, end, w);
      free_parameters = 0;
      for (const auto& l : locks) free_parameters += 6 - rank(l);
      const std::vector<Knot> before(&drive_.knot(first_knot), &drive_.knot(first_knot) + (end - first_knot));
      w.iterations += run(matches, locks, first_knot, end_knot);
      // Knots that barely moved would find the same correspondences again.
      if (largest_move(before, first_knot) < kSettled * o_.point_sigma) break;
    }
    keep_if_significant(matches, start, first_knot, free_parameters);
    w.rms_after = rms(matches);
    return w;
  }

 private:
  // An update must explain clearly more than fitting the noise would (which lowers
  // the sum of squares by about one sigma^2 a free parameter); otherwise the window
  // keeps its previous state, so clean odometry stays as it is.
  void keep_if_significant(const std::vector<Correspondence>& matches, const std::vector<Knot>& start,
                           std::size_t first_knot, std::size_t free_parameters) {
    if (matches.empty()) return;
    const std::vector<Knot> solved(&drive_.knot(first_knot), &drive_.knot(first_knot) + start.size());
    const double n = static_cast<double>(matches.size());
    const double after = std::pow(rms(matches), 2) * n;
    std::copy(start.begin(), start.end(), &drive_.knot(first_knot));
    const double before = std::pow(rms(matches), 2) * n;
    const double noise = std::max(after / n, o_.point_sigma * o_.point_sigma * 1e-4);
    if ((before - after) / noise > o_.significance * static_cast<double>(free_parameters)) {
      std::copy(solved.begin(), solved.end(), &drive_.knot(first_knot));
    }
  }

  // The largest change of the window's knots from `before`, rotations as rad * lever.
  double largest_move(const std::vector<Knot>& before, std::size_t first_knot) {
    double move = 0;
    for (std::size_t k = 0; k < before.size(); ++k) {
      const Knot& now = drive_.knot(first_knot + k);
      for (int i = 0; i < 6; ++i)
        move = std::max(move, std::abs(now[i] - before[k][i]) * (i < 3 ? o_.lever : 1.0));
    }
    return move;
  }

  std::vector<Correspondence> correspond(std::size_t fa, std::size_t fb) {
    const std::size_t n = static_cast<std::size_t>(o_.neighbour_frames);
    const std::size_t ga = fa > n ? fa - n : 0;
    const std::size_t gb = std::min(drive_.frames(), fb + n);
    pose_queries(fa, fb);
    // The grid holds the neighbours' points and the window's, already posed in worlds_,
    // in frame order.
    grid_.clear();
    const auto add_neighbours = [&](std::size_t from, std::size_t to) {
      for (std::size_t f = from; f < to; ++f) {
        const Eigen::Isometry3d pose = drive_.pose(f);
        for (const auto& q : drive_.points(f)) grid_.add(pose * q, static_cast<std::uint32_t>(f));
      }
    };
    add_neighbours(ga, fa);
    std::size_t posed = 0;
    for (std::size_t f = fa; f < fb; ++f) {
      for (std::size_t j = 0; j < drive_.points(f).size(); ++j)
        grid_.add(worlds_[posed++], static_cast<std::uint32_t>(f));
    }
    add_neighbours(fb, gb);
    grid_.build();
    // A patch leaves out the points of its query's profile and of the profile on either
    // side, so also those of a pair's second profile when it shares the first's patch.
    grid_.patches(queries_, {.planarity = o_.planarity, .gap = 2}, pool_, patches_);
    std::vector<Correspondence> out;
    std::size_t i = 0;
    for (std::size_t f = fa; f < fb; ++f) {
      for (const auto& q : drive_.points(f)) {
        const auto& patch = patches_[leaders_[i]];
        if (patch && std::abs(patch->normal.dot(worlds_[i] - patch->centroid)) < o_.max_distance) {
          out.push_back({f, &q, *patch});
        }
        ++i;
      }
    }
    return out;
  }

  // The window's points in the world (worlds_), the points whose patches are fitted
  // (queries_) and, for every point, the query whose patch it is held against (leaders_).
  // The profiles are taken in pairs: a point of the second within an eighth of the search
  // radius of the first's point of the same index shares its patch (neighbouring profiles
  // are millimetres apart, their patches nearly the same points): 43 % fewer patches are
  // fitted on the refiner's test drives.
  void pose_queries(std::size_t fa, std::size_t fb) {
    queries_.clear();
    worlds_.clear();
    leaders_.clear();
    const double share = o_.search_radius / 8;
    std::size_t first = 0;  // where the previous profile's points start in worlds_
    for (std::size_t f = fa; f < fb; ++f) {
      const Eigen::Isometry3d pose = drive_.pose(f);
      const bool second = (f - fa) % 2 == 1;
      const std::size_t begin = worlds_.size();
      const auto& points = drive_.points(f);
      for (std::size_t j = 0; j < points.size(); ++j) {
        worlds_.push_back(pose * points[j]);
        if (second && first + j < begin && (worlds_.back() - worlds_[first + j]).norm() < share) {
          leaders_.push_back(leaders_[first + j]);
          continue;
        }
        queries_.push_back({worlds_.back(), static_cast<std::uint32_t>(f)});
        leaders_.push_back(static_cast<std::uint32_t>(queries_.size() - 1));
      }
      first = begin;
    }
  }

  double rms(const std::vector<Correspondence>& matches) const {
    if (matches.empty()) return 0;
    double sum = 0;
    for_each_posed(matches, [&](const Correspondence& m, const Eigen::Isometry3d& pose) {
      sum += std::pow(m.patch.normal.dot(pose * *m.q - m.patch.centroid), 2);
    });
    return std::sqrt(sum / static_cast<double>(matches.size()));
  }

  // f(match, its profile's pose), the pose computed once a profile (matches come grouped).
  template <class F>
  void for_each_posed(const std::vector<Correspondence>& matches, F&& f) const {
    std::size_t frame = drive_.frames();
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    for (const auto& m : matches) {
      if (m.frame != frame) pose = drive_.pose(frame = m.frame);
      f(m, pose);
    }
  }

  // d(n . x) / d(omega * lever, v) of one correspondence, in the base frame of its
  // odometry pose (or of `reference`, a rotation of the world).
  Vector6 jacobian(const Correspondence& m, const Eigen::Isometry3d& pose,
                   const Eigen::Matrix3d& reference) const {
    const Eigen::Vector3d n = reference.transpose() * m.patch.normal;
    const Eigen::Vector3d arm = reference.transpose() * (pose.linear() * *m.q);
    Vector6 j;
    j << arm.cross(n) / o_.lever, n;
    return j;
  }

  // Eigenvectors of an information matrix whose eigenvalues fall below `ratio` of the
  // largest (all of them for an empty one), as locks of (omega, v).
  std::vector<Vector6> weak_directions(const Eigen::Matrix<double, 6, 6>& h, double ratio,
                                       std::vector<std::string>* names) const {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(h);
    const double largest = eig.eigenvalues()(5);
    const double weight = 1.0 / (0.01 * o_.point_sigma);  // far stiffer than any point
    std::vector<Vector6> locks;
    for (int i = 0; i < 6 && !(eig.eigenvalues()(i) > ratio * largest); ++i) {
      Vector6 v = eig.eigenvectors().col(i);
      if (names) {
        int dominant = 0;
        v.cwiseAbs().maxCoeff(&dominant);
        names->push_back(kDirectionNames[dominant]);
      }
      v.head<3>() /= o_.lever;  // (omega * lever, v) -> (omega, v)
      locks.push_back(weight * v);
    }
    return locks;
  }

  // Eigen-analysis of the registration's normal equations: the window's common
  // correction (reported) and each knot's own; weak directions keep the odometry.
  std::vector<std::vector<Vector6>> degenerate(const std::vector<Correspondence>& matches,
                                               std::size_t first_knot, std::size_t end_knot,
                                               RefinerWindow& w) const {
    const std::size_t fa = drive_.knot_frame(first_knot);
    const std::size_t fb = std::min(end_knot, drive_.knots() - 1);
    const Eigen::Matrix3d reference = drive_.odometry((fa + drive_.knot_frame(fb)) / 2).linear();
    Eigen::Matrix<double, 6, 6> common = Eigen::Matrix<double, 6, 6>::Zero();
    std::vector<Eigen::Matrix<double, 6, 6>> own(end_knot - first_knot, Eigen::Matrix<double, 6, 6>::Zero());
    for_each_posed(matches, [&](const Correspondence& m, const Eigen::Isometry3d& pose) {
      const Vector6 jc = jacobian(m, pose, reference);
      common += jc * jc.transpose();
      const Vector6 jo = jacobian(m, pose, drive_.odometry(m.frame).linear());
      const auto [j, s] = drive_.segment(m.frame);
      if (j >= first_knot && j < end_knot) own[j - first_knot] += (1 - s) * (1 - s) * jo * jo.transpose();
      if (s > 0 && j + 1 < end_knot) own[j + 1 - first_knot] += s * s * jo * jo.transpose();
    });
    w.degenerate.clear();
    const auto shared = weak_directions(common, o_.degeneracy_ratio, &w.degenerate);
    std::vector<std::vector<Vector6>> locks(own.size());
    for (std::size_t k = 0; k < own.size(); ++k) {
      locks[k] = weak_directions(own[k], o_.knot_degeneracy_ratio, nullptr);
      locks[k].insert(locks[k].end(), shared.begin(), shared.end());
    }
    return locks;
  }

  int run(const std::vector<Correspondence>& matches, const std::vector<std::vector<Vector6>>& locks,
          std::size_t first_knot, std::size_t end_knot) {
    problem_.clear();
    problem_.point_sigma = o_.point_sigma;
    problem_.loss_scale = o_.loss_scale;
    for (const auto& m : matches) add_point(m);
    const std::size_t last = std::min(end_knot, drive_.knots() - 1);
    for (std::size_t j = first_knot > 0 ? first_knot - 1 : 0; j < last; ++j) add_increment(j);
    const std::size_t end = std::min(end_knot, drive_.knots());
    for (std::size_t j = first_knot; j < end; ++j) {
      for (const auto& lock : locks[j - first_knot]) problem_.locks.push_back({j, lock});
    }
    return calib::solve_chain(problem_, drive_.knot_values(), first_knot, end, o_.max_iterations, pool_);
  }

  void add_point(const Correspondence& m) {
    const Eigen::Isometry3d& odo = drive_.odometry(m.frame);
    const auto [j, s] = drive_.segment(m.frame);
    problem_.points.push_back({j, s, *m.q, odo.linear().transpose() * m.patch.normal,
                               m.patch.normal.dot(m.patch.centroid - odo.translation())});
  }

  void add_increment(std::size_t j) {
    const Eigen::Isometry3d z =
        drive_.odometry(drive_.knot_frame(j)).inverse() * drive_.odometry(drive_.knot_frame(j + 1));
    const double d = z.translation().norm();
    const double sr =
        std::hypot(std::sqrt(2.0) * o_.jitter_rotation_deg * kDeg, o_.drift_rotation_deg * kDeg * d);
    const double sp = std::hypot(std::sqrt(2.0) * o_.jitter_position, o_.drift_position * d);
    problem_.increments.push_back({j, z.linear().transpose(), z.translation(), sr, sp});
  }

  Drive& drive_;
  const RefinerOptions& o_;
  calib::SurfaceGrid grid_;
  ThreadPool pool_;
  std::vector<Eigen::Vector3d> worlds_;
  std::vector<calib::PatchPoint> queries_;
  std::vector<std::uint32_t> leaders_;
  std::vector<std::optional<calib::PlanePatch>> patches_;
  calib::ChainProblem problem_;
};

}  // namespace

TrajectoryRefiner::TrajectoryRefiner(const Eigen::Isometry3d& base_sensor, RefinerOptions options)
    : base_sensor_(base_sensor), options_(options) {
  validate(options_);
}

std::vector<Eigen::Isometry3d> TrajectoryRefiner::refine(const std::vector<ScanProfile>& profiles,
                                                         RefinerReport* report) const {
  const auto start = std::chrono::steady_clock::now();
  std::vector<Eigen::Isometry3d> out;
  RefinerReport r;
  if (profiles.size() >= 2) {
    std::vector<Eigen::Isometry3d> odometry;
    for (const auto& p : profiles) odometry.push_back(p.world_base);
    if (options_.straight_walls) {
      r.heading_bias = calib::estimate_heading_bias(profiles, base_sensor_);
      if (r.heading_bias->applied)
        odometry = calib::remove_heading_bias(profiles, r.heading_bias->deg_per_m * kDeg);
    }
    Drive drive(profiles, std::move(odometry), base_sensor_, options_.knot_spacing);
    WindowSolver solver(drive, options_);
    const std::size_t step = static_cast<std::size_t>(options_.window_frames / options_.knot_spacing);
    std::vector<RefinerWindow> first_pass;
    for (int pass = 0; pass < options_.passes; ++pass) {
      r.windows.clear();
      for (std::size_t k = 0; k < drive.knots(); k += step) r.windows.push_back(solver.solve(k, k + step));
      if (pass == 0) first_pass = r.windows;
    }
    double before = 0, after = 0;
    std::size_t n_before = 0, n_after = 0;
    for (std::size_t i = 0; i < r.windows.size(); ++i) {
      before += std::pow(first_pass[i].rms_before, 2) * static_cast<double>(first_pass[i].residuals);
      after += std::pow(r.windows[i].rms_after, 2) * static_cast<double>(r.windows[i].residuals);
      n_before += first_pass[i].residuals;
      n_after += r.windows[i].residuals;
      r.iterations += r.windows[i].iterations;
      r.degenerate_windows += r.windows[i].degenerate.empty() ? 0 : 1;
    }
    r.rms_before = n_before > 0 ? std::sqrt(before / static_cast<double>(n_before)) : 0;
    r.rms_after = n_after > 0 ? std::sqrt(after / static_cast<double>(n_after)) : 0;
    for (std::size_t f = 0; f < drive.frames(); ++f) out.push_back(drive.pose(f));
  } else {
    for (const auto& p : profiles) out.push_back(p.world_base);
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (report) *report = std::move(r);
  return out;
}

}  // namespace omniprof
