#pragma once
/// Test problems for the swarm engine (shared by planner_swarm_*_test.cpp). None allocates in
/// evaluate().
#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <span>
#include <thread>

#include "swarmdrive/common/random.hpp"
#include "swarmdrive/planner/problem.hpp"

namespace swarmdrive::planner::testing {

/// Box [-half_width, half_width]^d.
class BoxProblem : public Problem {
 public:
  BoxProblem(int d, double half_width) : d_(d), half_width_(half_width) {}
  int dimension() const override { return d_; }
  void bounds(std::span<double> lower, std::span<double> upper) const override {
    for (int k = 0; k < d_; ++k) {
      lower[k] = -half_width_;
      upper[k] = half_width_;
    }
  }

 protected:
  int d_;
  double half_width_;
};

/// f = Σ x², optimum 0 at the origin.
class Sphere : public BoxProblem {
 public:
  explicit Sphere(int d, double half_width = 5.0) : BoxProblem(d, half_width) {}
  bool evaluate(std::span<const double> x, int, double* fitness) const override {
    double s = 0.0;
    for (const double v : x) {
      s += v * v;
    }
    *fitness = s;
    return true;
  }
};

/// f = 10d + Σ (x² − 10 cos 2πx) on [-5.12, 5.12]^d, optimum 0 at the origin.
class Rastrigin : public BoxProblem {
 public:
  explicit Rastrigin(int d) : BoxProblem(d, 5.12) {}
  bool evaluate(std::span<const double> x, int, double* fitness) const override {
    double s = 10.0 * d_;
    for (const double v : x) {
      s += v * v - 10.0 * std::cos(2.0 * std::numbers::pi * v);
    }
    *fitness = s;
    return true;
  }
};

/// Sphere with the hard constraint x₀ >= 1: optimum 1 at (1, 0, ..., 0).
class ConstrainedSphere : public Sphere {
 public:
  using Sphere::Sphere;
  bool evaluate(std::span<const double> x, int worker, double* fitness) const override {
    return x[0] >= 1.0 && Sphere::evaluate(x, worker, fitness);
  }
};

/// Constant fitness: nothing ever improves.
class Flat : public BoxProblem {
 public:
  explicit Flat(int d) : BoxProblem(d, 1.0) {}
  bool evaluate(std::span<const double>, int, double* fitness) const override {
    *fitness = 1.0;
    return true;
  }
};

/// No point is feasible.
class Infeasible : public BoxProblem {
 public:
  explicit Infeasible(int d) : BoxProblem(d, 1.0) {}
  bool evaluate(std::span<const double>, int, double*) const override { return false; }
};

/// Sphere that sleeps `delay` per evaluation (for the time budget).
class SlowSphere : public Sphere {
 public:
  SlowSphere(int d, std::chrono::microseconds delay) : Sphere(d), delay_(delay) {}
  bool evaluate(std::span<const double> x, int worker, double* fitness) const override {
    std::this_thread::sleep_for(delay_);
    return Sphere::evaluate(x, worker, fitness);
  }

 private:
  std::chrono::microseconds delay_;
};

/// d × n positions uniform in the problem's bounds, from a stream of its own.
inline Eigen::MatrixXd uniform_positions(const Problem& problem, int n, std::uint64_t seed) {
  const int d = problem.dimension();
  Eigen::VectorXd lower(d);
  Eigen::VectorXd upper(d);
  problem.bounds(std::span<double>(lower.data(), static_cast<std::size_t>(d)),
                 std::span<double>(upper.data(), static_cast<std::size_t>(d)));
  Rng rng = make_stream(seed, 1000003);
  Eigen::MatrixXd x(d, n);
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < d; ++k) {
      x(k, i) = uniform(rng, lower[k], upper[k]);
    }
  }
  return x;
}

}  // namespace swarmdrive::planner::testing
