// Step counts of the depth alone (StairModelFusion, surface source depth, the network seeing
// nothing) on generated D435i-like frames: each scene is one that an earlier version
// miscounted (stairnet_stair_eval --depth-only, seed 1).

#include <cmath>

#include <gtest/gtest.h>

#include "generated_scene.hpp"
#include "stairnet/geometry/stair_model_fusion.hpp"
#include "stairnet/synth/visible_steps.hpp"

namespace stairnet {
namespace {

struct DepthCount {
  int visible = 0;  // ground truth
  StairEstimate estimate;
  double true_rise = 0.0, true_run = 0.0;
  bool ascending = true;
};

DepthCount countFromDepth(int index) {
  const test::GeneratedScene scene(index);
  const SurfaceClouds none;
  StairObservation observation = scene.observation(true);
  observation.clouds = &none;
  StairModelParams params;
  params.surface_source = SurfaceSource::kDepth;
  StairModelFusion fusion(params);
  DepthCount count;
  fusion.estimate(observation, count.estimate);
  count.visible =
      static_cast<int>(synth::visibleSteps(scene.frame, params.min_surface_pixels).size());
  count.true_rise = scene.frame.geometry.shape.rise;
  count.true_run = scene.frame.geometry.shape.run;
  count.ascending = scene.frame.geometry.direction == synth::StairDirection::kAscending;
  return count;
}

// Detected in its true direction, with every visible step and the true rise.
void expectEveryVisibleStep(const DepthCount& c, int index) {
  ASSERT_TRUE(c.estimate.detected) << "scene " << index;
  EXPECT_EQ(c.estimate.direction,
            c.ascending ? StairDirection::kAscending : StairDirection::kDescending)
      << "scene " << index;
  EXPECT_EQ(c.estimate.step_count, c.visible) << "scene " << index;
  EXPECT_NEAR(c.estimate.mean_rise, c.true_rise, 0.01) << "scene " << index;
}

TEST(DepthStepCount, ExtensionStopsWhereTheDepthMovesAStepOffTheRun) {
  // Ascending from 2.59 m (scene 49): past the top visible riser the extension's refinement
  // found the same riser again, a "step" 3.6 cm behind it, and that run made the whole stair
  // inconsistent. The extension now ends there: all 10 visible steps, runs uniform.
  const DepthCount c = countFromDepth(49);
  ASSERT_TRUE(c.estimate.detected);
  EXPECT_TRUE(c.ascending);
  EXPECT_EQ(c.visible, 10);
  EXPECT_EQ(c.estimate.step_count, c.visible);
  for (const StairStepEstimate& step : c.estimate.steps) {
    if (std::isfinite(step.run)) {
      EXPECT_NEAR(step.run, c.true_run, 0.25 * c.true_run);
    }
  }
}

TEST(DepthStepCount, ThinTreadsBelowTheLandingCountFromTheirLevels) {
  // Descending from 1.74 m (scene 136): the three treads below the landing show as bands too
  // thin for the classifier, which finds only the landing and the floor far below (no flight).
  // Their heights stand out of the unlabelled pixels': all 4 visible steps, a rise apart.
  const DepthCount c = countFromDepth(136);
  ASSERT_TRUE(c.estimate.detected);
  EXPECT_FALSE(c.ascending);
  EXPECT_EQ(c.estimate.direction, StairDirection::kDescending);
  EXPECT_EQ(c.visible, 4);
  EXPECT_EQ(c.estimate.step_count, c.visible);
  EXPECT_NEAR(c.estimate.mean_rise, c.true_rise, 0.01);
  for (std::size_t i = 1; i < c.estimate.steps.size(); ++i) {
    EXPECT_NEAR(c.estimate.steps[i - 1].height - c.estimate.steps[i].height, c.true_rise, 0.02)
        << "step " << i;
  }
}

TEST(DepthStepCount, LevelBandsAddTheLowTreadsOfADescendingFlight) {
  // Descending from 0.62 m (scene 75): the classifier's treads make a plausible flight of 10
  // steps, but the lowest visible tread is a band too thin for its chords. The level bands'
  // pass finds it too, and its longer flight down replaces the shorter: all 11 steps.
  const DepthCount c = countFromDepth(75);
  ASSERT_TRUE(c.estimate.detected);
  EXPECT_EQ(c.estimate.direction, StairDirection::kDescending);
  EXPECT_EQ(c.visible, 11);
  EXPECT_EQ(c.estimate.step_count, c.visible);
  EXPECT_NEAR(c.estimate.mean_rise, c.true_rise, 0.01);
  EXPECT_NEAR(c.estimate.mean_run, c.true_run, 0.01);
}

TEST(DepthStepCount, DarkFlightsCountFromTheirFilledSpecks) {
  // A dark flight keeps depth in about one pixel of six or seven: too few for the classifier's
  // chords, which found no step of the ascending flight at 2.43 m (scene 42) and one short of
  // the descending one at 0.84 m (scene 145). With the specks' holes filled (SparseDepthFiller)
  // every visible step counts, its rise right.
  for (const int index : {42, 145}) expectEveryVisibleStep(countFromDepth(index), index);
}

TEST(DepthStepCount, ExtensionFindsTheThinEndStepsOfADepthFlight) {
  // The extension counts only the pixels within the depth noise of its predicted plane, fewer
  // than a surface's own: the far top riser of the ascent at 2.79 m (scene 73) and the lowest
  // tread of the descent at 1.62 m (scene 80), each a few hundred pixels, went missing. From
  // the depth alone an added step needs 80 % of a surface's pixels: every visible step counts.
  const DepthCount ascent = countFromDepth(73);
  EXPECT_EQ(ascent.visible, 11);
  expectEveryVisibleStep(ascent, 73);
  EXPECT_NEAR(ascent.estimate.mean_run, ascent.true_run, 0.01);
  const DepthCount descent = countFromDepth(80);
  EXPECT_EQ(descent.visible, 4);
  expectEveryVisibleStep(descent, 80);
  EXPECT_NEAR(descent.estimate.mean_run, descent.true_run, 0.01);
}

TEST(DepthStepCount, LowestTreadsNosingIsWhereTheRaysStartPassingIt) {
  // Descending from 1.08 m and 1.51 m (scenes 7 and 93): the extension's refinement put the
  // lowest visible tread's nosing at its on-plane points' front quantile, and a few stray points
  // 5-10 cm in front of the nosing (of about 60) moved it there: the tread's patch then lay
  // mostly where the rays pass the plane, and the step was refused. The edge the passing rays
  // place outvotes them: every visible step counts, the lowest a rise below the one above.
  for (const int index : {7, 93}) {
    const DepthCount c = countFromDepth(index);
    EXPECT_FALSE(c.ascending) << "scene " << index;
    expectEveryVisibleStep(c, index);
    const auto& steps = c.estimate.steps;
    ASSERT_GE(steps.size(), 2u) << "scene " << index;
    EXPECT_NEAR(steps[steps.size() - 2].height - steps.back().height, c.true_rise, 0.02)
        << "scene " << index;
    EXPECT_NEAR(steps[steps.size() - 2].nosing_x - steps.back().nosing_x, c.true_run, 0.03)
        << "scene " << index;
  }
}

}  // namespace
}  // namespace stairnet
