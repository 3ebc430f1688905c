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
  s.tread_point_count = tread ? 500 : 0;
  s.riser_point_count = riser ? 500 : 0;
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
      kDown, {step(0.18, NAN, true, false, 1.0, NAN), step(0.18, 0.27, true, false, 25.0, NAN)});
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

// A descent seen by its treads alone: the landing, and the tread a rise below it.
StairEstimate descentOfTwoTreads(double landing_tilt_deg, double lower_tilt_deg) {
  return stairOf(kDown, {step(0.17, NAN, true, false, landing_tilt_deg, NAN),
                         step(NAN, 0.28, true, false, lower_tilt_deg, NAN)});
}

TEST(StairPlausibility, DescentStartsFromALevelLanding) {
  const StairModelParams params;
  // A real descent: the landing level (its free fit within a degree), the tread below it
  // tilted by the nosing's mixed depth.
  EXPECT_EQ(findImplausibility(descentOfTwoTreads(0.8, 18.0), params), Implausibility::kNone);
  // A 13 degree ramp seen from its top, the floor 0.25 m below its far part as the "tread".
  EXPECT_EQ(findImplausibility(descentOfTwoTreads(13.2, 0.0), params),
            Implausibility::kTiltedLanding);
  // Just inside the level limit the landing is level.
  EXPECT_EQ(findImplausibility(descentOfTwoTreads(kMaxLevelTreadTiltDeg - 0.1, 0.0), params),
            Implausibility::kNone);
  // A landing fitted vertical is a sliver of its edge, no ramp: the level tread below decides.
  EXPECT_EQ(findImplausibility(descentOfTwoTreads(89.9, 0.0), params), Implausibility::kNone);
  // Ascending, the first step is no landing: a tilted first tread under which its riser was
  // seen passes where the next tread is level.
  const StairEstimate up = stairOf(
      kUp, {step(0.17, 0.28, true, true, 13.2, 0.17), step(0.17, NAN, true, true, 0.0, 0.17)});
  EXPECT_EQ(findImplausibility(up, params), Implausibility::kNone);
}

TEST(StairPlausibility, ShortFlightNeedsALevelTread) {
  const StairModelParams params;
  // Two table legs (5 cm faces) the masks call tread, seen from above: both "treads" fitted
  // vertical.
  EXPECT_EQ(findImplausibility(descentOfTwoTreads(90.0, 89.9), params),
            Implausibility::kNoLevelTread);
  // One level tread is enough: the other a sliver of the landing's edge.
  EXPECT_EQ(findImplausibility(descentOfTwoTreads(90.0, 0.7), params), Implausibility::kNone);
  // Ascending with risers: treads tilted 6-7 degrees under a ramp's two "risers".
  const StairEstimate ramp = stairOf(
      kUp, {step(0.12, 0.40, true, true, 6.5, 0.12), step(0.12, NAN, true, true, 7.0, 0.12)});
  EXPECT_EQ(findImplausibility(ramp, params), Implausibility::kNoLevelTread);
  // No tread with a defined fit: nothing to test (far treads' fits are often undefined).
  StairEstimate unmeasured = ramp;
  for (StairStepEstimate& s : unmeasured.steps) s.tread_tilt_deg = NAN;
  EXPECT_EQ(findImplausibility(unmeasured, params), Implausibility::kNone);
  // In a flight of four the far treads' fits blur: the gate does not ask for a level one.
  StairEstimate longer = ramp;
  longer.steps.insert(longer.steps.begin() + 1, 2, step(0.12, 0.40, true, true, 6.0, 0.12));
  EXPECT_EQ(findImplausibility(longer, params), Implausibility::kNone);
}

TEST(StairPlausibility, CurbNeedsALevelTread) {
  const StairModelParams params;
  const StairEstimate curb = stairOf(kUp, {step(0.15, NAN, true, true, 0.3, 0.15)});
  EXPECT_EQ(findImplausibility(curb, params), Implausibility::kNone);
  // A door jamb's foot: a riser and a "tread" whose fit is no plane (a sliver).
  StairEstimate jamb = curb;
  jamb.steps[0].tread_tilt_deg = NAN;
  EXPECT_EQ(findImplausibility(jamb, params), Implausibility::kSingleStepTreadNotLevel);
  StairEstimate sloped = curb;
  sloped.steps[0].tread_tilt_deg = kMaxLevelTreadTiltDeg + 0.5;
  EXPECT_EQ(findImplausibility(sloped, params), Implausibility::kSingleStepTreadNotLevel);
}

TEST(StairPlausibility, RampBandsOfAnyClassAreRefused) {
  const StairModelParams params;
  // A ramp cut into five bands, three of them labelled riser: their fits 83-87 degrees off
  // vertical, the treads' fits undefined.
  std::vector<StairStepEstimate> steps;
  for (int i = 0; i < 5; ++i) {
    StairStepEstimate s = step(0.1, 0.4, i < 2, i >= 2, NAN, 0.14);
    if (i >= 2) s.riser_tilt_deg = 83.0 + i;
    steps.push_back(s);
  }
  const StairEstimate ramp = stairOf(kUp, steps);
  EXPECT_EQ(findImplausibility(ramp, params), Implausibility::kNoUprightSurface);
  // One riser within max_riser_tilt_deg of vertical: a flight whose far surfaces fit badly.
  StairEstimate flight = ramp;
  flight.steps[2].riser_tilt_deg = params.max_riser_tilt_deg - 1.0;
  EXPECT_EQ(findImplausibility(flight, params), Implausibility::kNone);
  // A flight of eleven whose treads the masks call riser: three of its mixed surfaces fit a
  // plane, 85-88 degrees off vertical, the other eight none. Too few fits to tell a ramp.
  std::vector<StairStepEstimate> mixed;
  for (int i = 0; i < 11; ++i) {
    StairStepEstimate s = step(0.11, 0.35, false, true, NAN, 0.11);
    s.riser_tilt_deg = (i >= 5 && i < 8) ? 85.0 + i - 5 : NAN;
    mixed.push_back(s);
  }
  EXPECT_EQ(findImplausibility(stairOf(kUp, mixed), params), Implausibility::kNone);
}

