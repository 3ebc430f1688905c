#include "stairnet/geometry/edge_uncertainty.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "stairnet/geometry/footholds.hpp"

namespace stairnet {
namespace {

// A hand-made ascending flight in a stair frame equal to the estimate's frame (x climbing, z
// up): `count` steps 1 m wide, rise 0.17, run 0.28, each with a riser facing downstairs and
// edge sigmas of 2 mm once calibrated (the estimator's own nosing and side sigmas are larger by
// the calibration's factors).
StairEstimate flight(int count) {
  StairEstimate estimate;
  estimate.detected = true;
  for (int i = 0; i < count; ++i) {
    StairStepEstimate step;
    step.index = i;
    step.run = 0.28;
    step.nosing_x = 0.28 * i;
    step.height = 0.17 * i;
    step.nosing_start = Eigen::Vector3d(step.nosing_x, -0.5, step.height);
    step.nosing_end = Eigen::Vector3d(step.nosing_x, 0.5, step.height);
    step.nosing_stddev = 0.002 / kOwnNosingSigmaScale;
    step.back_stddev = 0.002;
    step.start_side_stddev = step.end_side_stddev = 0.002 / kOwnSideSigmaScale;
    step.has_riser = true;
    step.riser_plane.normal = -Eigen::Vector3d::UnitX();
    estimate.steps.push_back(step);
  }
  estimate.step_count = count;
  return estimate;
}

std::vector<EdgeUncertainty> sigmasOf(const StairEstimate& estimate) {
  std::vector<EdgeUncertainty> sigmas;
  edgeUncertainties(estimate, sigmas);
  EXPECT_EQ(sigmas.size(), estimate.steps.size());
  return sigmas;
}

TEST(EdgeUncertainty, ARegularFlightKeepsItsStepsOwnSigmas) {
  for (const EdgeUncertainty& e : sigmasOf(flight(4))) {
    EXPECT_NEAR(e.nosing, 0.002, 1e-12);
    EXPECT_NEAR(e.back, 0.002, 1e-12);
    EXPECT_NEAR(e.start_side, 0.002, 1e-12);
    EXPECT_NEAR(e.end_side, 0.002, 1e-12);
    EXPECT_NEAR(e.yaw_rad, 0.0, 1e-12);
  }
}

TEST(EdgeUncertainty, TheEstimatorsOwnNosingAndSideSigmasAreCalibratedTheBacksKept) {
  StairEstimate estimate = flight(4);
  for (StairStepEstimate& step : estimate.steps) {
    step.nosing_stddev = step.back_stddev = step.start_side_stddev = step.end_side_stddev = 0.01;
  }
  for (const EdgeUncertainty& e : sigmasOf(estimate)) {
    EXPECT_NEAR(e.nosing, 0.006, 1e-12);
    EXPECT_NEAR(e.start_side, 0.005, 1e-12);
    EXPECT_NEAR(e.end_side, 0.005, 1e-12);
    EXPECT_NEAR(e.back, 0.01, 1e-12);
  }
  // A side at the image border keeps its own: nothing measured that calibration there.
  estimate.steps[1].start_side_at_border = true;
  const std::vector<EdgeUncertainty> sigmas = sigmasOf(estimate);
  EXPECT_NEAR(sigmas[1].start_side, 0.01, 1e-12);
  EXPECT_NEAR(sigmas[1].end_side, 0.005, 1e-12);
}

TEST(EdgeUncertainty, RisersTurnedFromTheClimbingDirectionAddTheYawAtTheEdgesEnds) {
  // Every riser 0.02 rad off the climbing direction: the direction is off by that much, and
  // the ends of a 1 m nosing by 0.5 m x 0.02 = 1 cm along the climb.
  StairEstimate estimate = flight(3);
  const double angle = 0.02;
  for (StairStepEstimate& step : estimate.steps)
    step.riser_plane.normal = -Eigen::Vector3d(std::cos(angle), std::sin(angle), 0.0);
  for (const EdgeUncertainty& e : sigmasOf(estimate)) {
    EXPECT_NEAR(e.yaw_rad, angle, 1e-9);
    EXPECT_NEAR(e.nosing, std::hypot(0.002, 0.01), 1e-9);
    EXPECT_NEAR(e.back, std::hypot(0.002, 0.01), 1e-9);
    // The sides' ends move across by half the run (0.14 m) x 0.02 = 2.8 mm.
    EXPECT_NEAR(e.start_side, std::hypot(0.002, 0.0028), 1e-9);
    EXPECT_NEAR(e.end_side, std::hypot(0.002, 0.0028), 1e-9);
  }
  // Risers either side of the direction by the same angle: the RMS, as the spread.
  estimate.steps[1].riser_plane.normal = -Eigen::Vector3d(std::cos(angle), -std::sin(angle), 0.0);
  EXPECT_NEAR(sigmasOf(estimate)[0].yaw_rad, angle, 1e-9);
  // Steps without a riser say nothing about the direction.
  for (StairStepEstimate& step : estimate.steps) step.has_riser = false;
  EXPECT_NEAR(sigmasOf(estimate)[0].yaw_rad, 0.0, 1e-12);
}

TEST(EdgeUncertainty, ANosingOffTheFlightsLatticeIsKnownNoBetterThanItsOffset) {
  // The third of five nosings 3 cm too far forward: its nosing sigma is at least 3 cm, and so
  // is the back edge of the step below it (its back edge is that nosing).
  StairEstimate estimate = flight(5);
  estimate.steps[2].nosing_x -= 0.03;
  const std::vector<EdgeUncertainty> sigmas = sigmasOf(estimate);
  EXPECT_NEAR(sigmas[2].nosing, std::hypot(0.002, 0.03), 1e-9);
  EXPECT_NEAR(sigmas[1].back, std::hypot(0.002, 0.03), 1e-9);
  EXPECT_NEAR(sigmas[1].nosing, 0.002, 1e-9);
  EXPECT_NEAR(sigmas[2].back, 0.002, 1e-9);
  EXPECT_NEAR(sigmas[4].nosing, 0.002, 1e-9);
  // Two steps give no redundancy: nothing is added.
  StairEstimate two = flight(2);
  two.steps[1].nosing_x -= 0.03;
  EXPECT_NEAR(sigmasOf(two)[1].nosing, 0.002, 1e-12);
}

TEST(EdgeUncertainty, ADescendingFlightsBackEdgeIsTheNosingBeforeItInWalkingOrder) {
  // Walking order goes down: step 0 is the top, nosing_x falls. The back edge of step 2 is
  // step 1's nosing.
  StairEstimate estimate = flight(5);
  for (StairStepEstimate& step : estimate.steps) step.nosing_x = -step.nosing_x;
  estimate.steps[1].nosing_x += 0.03;
  const std::vector<EdgeUncertainty> sigmas = sigmasOf(estimate);
  EXPECT_NEAR(sigmas[1].nosing, std::hypot(0.002, 0.03), 1e-9);
  EXPECT_NEAR(sigmas[2].back, std::hypot(0.002, 0.03), 1e-9);
  EXPECT_NEAR(sigmas[0].back, 0.002, 1e-9);
}

TEST(EdgeUncertainty, TreadEdgesScatteredAgainstTheRiserFacesWidenTheNosingsAndBacks) {
  // The frame's tread-riser pairs' overhangs spread by 1.5 cm: the tread edges scatter, and
  // every nosing (a tread edge, or a riser less their median overhang) is known no better; so
  // is a back edge at the next nosing.
  StairEstimate estimate = flight(4);
  for (StairStepEstimate& step : estimate.steps) step.overhang_spread = 0.015;
  std::vector<EdgeUncertainty> sigmas = sigmasOf(estimate);
  for (std::size_t i = 0; i < sigmas.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_NEAR(sigmas[i].nosing, std::hypot(0.002, 0.015), 1e-12);
    // The top step's back is its own (no next nosing).
    EXPECT_NEAR(sigmas[i].back, i + 1 < sigmas.size() ? std::hypot(0.002, 0.015) : 0.002, 1e-12);
    EXPECT_NEAR(sigmas[i].start_side, 0.002, 1e-12);
  }
  // Agreeing edges (no spread), or fewer than two pairs (NaN): the steps' own sigmas.
  for (const double spread : {0.0, kNotEstimated}) {
    for (StairStepEstimate& step : estimate.steps) step.overhang_spread = spread;
    for (const EdgeUncertainty& e : sigmasOf(estimate)) {
      EXPECT_NEAR(e.nosing, 0.002, 1e-12);
      EXPECT_NEAR(e.back, 0.002, 1e-12);
    }
  }
  // A back at the next riser's measured face (2 cm behind the next nosing, 3 mm sigma) rests on
  // that plane, not on the tread edges: the spread widens the nosings only.
  for (StairStepEstimate& step : estimate.steps) {
    step.overhang_spread = 0.015;
    step.riser_plane.offset = step.nosing_x + 0.02;
    step.riser_stddev = 0.003;
  }
  sigmas = sigmasOf(estimate);
  EXPECT_NEAR(sigmas[1].nosing, std::hypot(0.002, 0.015), 1e-12);
  EXPECT_NEAR(sigmas[1].back, 0.003, 1e-12);
}

TEST(EdgeUncertainty, FootholdsKeepFurtherFromANosingWhoseEdgesDisagree) {
  StairEstimate estimate = flight(5);
  std::vector<Foothold> footholds;
  // Step 1's front: the nosing 0.28 + 0.04 + 2 sigmas, 2 mm agreeing, hypot(2, 10) mm with the
  // pairs' overhangs 1 cm apart; the back likewise (the next nosing's).
  estimate.steps[1].overhang_spread = estimate.steps[2].overhang_spread = 0.01;
  computeFootholds(estimate, FootholdParams(), footholds);
  const double sigma = std::hypot(0.002, 0.01);
  EXPECT_NEAR(footholds[1].region[0].x(), 0.32 + 2.0 * sigma, 1e-9);
  EXPECT_NEAR(footholds[1].region[1].x(), 0.53 - 2.0 * sigma, 1e-9);
  EXPECT_EQ(footholds[1].status, FootholdStatus::kOk);
  EXPECT_NEAR(footholds[0].region[0].x(), 0.044, 1e-9);
  // Edges 4 cm apart: beyond kMaxEdgeStddev, withheld, with the step below whose back edge it
  // is; step 2 keeps its region.
  estimate.steps[1].overhang_spread = 0.04;
  computeFootholds(estimate, FootholdParams(), footholds);
  EXPECT_EQ(footholds[1].status, FootholdStatus::kUncertain);
  EXPECT_EQ(footholds[0].status, FootholdStatus::kUncertain);
  EXPECT_EQ(footholds[2].status, FootholdStatus::kOk);
}

TEST(EdgeUncertainty, FootholdsWidenByTheCalibratedSigmasAndWithholdTooUncertainEdges) {
  StairEstimate estimate = flight(5);
  std::vector<Foothold> footholds;
  computeFootholds(estimate, FootholdParams(), footholds);
  ASSERT_EQ(footholds.size(), 5u);
  // Step 1: front 0.28 + 0.04 + 2 x 0.002, back 0.56 - 0.03 - 2 x 0.002.
  EXPECT_NEAR(footholds[1].region[0].x(), 0.324, 1e-9);
  EXPECT_NEAR(footholds[1].region[1].x(), 0.526, 1e-9);
  EXPECT_EQ(footholds[1].status, FootholdStatus::kOk);
  // The third nosing 4 cm off the lattice: beyond kMaxEdgeStddev, its region and the one
  // whose back edge it is are withheld; the others stay usable.
  estimate.steps[2].nosing_x -= 0.04;
  computeFootholds(estimate, FootholdParams(), footholds);
  EXPECT_EQ(footholds[2].status, FootholdStatus::kUncertain);
  EXPECT_EQ(footholds[1].status, FootholdStatus::kUncertain);
  EXPECT_TRUE(footholds[2].has_region);
  EXPECT_FALSE(footholds[2].usable());
  EXPECT_EQ(footholds[0].status, FootholdStatus::kOk);
  EXPECT_EQ(footholds[3].status, FootholdStatus::kOk);
  EXPECT_STREQ(footholdStatusName(FootholdStatus::kUncertain), "edge too uncertain");
}

}  // namespace
}  // namespace stairnet
