// SPDX-License-Identifier: BSD-3-Clause
#include "chain_problem.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <numeric>

#include "omniprof/core/thread_pool.hpp"

namespace omniprof::calib {
namespace {

using Matrix6 = Eigen::Matrix<double, 6, 6>;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// A profile's correction: its rotation, the rotation's right Jacobian (d R(omega + d) =
// R(omega) Exp(J_r d)) and its translation.
struct Correction {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d jr = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
};

Correction correction(const Knot& a, const Knot& b, double s) {
  Vector6 x;
  for (int i = 0; i < 6; ++i) x(i) = (1 - s) * a[i] + s * b[i];
  const Eigen::Vector3d w = x.head<3>();
  const Eigen::Matrix3d k = skew(w);
  const double t = w.norm();
  Correction c;
  c.v = x.tail<3>();
  if (t < 1e-8) {
    c.r = Eigen::Matrix3d::Identity() + k;
    c.jr = Eigen::Matrix3d::Identity() - 0.5 * k;
  } else {
    c.r = Eigen::AngleAxisd(t, w / t).toRotationMatrix();
    c.jr = Eigen::Matrix3d::Identity() - (1 - std::cos(t)) / (t * t) * k +
           (t - std::sin(t)) / (t * t * t) * k * k;
  }
  return c;
}

// Calls f(part, term, correction, residual) for every point, on the pool's threads, each
// thread taking one contiguous part of the points; the correction is evaluated once per
// profile (the points come grouped).
template <class F>
void for_each_point(const ChainProblem& p, const std::vector<Knot>& knots, ThreadPool& pool, F&& f) {
  const auto parts = static_cast<std::size_t>(pool.size());
  pool.parallel_for(parts, [&](std::size_t part) {
    Correction c;
    std::size_t knot = std::numeric_limits<std::size_t>::max();
    double s = -1;
    const std::size_t begin = part * p.points.size() / parts, end = (part + 1) * p.points.size() / parts;
    for (std::size_t i = begin; i < end; ++i) {
      const PointTerm& t = p.points[i];
      if (t.knot != knot || t.s != s) {
        knot = t.knot;
        s = t.s;
        c = correction(knots[knot], s > 0 ? knots[knot + 1] : knots[knot], s);
      }
      f(part, t, c, (t.normal.dot(c.r * t.q + c.v) - t.offset) / p.point_sigma);
    }
  });
}

Eigen::Map<const Eigen::Vector3d> part(const Knot& k, int at) {
  return Eigen::Map<const Eigen::Vector3d>(&k[at]);
}

Vector6 increment_residual(const IncrementTerm& t, const Knot& a, const Knot& b) {
  Vector6 e;
  e.head<3>() = (part(b, 0) - t.rz_t * part(a, 0)) / t.sigma_rotation;
  e.tail<3>() = (part(b, 3) - t.rz_t * (part(a, 3) + part(a, 0).cross(t.tz))) / t.sigma_position;
  return e;
}

double lock_residual(const LockTerm& t, const Knot& a) {
  return t.direction.dot(Eigen::Map<const Vector6>(a.data()));
}

double cost(const ChainProblem& p, const std::vector<Knot>& knots, ThreadPool& pool) {
  const double b = p.loss_scale * p.loss_scale;
  std::vector<double> sums(static_cast<std::size_t>(pool.size()), 0.0);
  for_each_point(p, knots, pool, [&](std::size_t part, const PointTerm&, const Correction&, double r) {
    sums[part] += b * std::log1p(r * r / b);
  });
  double sum = std::accumulate(sums.begin(), sums.end(), 0.0);
  for (const auto& t : p.increments)
    sum += increment_residual(t, knots[t.knot], knots[t.knot + 1]).squaredNorm();
  for (const auto& t : p.locks) sum += std::pow(lock_residual(t, knots[t.knot]), 2);
  return 0.5 * sum;
}

// The normal equations over the free knots: diagonal blocks, the blocks above them
// (knot k with k + 1) and the gradient.
struct NormalEquations {
  std::size_t first = 0, end = 0;
  std::vector<Matrix6> diagonal, upper;
  std::vector<Vector6> gradient;

  void reset(std::size_t a, std::size_t b) {
    first = a;
    end = b;
    diagonal.assign(b - a, Matrix6::Zero());
    upper.assign(b - a, Matrix6::Zero());
    gradient.assign(b - a, Vector6::Zero());
  }
  NormalEquations& operator+=(const NormalEquations& o) {
    for (std::size_t k = 0; k < diagonal.size(); ++k) {
      diagonal[k] += o.diagonal[k];
      upper[k] += o.upper[k];
      gradient[k] += o.gradient[k];
    }
    return *this;
  }

  bool free(std::size_t k) const { return k >= first && k < end; }

