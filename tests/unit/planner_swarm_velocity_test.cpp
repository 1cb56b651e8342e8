// Per-particle velocity scaling (PsoOptions::scale_velocity): a particle moves along one
// direction, the linear combination of x_p − x and x_g − x, even when its velocity is limited
// or it reaches a bound (issue 13: per-dimension clamps broke smooth control sequences).
#include <gtest/gtest.h>

#include <cmath>

#include "planner_swarm_test_problems.hpp"
#include "swarmdrive/common/thread_pool.hpp"
#include "swarmdrive/planner/swarm_engine.hpp"

namespace swarmdrive::planner {
namespace {
using testing::Sphere;
using testing::uniform_positions;

PsoOptions scaled(bool scale) {
  PsoOptions o;
  o.per_particle_draws = true;
  o.scale_velocity = scale;
  o.initial_velocity_fraction = 0.0;  // at rest: the first step is c_g (x_g − x) only
  o.max_velocity_fraction = 0.05;     // small: nearly every particle is limited
  return o;
}

/// Largest |cos| deficit between each particle's first step and x_g − x, and how many particles
/// had a coordinate at its limit.
struct FirstStep {
  double worst_alignment = 1.0;
  int limited = 0;
};

FirstStep first_step(bool scale) {
  const Sphere problem(8, 2.0);  // range 4 per dimension: limit 0.2
  ThreadPool pool(1);
  SwarmEngine engine(problem, scaled(scale), pool);
  engine.initialise(uniform_positions(problem, 30, 5));
  const Swarm& s = engine.swarm();
  const Eigen::MatrixXd x0 = s.position;
  const Eigen::VectorXd xg = s.best_position.col(s.global_best);
  engine.update_velocities();
  FirstStep r;
  for (Eigen::Index i = 0; i < x0.cols(); ++i) {
    const Eigen::VectorXd to_best = xg - x0.col(i);
    if (to_best.norm() == 0.0) {
      continue;  // the global best itself does not move
    }
    const Eigen::VectorXd v = s.velocity.col(i);
    EXPECT_LE(v.cwiseAbs().maxCoeff(), 0.2 + 1e-12) << "particle " << i;
    r.limited += v.cwiseAbs().maxCoeff() >= 0.2 - 1e-12 ? 1 : 0;
    r.worst_alignment = std::min(r.worst_alignment, v.dot(to_best) / (v.norm() * to_best.norm()));
  }
  return r;
}

TEST(SwarmVelocityTest, ScaledVelocityKeepsTheDirectionWhenLimited) {
  const FirstStep r = first_step(true);
  EXPECT_GT(r.limited, 20);  // the limit was active for most particles
  EXPECT_NEAR(r.worst_alignment, 1.0, 1e-12);
}

TEST(SwarmVelocityTest, PerDimensionClampBendsTheDirection) {
  // Control case: the classic clamp changes the direction of limited particles.
  const FirstStep r = first_step(false);
  EXPECT_GT(r.limited, 20);
  EXPECT_LT(r.worst_alignment, 0.99);
}

TEST(SwarmVelocityTest, ScaledParticleKeepsItsVelocityAtABound) {
  PsoOptions o = scaled(true);
  o.max_velocity_fraction = 0.5;
  o.w_v = 1.0;
  o.w_p = 4.0;
  o.w_g = 4.0;
  const Sphere problem(6, 2.0);
  ThreadPool pool(1);
  SwarmEngine engine(problem, o, pool);
  engine.initialise(uniform_positions(problem, 20, 9));
  const Swarm& s = engine.swarm();
  int walls = 0;
  for (int t = 0; t < 20; ++t) {
    engine.update_velocities();
    const Eigen::MatrixXd moved = s.position + s.velocity;
    const Eigen::MatrixXd v = s.velocity;
    engine.update_positions();
    for (Eigen::Index i = 0; i < moved.size(); ++i) {
      walls += std::abs(moved(i)) > 2.0 ? 1 : 0;
      EXPECT_EQ(s.position(i), std::clamp(moved(i), -2.0, 2.0));
      EXPECT_EQ(s.velocity(i), v(i));  // no absorbing wall
    }
    engine.evaluate();
    engine.update_memory();
  }
  EXPECT_GT(walls, 0);
}

TEST(SwarmVelocityTest, ValidPersonalBestsAreCounted) {
  const Sphere problem(4, 2.0);
  ThreadPool pool(1);
  PsoOptions o = scaled(true);
  o.max_iterations = 10;
  SwarmEngine engine(problem, o, pool);
  engine.initialise(uniform_positions(problem, 12, 3));
  const PsoResult r = engine.run();
  EXPECT_EQ(r.valid_personal_best, 12);  // every position of the sphere is valid
  EXPECT_EQ(r.valid_personal_best, engine.swarm().count_valid_best());
}

}  // namespace
}  // namespace swarmdrive::planner