// Two steps whose nosings span y_a and y_b (stair frame = target frame).
StairEstimate twoStepsAcross(double a_low, double a_high, double b_low, double b_high) {
  StairEstimate e = stairOf(
      kUp, {step(NAN, 0.30, true, false, 0.1, NAN), step(0.18, NAN, true, false, 0.1, NAN)});
  e.steps[0].nosing_start = Eigen::Vector3d(0.0, a_low, 0.0);
  e.steps[0].nosing_end = Eigen::Vector3d(0.0, a_high, 0.0);
  e.steps[1].nosing_start = Eigen::Vector3d(0.3, b_low, 0.18);
  e.steps[1].nosing_end = Eigen::Vector3d(0.3, b_high, 0.18);
  return e;
}

TEST(StairPlausibility, StepsSideBySideAreRefused) {
  const StairModelParams params;
  // A sofa's seat (1.6 m wide) and its arm (0.2 m) beside it, 0.18 m higher: the arm's extent
  // lies past the seat's end.
  EXPECT_EQ(findImplausibility(twoStepsAcross(-0.8, 0.8, 0.8, 1.0), params, false),
            Implausibility::kStepsSideBySide);
  // Overlapping by 40 % of the narrower (0.5 m): two boxes offset sideways.
  EXPECT_EQ(findImplausibility(twoStepsAcross(-0.5, 0.5, 0.3, 0.8), params, false),
            Implausibility::kStepsSideBySide);
  // A flight: the upper tread's mask covers 0.6 m of the lower's 1.0 m.
  EXPECT_EQ(findImplausibility(twoStepsAcross(-0.5, 0.5, -0.1, 0.5), params, false),
            Implausibility::kNone);
  // Overlapping by 60 % of the narrower: kept.
  EXPECT_EQ(findImplausibility(twoStepsAcross(-0.5, 0.5, 0.2, 0.7), params, false),
            Implausibility::kNone);
  // A side at the image border: the step may go on past it, nothing to tell.
  StairEstimate cut = twoStepsAcross(-0.8, 0.8, 0.8, 1.0);
  cut.steps[1].end_side_at_border = true;
  EXPECT_EQ(findImplausibility(cut, params, false), Implausibility::kNone);
}

TEST(StairPlausibility, NoStairIsNothingToRefuse) {
  EXPECT_EQ(findImplausibility(StairEstimate(), StairModelParams()), Implausibility::kNone);
  EXPECT_STREQ(implausibilityName(Implausibility::kNone), "plausible");
  EXPECT_STREQ(implausibilityName(Implausibility::kTiltedTread), "tread alone not level");
  EXPECT_STREQ(implausibilityName(Implausibility::kNoLevelTread), "no level tread");
}

TEST(StairPlausibility, FlightWithoutAMeasuredRiseIsRefused) {
  const StairModelParams params;
  // Seed 5, non-stair scene 88 (demo model): a sofa's back and a bed's headboard labelled riser
  // alone, 0.33 m apart; no floor under the first and no tread between them measured a rise.
  const StairEstimate risers = stairOf(
      kUp, {step(NAN, 0.33, false, true, NAN, 0.197), step(NAN, NAN, false, true, NAN, NAN)});
  EXPECT_EQ(findImplausibility(risers, params), Implausibility::kNoRiseMeasured);
  // One rise measured (the first riser's, from the floor) and the same two risers pass.
  const StairEstimate measured = stairOf(
      kUp, {step(0.17, 0.33, false, true, NAN, 0.17), step(NAN, NAN, false, true, NAN, NAN)});
  EXPECT_EQ(findImplausibility(measured, params), Implausibility::kNone);
}

TEST(StairPlausibility, RiseWithinTheDepthNoiseAtItsDistanceIsRefused) {
  const StairModelParams params;
  // Seed 7, non-stair scene 71 (demo model): the floor seen as a landing 6.3 cm above the floor
  // beyond it, 5.37 m away, where the depth's sigma is 0.003 x 5.37^2 = 8.7 cm.
  StairEstimate far = stairOf(
      kDown, {step(0.063, NAN, true, false, 0.4, NAN), step(NAN, 0.20, true, false, 0.0, NAN)});
  far.distance_to_first_step = 5.37;
  EXPECT_EQ(findImplausibility(far, params), Implausibility::kRiseWithinDepthNoise);
  // At 3 m the sigma is 2.7 cm: the same rise is measured.
  far.distance_to_first_step = 3.0;
  EXPECT_EQ(findImplausibility(far, params), Implausibility::kNone);
  // A step's distance is the first nosing's plus its own offset: at 4.3 m the first rise of
  // 6.3 cm clears the 5.5 cm sigma, a second of 6 cm 0.3 m further does not (6.3 cm there).
  far.steps[1].rise = 0.06;
  far.steps[1].nosing_x = -0.3;
  far.distance_to_first_step = 4.3;
  EXPECT_EQ(findImplausibility(far, params), Implausibility::kRiseWithinDepthNoise);
  far.steps[1].nosing_x = 0.0;
  EXPECT_EQ(findImplausibility(far, params), Implausibility::kNone);
}

}  // namespace
}  // namespace stairnet
