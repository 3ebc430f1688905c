// StairModelEstimator on views with clutter and mask errors: stray surfaces labelled tread or
// riser, the floor labelled tread, masks spilling past a nosing, a box hiding a riser's foot.
#include <cmath>

#include <gtest/gtest.h>

#include "stair_model_scenarios.hpp"

namespace stairnet {
namespace {

using test::Result;
using test::run;
using test::Scenario;
using test::testIntrinsics;
using test::TestStair;

using test::ascendingFront;
using test::descendingFromLanding;
using test::withStrayTread;

// A large stray "tread" between the camera and the flight, higher than the landing (a table
// top): the flight's own surfaces still say which way it climbs.
TEST(StairModel, AStrayTreadBeforeTheFlightDoesNotTurnTheStairAround) {
  const Scenario s = withStrayTread(-1.3, -0.6, 0.2, 1.0, 0.7);
  const Result r = run(s);
  ASSERT_GT(r.clouds.tread.size(), 0u);
  ASSERT_TRUE(r.estimate.detected);
  EXPECT_EQ(r.estimate.direction, StairDirection::kAscending);
  EXPECT_NEAR(r.estimate.climbDirection().dot(Eigen::Vector3d::UnitX()), 1.0, 1e-3);
  EXPECT_EQ(r.estimate.step_count, s.stair.steps);
  EXPECT_NEAR(r.estimate.mean_rise, s.stair.rise, 0.003);
}

// A stray "tread" before the flight at a height between two steps' (a box): in height order it
// sits between them, and the flight must not break there.
TEST(StairModel, AStrayTreadBetweenTwoStepHeightsDoesNotCutTheFlight) {
  const Scenario s = withStrayTread(-0.75, -0.35, 0.2, 1.0, 1.5 * TestStair().rise);
  const Result r = run(s);
  ASSERT_TRUE(r.estimate.detected);
  EXPECT_EQ(r.estimate.direction, StairDirection::kAscending);
  EXPECT_EQ(r.estimate.step_count, s.stair.steps);
  EXPECT_NEAR(r.estimate.mean_rise, s.stair.rise, 0.003);
  EXPECT_NEAR(r.estimate.mean_run, s.stair.run, 0.003);
  EXPECT_NEAR(r.estimate.stair_pose.translation().norm(), 0.0, 0.01);
}

// A stray "tread" on the landing that links to the flight (plausible rise and run) but whose
// rise is half the others' is no step.
TEST(StairModel, AStrayAboveTheLandingWithAnOddRiseIsNoStep) {
  const TestStair stair;
  const double landing_nosing = stair.nosingX(stair.steps);
  const Scenario s = withStrayTread(landing_nosing + 0.30, landing_nosing + 0.60, -0.3, 0.3,
                                    stair.treadHeight(stair.steps) + 0.5 * stair.rise);
  const Result r = run(s);
  ASSERT_TRUE(r.estimate.detected);
  EXPECT_EQ(r.estimate.step_count, s.stair.steps);
  EXPECT_NEAR(r.estimate.mean_rise, s.stair.rise, 0.003);
  EXPECT_NEAR(r.estimate.mean_run, s.stair.run, 0.003);
}

// A "tread" above the camera (a mask on a wall or a riser, seen from below) would link to the
// flight as one more step: a tread's top cannot be seen from below it.
TEST(StairModel, ATreadAboveTheCameraIsNoStep) {
  const TestStair stair;
  Scenario s = ascendingFront(1.5, 0.6);  // eye 0.43 m up: the landing (0.51 m) is above it
  const double beyond = stair.nosingX(stair.steps) + stair.run;
  s.stray_x0 = beyond;
  s.stray_x1 = beyond + 0.3;
  s.stray_y0 = -0.4;
  s.stray_y1 = 0.4;
  s.stray_z = stair.treadHeight(stair.steps) + stair.rise;  // where a fifth step would be
  const Result r = run(s);
  ASSERT_TRUE(r.estimate.detected);
  EXPECT_EQ(r.estimate.step_count, stair.steps);
  EXPECT_NEAR(r.estimate.mean_rise, stair.rise, 0.005);
}

// The floor in front of the flight labelled tread, one run deep: without a riser it would pass
// for a step below the first (plausible rise and run). The depth image shows the floor going on
// past the mask's front edge, where a nosing would end.
// The view from above the flight with the floor in front of the first riser labelled tread,
// `depth` metres deep (from 2 cm before the riser).
Scenario floorPatchBefore(double depth) {
  const TestStair stair;
  Scenario s = ascendingFront(1.8, 1.2);
  s.stray_x0 = -depth - 0.02;
  s.stray_x1 = -0.02;
  s.stray_y0 = -0.4;
  s.stray_y1 = 0.4;
  s.stray_z = -stair.rise + 0.001;  // just above the floor, so that it is painted over it
  return s;
}

TEST(StairModel, AFloorPatchLabelledTreadIsNoStepWhereTheDepthShowsTheFloorGoingOn) {
  const TestStair stair;
  Scenario s = floorPatchBefore(stair.run);
  s.with_depth_image = true;
  const Result r = run(s);
  ASSERT_TRUE(r.estimate.detected);
  EXPECT_EQ(r.estimate.step_count, stair.steps);
  EXPECT_NEAR(r.estimate.stair_pose.translation().x(), 0.0, 0.02);
}

// The depth labels stop a few rows short of the image border, so a floor patch labelled tread
// there has a front edge inside the view. Where the floor test's probes in front of that edge
// fall below the image, the view ends the patch, not a nosing: it is no step.
TEST(StairModel, AFloorPatchEndingJustAboveTheImageBottomIsNoStep) {
  const TestStair stair;
  Scenario s = floorPatchBefore(stair.run);
  s.with_depth_image = true;
  // Slide the camera along the flight until the bottom image row meets the floor 3 cm in front
  // of the patch.
  const PinholeIntrinsics k = testIntrinsics();
  const Eigen::Vector3d eye = s.stair_from_camera.translation();
  const Eigen::Vector3d bottom_ray =
      s.stair_from_camera.linear() * Eigen::Vector3d(0.0, (k.height - 1 - k.cy) / k.fy, 1.0);
  const double bottom_x = eye.x() + (-stair.rise - eye.z()) / bottom_ray.z() * bottom_ray.x();
  s.stair_from_camera.translation().x() += s.stray_x0 - 0.03 - bottom_x;
  const Result r = run(s);
  ASSERT_TRUE(r.estimate.detected);
  EXPECT_EQ(r.estimate.step_count, stair.steps);
  EXPECT_NEAR(r.estimate.stair_pose.translation().x(), 0.0, 0.02);
}

// The floor test must not take a real nosing for floor at a distance: its probe in front of the
// edge reaches beyond what depth noise allows (at 3 m the tolerance is 7 cm; a 6 cm probe's ray
// meets the riser below about 6 cm behind the tread's plane, within it). Treads seen without
// their risers, from 3 m.
TEST(StairModel, TheFloorTestDoesNotTakeDistantNosingsForFloor) {
  Scenario s = ascendingFront(3.0, 1.0);
  s.risers_unlabelled = true;
  s.with_depth_image = true;
  const Result r = run(s);
  ASSERT_TRUE(r.estimate.detected);
  EXPECT_EQ(r.estimate.step_count, s.stair.steps);
}

// Seen from below a flight shows its risers: where the labels could show risers but show none
// (treads alone at two heights: a seat and a shelf), the gate refuses the stair.
TEST(StairModel, AnAscentWhoseLabelsShowNoRiserIsRefused) {
  Scenario s = ascendingFront(1.5, 1.0);
  s.risers_unlabelled = true;
  s.with_depth_image = true;
  s.risers_claimed_labelled = true;
  EXPECT_FALSE(run(s).estimate.detected);
  s.risers_claimed_labelled = false;
  EXPECT_TRUE(run(s).estimate.detected);
}

// Without the depth image, the floor patch before the flight links with one rise, but its
// "nosing" (where its mask ends) is far from a run in front of the first: real flights have
// uniform runs.
TEST(StairModel, AFloorPatchWithAnOddRunIsNoStep) {
  const TestStair stair;
  const Result r = run(floorPatchBefore(0.45));
  ASSERT_TRUE(r.estimate.detected);
  EXPECT_EQ(r.estimate.step_count, stair.steps);
  EXPECT_NEAR(r.estimate.mean_run, stair.run, 0.005);
}

// A side wall labelled riser faces across the flight: it is no riser of the flight and must
// not set the typical riser's height (which decides whether a riser cut by the image border
// is a step).
TEST(StairModel, ASidewaysRiserIsNoRiserOfTheFlight) {
  const TestStair stair;
  Scenario s = ascendingFront(1.5, 1.0);
  // A 0.6 m tall wall beside the flight, ending before the first riser.
  s.wall_y = 0.5 * stair.width + 0.1;
  s.wall_x0 = -0.9;
  s.wall_x1 = -0.2;
  s.wall_z0 = -stair.rise;
  s.wall_z1 = 0.6;
  const Result r = run(s);
  ASSERT_TRUE(r.estimate.detected);
  EXPECT_EQ(r.estimate.step_count, stair.steps);
  // Every measured riser is one of the flight's: its position is a riser's x.
  for (const SurfaceSummary& surface : r.surfaces) {
    if (surface.surface == kRiser) {
      EXPECT_GT(surface.position, -0.05);
    }
  }
}

// The network's tread mask spills past a nosing at one end of the step (over an open side of
// the flight, where it meets a wall): in the depth image a narrow tongue of the tread's plane
// reaching 20 cm over the step below. The nosing runs across the whole width; the tongue must
// not move it (before, the front edge was the tongue's and the flight ended there).
TEST(StairModel, AMaskSpillingPastANosingAtOneEndDoesNotMoveIt) {
  Scenario s = descendingFromLanding();
  const int step = 3;
  s.stray_x0 = s.stair.nosingX(step) - 0.2;
  s.stray_x1 = s.stair.nosingX(step);
  s.stray_y0 = 0.5 * s.stair.width - 0.08;
  s.stray_y1 = 0.5 * s.stair.width;
  s.stray_z = s.stair.treadHeight(step);
  const Result r = run(s);
  ASSERT_TRUE(r.estimate.detected);
  EXPECT_EQ(r.estimate.step_count, s.stair.steps);
  EXPECT_NEAR(r.estimate.mean_run, s.stair.run, 0.005);
  for (const StairStepEstimate& estimated : r.estimate.steps) {
    const Eigen::Vector3d nosing = 0.5 * (estimated.nosing_start + estimated.nosing_end);
    if (std::abs(nosing.z() - s.stair.treadHeight(step)) < 0.02) {
      EXPECT_NEAR(nosing.x(), s.stair.nosingX(step), 0.01);
    }
  }
}

// The same spill over 40 % of the width, onto the top 10 cm of the riser below the nosing: too
// wide to be told from the surface by its share, but the depth there is the riser's, far off the
// tread's plane along the rays.
TEST(StairModel, AWideMaskSpillWhoseDepthIsOffThePlaneDoesNotMoveTheNosing) {
  Scenario s = ascendingFront(1.8, 1.6);
  const int step = 2;
  s.spill_step = step;
  s.spill_depth = 0.10;
  s.spill_y0 = -0.5 * s.stair.width;
  s.spill_y1 = -0.1 * s.stair.width;
  const Result r = run(s);
  ASSERT_TRUE(r.estimate.detected);
  EXPECT_EQ(r.estimate.step_count, s.stair.steps);
  int fronts = 0;
  for (const SurfaceSummary& surface : r.surfaces) {
    if (surface.surface == kTread &&
        std::abs(surface.position - s.stair.treadHeight(step)) < 0.02) {
      ++fronts;
      EXPECT_NEAR(surface.low, s.stair.nosingX(step), 0.01);
    }
  }
  EXPECT_EQ(fronts, 1);
}

// A box in front of the first riser hides its foot over most of the width: the box's top is an
// edge of the riser's mask, not the riser's bottom, which the strips beside the box still show.
TEST(StairModel, ABoxHidingMostOfARisersFootDoesNotRaiseIt) {
  Scenario s = ascendingFront(1.5, 0.8);
  // The box's front face, 5 cm before the riser and 12 cm tall, across 70 % of the width: from
  // the camera it hides the riser's lower 10 cm.
  s.box_x = -0.05;
  s.box_y0 = -0.35;
  s.box_y1 = 0.35;
  s.box_z1 = -s.stair.rise + 0.12;
  const Result r = run(s);
  ASSERT_TRUE(r.estimate.detected);
  EXPECT_EQ(r.estimate.step_count, s.stair.steps);
  EXPECT_NEAR(r.estimate.mean_rise, s.stair.rise, 0.003);
  int first_risers = 0;
  for (const SurfaceSummary& surface : r.surfaces) {
    if (surface.surface == kRiser && std::abs(surface.position) < 0.03) {
      ++first_risers;
      EXPECT_NEAR(surface.low, -s.stair.rise, 0.01);
    }
  }
  EXPECT_EQ(first_risers, 1);
}

// A curb whose riser's lower part a box 0.6 m in front of it hides (its front face 0.36 m
// tall): the riser's mask ends at the box's edge, a "rise" of about 10 cm. The depth at the
// foot, in front of the riser, is the box's, far nearer than the floor there: the rise is not
// measured and a single step without one is no stair.
TEST(StairModel, ARiserWhoseFootIsHiddenMeasuresNoRise) {
  Scenario s = ascendingFront(1.5, 0.8);
  s.stair.steps = 1;
  s.with_depth_image = true;
  const Result curb = run(s);
  ASSERT_TRUE(curb.estimate.detected);
  EXPECT_EQ(curb.estimate.step_count, 1);
  EXPECT_NEAR(curb.estimate.steps.front().rise, s.stair.rise, 0.005);

  s.box_x = -0.6;
  s.box_y0 = -0.8;
  s.box_y1 = 0.8;
  s.box_z1 = 0.19;
  Scenario without_depth = s;
  without_depth.with_depth_image = false;
  const Result cut = run(without_depth);
  ASSERT_TRUE(cut.estimate.detected);
  EXPECT_LT(cut.estimate.steps.front().rise, s.stair.rise - 0.04);
  EXPECT_FALSE(run(s).estimate.detected);

  // A flight behind the same box keeps its steps: the others measure the rise.
  s.stair.steps = 4;
  const Result flight = run(s);
  ASSERT_TRUE(flight.estimate.detected);
  EXPECT_EQ(flight.estimate.step_count, 4);
  EXPECT_NEAR(flight.estimate.mean_rise, s.stair.rise, 0.005);
}

}  // namespace
}  // namespace stairnet
