// The evaluator's check mode (early exit and exact culling, what the PSO runs) against its full
// mode on the recorded snapshots: same verdict, same first violation, and for valid
// trajectories the same costs bit for bit.
#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "swarmdrive/common/random.hpp"
#include "swarmdrive/planner/evaluator.hpp"
#include "swarmdrive/planner/sampler.hpp"
#include "swarmdrive/world/snapshot_json.hpp"

namespace swarmdrive::test {
namespace {

using planner::Violation;
using trajectory::Control;

TEST(EvaluatorCheckMode, AgreesWithTheFullEvaluation) {
  for (const char* name : {"parked_cars", "dense_multilane", "junction", "blocked_lane"}) {
    const world::Snapshot snap =
        world::load_snapshot(std::string(SWARMDRIVE_TEST_DATA) + "/" + name + ".json");
    planner::Options options;
    const auto prefix =
        trajectory::prefix_from_state(snap.ego.speed_mps, snap.ego.accel_mps2, 0.0, options.dt_s);
    const planner::Scene scene = planner::build_scene(snap, options, snap.ego.pose, prefix, {});
    const planner::TrajectoryEvaluator evaluator(scene);
    const planner::Sampler sampler(scene);
    planner::Workspace ws(scene.controls);
    Rng rng = make_stream(3, 0);
    std::mt19937 noise(5);
    std::normal_distribution<double> jitter(0.0, 0.02);
    std::vector<Control> c(static_cast<std::size_t>(scene.controls));
    int valid = 0;
    int invalid = 0;
    for (int k = 0; k < 400; ++k) {
      sampler.generate(k == 0 ? sampler.nominal() : sampler.draw(rng), rng, c);
      if (k % 2 == 1) {  // perturbed: breaks internal limits or moves towards obstacles
        for (Control& u : c) {
          u.l_m += 10.0 * jitter(noise);
          u.kappa_1pm += jitter(noise);
        }
      }
      const planner::Evaluation check = evaluator.evaluate(c, ws, true);
      const planner::Evaluation full = evaluator.evaluate(c, ws, false);
      ASSERT_EQ(check.violation, full.violation) << name << " sample " << k;
      ASSERT_EQ(check.violation_step, full.violation_step) << name << " sample " << k;
      if (full.violation != Violation::kNone) {
        ++invalid;
        continue;
      }
      ++valid;
      ASSERT_EQ(check.total, full.total) << name << " sample " << k;
      for (std::size_t t = 0; t < planner::kNumCostTerms; ++t) {
        ASSERT_EQ(check.costs[t], full.costs[t]) << name << " sample " << k << " term " << t;
      }
    }
    EXPECT_GT(valid, 20) << name;
    EXPECT_GT(invalid, 20) << name;
  }
}

}  // namespace
}  // namespace swarmdrive::test
