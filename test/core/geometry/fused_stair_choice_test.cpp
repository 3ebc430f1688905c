// fuseStairEstimates and markEvidence on hand-made estimates: which source's stair the fused
// model takes, and the evidence it reports.

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "stairnet/geometry/fused_stair_choice.hpp"

namespace stairnet {
namespace {

constexpr double kRun = 0.28;

// An ascending flight in the target frame: nosing k at x = offset + k run, height sum of the
// rises before it (the first rise is to the floor), 1 m wide.
StairEstimate flight(const std::vector<double>& rises, double offset) {
  StairEstimate e;
  e.detected = true;
  e.direction = StairDirection::kAscending;
  e.confidence = 0.8;
  double height = 0.0, total = 0.0;
  for (std::size_t k = 0; k < rises.size(); ++k) {
    height += rises[k];
    StairStepEstimate s;
    s.index = static_cast<int>(k);
    s.rise = rises[k];
    s.run = k + 1 < rises.size() ? kRun : kNotEstimated;
    s.has_tread = s.has_riser = true;
    const double x = offset + static_cast<double>(k) * kRun;
    s.nosing_start = Eigen::Vector3d(x, -0.5, height);
    s.nosing_end = Eigen::Vector3d(x, 0.5, height);
    e.steps.push_back(s);
    total += rises[k];
  }
  e.step_count = static_cast<int>(e.steps.size());
  e.mean_rise = total / static_cast<double>(rises.size());
  e.mean_run = kRun;
  return e;
}

TEST(FusedStairChoice, MarkEvidenceMatchesNosingsWithinASixthOfAStep) {
  // Smaller step dimension 0.17: matches within 0.17 / 6 = 2.8 cm, at least 3 cm.
  StairEstimate chosen = flight({0.17, 0.17, 0.17}, 1.0);
  const StairEstimate near = flight({0.17, 0.17}, 1.025);
  markEvidence(near, EvidenceSource::kNetwork, chosen);
  EXPECT_EQ(chosen.steps[0].source, EvidenceSource::kBoth);
  EXPECT_EQ(chosen.steps[1].source, EvidenceSource::kBoth);
  EXPECT_EQ(chosen.steps[2].source, EvidenceSource::kNetwork);
  EXPECT_EQ(chosen.source, EvidenceSource::kBoth);
  EXPECT_NEAR(chosen.confidence, 0.8 * (0.7 + 0.3 * 2.0 / 3.0), 1e-12);
  StairEstimate apart = flight({0.17, 0.17}, 1.0);
  markEvidence(flight({0.17, 0.17}, 1.04), EvidenceSource::kDepth, apart);
  EXPECT_EQ(apart.source, EvidenceSource::kDepth);
  EXPECT_NEAR(apart.confidence, 0.8 * 0.7, 1e-12);
}

TEST(FusedStairChoice, LongerDepthFlightWinsAnEqualOneDoesNot) {
  const StairModelParams params;
  const StairEstimate network = flight({0.17, 0.17, 0.17, 0.17}, 1.0);
  StairEstimate fused;
  fuseStairEstimates(network, flight({0.17, 0.17, 0.17, 0.17, 0.17}, 1.0), true, params, fused);
  EXPECT_EQ(fused.step_count, 5);
  EXPECT_EQ(fused.steps.back().source, EvidenceSource::kDepth);
  fuseStairEstimates(network, flight({0.17, 0.17, 0.17, 0.17}, 1.01), true, params, fused);
  EXPECT_EQ(fused.step_count, 4);
  EXPECT_EQ(fused.source, EvidenceSource::kBoth);
  EXPECT_EQ(fused.steps.front().source, EvidenceSource::kBoth);
}

TEST(FusedStairChoice, UnconfirmedShortNetworkStairGivesWayToTheDepths) {
  const StairModelParams params;
  // Rises 0.13, 0.186, 0.186: the first is 0.056 off the median, more than its 25 % (0.047),
  // so the network's stair lacks the depth-only evidence; the depth's flight lies 5 cm off
  // (at 2.5 m), so it confirms no step.
  const StairEstimate network = flight({0.13, 0.186, 0.186}, 2.5);
  const StairEstimate depth = flight({0.175, 0.186, 0.186}, 2.55);
  StairEstimate fused;
  fuseStairEstimates(network, depth, true, params, fused);
  ASSERT_TRUE(fused.detected);
  EXPECT_EQ(fused.step_count, 3);
  EXPECT_EQ(fused.source, EvidenceSource::kDepth);
  EXPECT_DOUBLE_EQ(fused.steps.front().nosing_start.x(), 2.55);
  // Without a depth stair nothing stands.
  fuseStairEstimates(network, StairEstimate(), true, params, fused);
  EXPECT_FALSE(fused.detected);
  // Where the depth could not be used the network's stair stands as it is.
  fuseStairEstimates(network, StairEstimate(), false, params, fused);
  EXPECT_EQ(fused.step_count, 3);
  EXPECT_EQ(fused.source, EvidenceSource::kNetwork);
}

TEST(FusedStairChoice, NetworkEndStepOfImpossibleRiseTheDepthMissesGivesWayToTheDepths) {
  const StairModelParams params;  // rises 0.05 .. 0.30
  // The network's first "step" is a floor patch 3 mm up; its other five are the depth's.
  const StairEstimate network = flight({0.003, 0.2, 0.2, 0.2, 0.2, 0.2}, 0.7);
  const StairEstimate depth = flight({0.203, 0.2, 0.2, 0.2, 0.2}, 0.7 + kRun);
  StairEstimate fused;
  fuseStairEstimates(network, depth, true, params, fused);
  EXPECT_EQ(fused.step_count, 5);
  EXPECT_DOUBLE_EQ(fused.steps.front().nosing_start.x(), 0.7 + kRun);
  // Confirmed by the depth, the same step stands: the depth found it too.
  fuseStairEstimates(network, flight({0.003, 0.2, 0.2, 0.2, 0.2}, 0.7), true, params, fused);
  EXPECT_EQ(fused.step_count, 6);
  // Inside the flight such a rise is a misplaced nosing: the network's stair stands.
  fuseStairEstimates(flight({0.2, 0.2, 0.003, 0.2, 0.2, 0.2}, 0.7), depth, true, params, fused);
  EXPECT_EQ(fused.step_count, 6);
  // A rise inside the limits is no reason.
  fuseStairEstimates(flight({0.06, 0.2, 0.2, 0.2, 0.2, 0.2}, 0.7), depth, true, params, fused);
  EXPECT_EQ(fused.step_count, 6);
}

TEST(FusedStairChoice, UnconfirmedAscentWithoutACompleteStepNeedsTheDepth) {
  const StairModelParams params;
  // Seed 4, non-stair scene 168 (demo model): a sofa's seat labelled tread alone and its back
  // riser alone a rise above and a run behind it; the depth found no stair there.
  StairEstimate network = flight({0.17, 0.17}, 3.6);
  network.steps[0].has_riser = false;
  network.steps[1].has_tread = false;
  StairEstimate fused;
  fuseStairEstimates(network, StairEstimate(), true, params, fused);
  EXPECT_FALSE(fused.detected);
  // Confirmed by the depth, the same stair stands.
  fuseStairEstimates(network, flight({0.17, 0.17}, 3.6), true, params, fused);
  EXPECT_EQ(fused.step_count, 2);
  // So does an unconfirmed one with a step that shows its riser and its tread.
  network.steps[0].has_riser = true;
  fuseStairEstimates(network, StairEstimate(), true, params, fused);
  EXPECT_EQ(fused.step_count, 2);
  EXPECT_EQ(fused.source, EvidenceSource::kNetwork);
}

TEST(FusedStairChoice, UnconfirmedDescentFromAnUnlevelLandingNeedsTheDepth) {
  const StairModelParams params;
  // Seed 4, scene 7 (demo model): a descent 1.42 m ahead showing only its top edge. The
  // network's "landing" is a sliver at the image's bottom whose free fit stands vertical, the
  // real landing its second step; the depth has no stair (its drop-off comes after).
  StairEstimate network = flight({0.17, 0.17}, 1.13);
  network.direction = StairDirection::kDescending;
  for (StairStepEstimate& s : network.steps) {
    s.has_riser = false;
    s.tread_tilt_deg = 0.2;
  }
  network.steps[0].tread_tilt_deg = 90.0;
  StairEstimate fused;
  fuseStairEstimates(network, StairEstimate(), true, params, fused);
  EXPECT_FALSE(fused.detected);
  // A level landing (its free fit within kMaxLevelTreadTiltDeg) and the network's stair stands.
  network.steps[0].tread_tilt_deg = 0.5;
  fuseStairEstimates(network, StairEstimate(), true, params, fused);
  EXPECT_EQ(fused.step_count, 2);
}

}  // namespace
}  // namespace stairnet
