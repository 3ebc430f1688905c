#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "stairnet/geometry/stair_model.hpp"
#include "stairnet/geometry/stair_plausibility.hpp"

namespace stairnet {
namespace {

// A hand-made step: its rise and run, which surfaces were seen, the tread's free-fit tilt and
// the riser's seen height (NaN: not measured).
StairStepEstimate step(double rise, double run, bool tread, bool riser, double tread_tilt_deg,
                       double riser_height) {
  StairStepEstimate s;
  s.rise = rise;
  s.run = run;
  s.has_tread = tread;
  s.has_riser = riser;
  s.tread_tilt_deg = tread ? tread_tilt_deg : NAN;
  s.riser_tilt_deg = riser ? 0.5 : NAN;
  s.riser_height = riser ? riser_height : NAN;
  return s;
}

StairEstimate stairOf(StairDirection direction, const std::vector<StairStepEstimate>& steps) {
  StairEstimate e;
  e.detected = true;
  e.direction = direction;
  e.steps = steps;
  e.step_count = static_cast<int>(steps.size());
  return e;
}

constexpr StairDirection kUp = StairDirection::kAscending;
constexpr StairDirection kDown = StairDirection::kDescending;

TEST(StairPlausibility, RealTwoStepStairPasses) {
  const StairModelParams params;
  // Risers 0.17 m seen whole under level treads (free fits within half a degree).
  const StairEstimate stair = stairOf(
      kUp, {step(0.17, 0.28, true, true, 0.3, 0.17), step(0.17, NAN, true, true, 0.5, 0.165)});
  EXPECT_EQ(findImplausibility(stair, params), Implausibility::kNone);
  // The depth's tread-only pass withholds the risers: level treads at two heights still pass.
  const StairEstimate treads = stairOf(
      kUp, {step(NAN, 0.25, true, false, 0.1, NAN), step(0.21, NAN, true, false, 0.2, NAN)});
  EXPECT_EQ(findImplausibility(treads, params, false), Implausibility::kNone);
}

TEST(StairPlausibility, RampIsRefused) {
  const StairModelParams params;
  // A 10 degree ramp cut into bands by height: two "treads" 0.4 m apart and 0.07 m higher
  // (tan 10 deg * 0.4), each tilted like the ramp, no riser.
  const StairEstimate ramp = stairOf(
      kUp, {step(NAN, 0.40, true, false, 9.8, NAN), step(0.07, NAN, true, false, 10.3, NAN)});
  EXPECT_EQ(findImplausibility(ramp, params, false), Implausibility::kTiltedTread);
  // Where the frame had risers elsewhere, a flight seen from below without one is refused first.
  EXPECT_EQ(findImplausibility(ramp, params, true), Implausibility::kNoRiserInAscent);
  // A tilt just inside the limit is level.
  StairEstimate gentle = ramp;
  for (StairStepEstimate& s : gentle.steps) s.tread_tilt_deg = kMaxLevelTreadTiltDeg - 0.1;
  EXPECT_EQ(findImplausibility(gentle, params, false), Implausibility::kNone);
}

TEST(StairPlausibility, TableTopAndFurnitureFrontsAreRefused) {
  const StairModelParams params;
  // A table top seen as a tread alone: no riser under it reaching the floor.
  EXPECT_EQ(findImplausibility(stairOf(kUp, {step(NAN, NAN, true, false, 0.2, NAN)}), params),
            Implausibility::kIncompleteSingleStep);
  // A lone vertical face (a wall's foot): a riser without a tread.
  EXPECT_EQ(findImplausibility(stairOf(kUp, {step(0.22, NAN, false, true, NAN, 0.22)}), params),
            Implausibility::kIncompleteSingleStep);
  // A curb: riser and tread seen, a plausible rise.
  EXPECT_EQ(findImplausibility(stairOf(kUp, {step(0.15, NAN, true, true, 0.2, 0.15)}), params),
            Implausibility::kNone);
  // A seat's top linked to a sofa back 0.27 m higher whose front reaches 0.48 m down.
  const StairEstimate sofa = stairOf(
      kUp, {step(NAN, 0.28, true, false, 0.4, NAN), step(0.27, NAN, false, true, NAN, 0.48)});
  EXPECT_EQ(findImplausibility(sofa, params), Implausibility::kRiserTooTall);
}

TEST(StairPlausibility, LongFlightKeepsABlurredFarRiser) {
  const StairModelParams params;
  // At 4 m the masks blur the fourth riser into the treads beside it (0.58 m seen): the other
  // steps carry the evidence.
  std::vector<StairStepEstimate> steps;
  for (int i = 0; i < 5; ++i)
    steps.push_back(step(0.2, 0.28, i == 0, true, 0.5, i == 3 ? 0.58 : 0.18));
  EXPECT_EQ(findImplausibility(stairOf(kUp, steps), params), Implausibility::kNone);
  steps.resize(2);
  steps[1].riser_height = 0.58;
  EXPECT_EQ(findImplausibility(stairOf(kUp, steps), params), Implausibility::kRiserTooTall);
}

TEST(StairPlausibility, DescendingFlightShowsNoRiser) {
  const StairModelParams params;
  // From above the treads' free fits take in the nosings' mixed depth: tilts of tens of
  // degrees are no evidence there.
  const StairEstimate down = stairOf(
      kDown, {step(0.18, NAN, true, false, 25.0, NAN), step(0.18, 0.27, true, false, 1.0, NAN)});
  EXPECT_EQ(findImplausibility(down, params), Implausibility::kNone);
  // A face towards the robot below a "step" of a descending flight (a door jamb).
  StairEstimate jamb = down;
  jamb.steps[0] = step(0.06, NAN, false, true, NAN, 0.06);
  EXPECT_EQ(findImplausibility(jamb, params), Implausibility::kRiserFacingDownstairsView);
  // In a flight of four the other steps carry the evidence (a tread's edge band the masks call
  // riser makes a step of its own there).
  jamb.steps.push_back(step(0.18, 0.27, true, false, 0.5, NAN));
  jamb.steps.push_back(step(0.18, 0.27, true, false, 0.5, NAN));
  EXPECT_EQ(findImplausibility(jamb, params), Implausibility::kNone);
}

TEST(StairPlausibility, NoStairIsNothingToRefuse) {
  EXPECT_EQ(findImplausibility(StairEstimate(), StairModelParams()), Implausibility::kNone);
  EXPECT_STREQ(implausibilityName(Implausibility::kNone), "plausible");
  EXPECT_STREQ(implausibilityName(Implausibility::kTiltedTread), "tread alone not level");
}

}  // namespace
}  // namespace stairnet