  // A residual r with Jacobian ja on knot a and jb on knot a + 1 (if any), weight w.
  template <int Rows>
  void add(std::size_t a, const Eigen::Matrix<double, Rows, 6>& ja, const Eigen::Matrix<double, Rows, 6>* jb,
           const Eigen::Matrix<double, Rows, 1>& r, double w) {
    const bool fa = free(a), fb = jb && free(a + 1);
    if (fa) {
      diagonal[a - first] += w * ja.transpose() * ja;
      gradient[a - first] += w * ja.transpose() * r;
    }
    if (fb) {
      diagonal[a + 1 - first] += w * jb->transpose() * *jb;
      gradient[a + 1 - first] += w * jb->transpose() * r;
    }
    if (fa && fb) upper[a - first] += w * ja.transpose() * *jb;
  }
};

// Iteratively reweighted: each point weighted by the Cauchy loss's slope at its residual.
// `parts` holds one set of equations a thread, summed into the first.
void linearise(const ChainProblem& p, const std::vector<Knot>& knots, ThreadPool& pool,
               std::vector<NormalEquations>& parts) {
  for (auto& e : parts) e.reset(parts.front().first, parts.front().end);
  const double b = p.loss_scale * p.loss_scale;
  for_each_point(p, knots, pool, [&](std::size_t part, const PointTerm& t, const Correction& c, double r) {
    Eigen::Matrix<double, 1, 6> j;
    j.head<3>() = (c.jr.transpose() * t.q.cross(c.r.transpose() * t.normal)).transpose() / p.point_sigma;
    j.tail<3>() = t.normal.transpose() / p.point_sigma;
    const Eigen::Matrix<double, 1, 6> jb = t.s * j;
    const Eigen::Matrix<double, 1, 1> residual(r);
    parts[part].add<1>(t.knot, (1 - t.s) * j, t.s > 0 ? &jb : nullptr, residual, 1 / (1 + r * r / b));
  });
  NormalEquations& n = parts.front();
  for (std::size_t k = 1; k < parts.size(); ++k) n += parts[k];
  for (const auto& t : p.increments) {
    Matrix6 ja = Matrix6::Zero();
    ja.topLeftCorner<3, 3>() = -t.rz_t / t.sigma_rotation;
    ja.bottomLeftCorner<3, 3>() = t.rz_t * skew(t.tz) / t.sigma_position;
    ja.bottomRightCorner<3, 3>() = -t.rz_t / t.sigma_position;
    Matrix6 jb = Matrix6::Zero();
    jb.topLeftCorner<3, 3>().diagonal().setConstant(1 / t.sigma_rotation);
    jb.bottomRightCorner<3, 3>().diagonal().setConstant(1 / t.sigma_position);
    n.add<6>(t.knot, ja, &jb, increment_residual(t, knots[t.knot], knots[t.knot + 1]), 1);
  }
  for (const auto& t : p.locks) {
    const Eigen::Matrix<double, 1, 1> residual(lock_residual(t, knots[t.knot]));
    n.add<1>(t.knot, t.direction.transpose(), nullptr, residual, 1);
  }
}

// (H + lambda diag(H)) x = -g by block elimination along the chain; false when not
// positive definite.
bool solve_step(const NormalEquations& n, double lambda, std::vector<Vector6>& step) {
  const std::size_t count = n.diagonal.size();
  std::vector<Eigen::LLT<Matrix6>> pivots(count);
  std::vector<Matrix6> coupling(count);  // S_k^-1 U_k
  std::vector<Vector6> y(count);
  for (std::size_t k = 0; k < count; ++k) {
    Matrix6 s = n.diagonal[k];
    s.diagonal() += lambda * n.diagonal[k].diagonal().cwiseMax(1e-6);
    y[k] = -n.gradient[k];
    if (k > 0) {
      s -= n.upper[k - 1].transpose() * coupling[k - 1];
      y[k] -= coupling[k - 1].transpose() * y[k - 1];
    }
    pivots[k].compute(s);
    if (pivots[k].info() != Eigen::Success) return false;
    coupling[k] = pivots[k].solve(n.upper[k]);
  }
  step.resize(count);
  for (std::size_t k = count; k-- > 0;) {
    step[k] = pivots[k].solve(y[k]);
    if (k + 1 < count) step[k] -= coupling[k] * step[k + 1];
  }
  return step.back().allFinite();
}

}  // namespace

int solve_chain(const ChainProblem& problem, std::vector<Knot>& knots, std::size_t first, std::size_t end,
                int max_iterations, ThreadPool& pool) {
  if (end <= first) return 0;
  std::vector<NormalEquations> parts(static_cast<std::size_t>(pool.size()));
  parts.front().reset(first, end);
  const NormalEquations& n = parts.front();
  linearise(problem, knots, pool, parts);
  double current = cost(problem, knots, pool);
  double lambda = 1e-4;
  std::vector<Vector6> step;
  std::vector<Knot> trial = knots;
  for (int iteration = 1; iteration <= max_iterations; ++iteration) {
    if (solve_step(n, lambda, step)) {
      for (std::size_t k = first; k < end; ++k) {
        for (int i = 0; i < 6; ++i) trial[k][i] = knots[k][i] + step[k - first](i);
      }
      const double next = cost(problem, trial, pool);
      if (next < current) {
        const double decrease = (current - next) / current;
        std::copy(trial.begin() + first, trial.begin() + end, knots.begin() + first);
        current = next;
        lambda = std::max(lambda / 3, 1e-12);
        if (decrease < 1e-6) return iteration;  // Ceres' default function tolerance
        linearise(problem, knots, pool, parts);
        continue;
      }
    }
    lambda *= 10;
    if (lambda > 1e12) return iteration;
  }
  return max_iterations;
}

}  // namespace omniprof::calib
