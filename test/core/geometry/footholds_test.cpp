#include "stairnet/geometry/footholds.hpp"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "geometry_test_stairs.hpp"
#include "stairnet/geometry/edge_uncertainty.hpp"
#include "stairnet/geometry/stair_model.hpp"

namespace stairnet {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// One hand-made step in a stair frame equal to the estimate's frame (x climbing, y left, z up):
// nosing from (0, -0.5, 0.17) to (0, 0.5, 0.17), run 0.28, every edge exact and seen.
StairEstimate oneStep(double run = 0.28) {
  StairEstimate estimate;
  estimate.detected = true;
  StairStepEstimate step;
  step.run = run;
  step.nosing_start = Eigen::Vector3d(0.0, -0.5, 0.17);
  step.nosing_end = Eigen::Vector3d(0.0, 0.5, 0.17);
  step.nosing_stddev = step.back_stddev = step.start_side_stddev = step.end_side_stddev = 0.0;
  estimate.steps.push_back(step);
  estimate.step_count = 1;
  return estimate;
}

Foothold footholdOf(const StairEstimate& estimate, const FootholdParams& params = {}) {
  std::vector<Foothold> footholds;
  computeFootholds(estimate, params, footholds);
  EXPECT_EQ(footholds.size(), estimate.steps.size());
  return footholds.at(0);
}

// The region as x0, x1 (along the climb) and y0, y1 (sideways), from its corners.
void expectRegion(const Foothold& f, double x0, double x1, double y0, double y1) {
  ASSERT_TRUE(f.has_region);
  const double tolerance = 1e-9;
  EXPECT_NEAR(f.region[0].x(), x0, tolerance);
  EXPECT_NEAR(f.region[0].y(), y0, tolerance);
  EXPECT_NEAR(f.region[1].x(), x1, tolerance);
  EXPECT_NEAR(f.region[1].y(), y0, tolerance);
  EXPECT_NEAR(f.region[2].x(), x1, tolerance);
  EXPECT_NEAR(f.region[2].y(), y1, tolerance);
  EXPECT_NEAR(f.region[3].x(), x0, tolerance);
  EXPECT_NEAR(f.region[3].y(), y1, tolerance);
  for (const Eigen::Vector3d& corner : f.region) EXPECT_NEAR(corner.z(), 0.17, tolerance);
  EXPECT_NEAR(f.depth, x1 - x0, tolerance);
  EXPECT_NEAR(f.width, y1 - y0, tolerance);
}

TEST(Footholds, MarginsShrinkTheTreadFromEachEdge) {
  const Foothold f = footholdOf(oneStep());
  EXPECT_EQ(f.status, FootholdStatus::kOk);
  EXPECT_TRUE(f.usable());
  ASSERT_TRUE(f.has_tread);
  EXPECT_TRUE(f.tread_polygon[0].isApprox(Eigen::Vector3d(0.0, -0.5, 0.17)));
  EXPECT_TRUE(f.tread_polygon[1].isApprox(Eigen::Vector3d(0.28, -0.5, 0.17)));
  EXPECT_TRUE(f.tread_polygon[2].isApprox(Eigen::Vector3d(0.28, 0.5, 0.17)));
  EXPECT_TRUE(f.tread_polygon[3].isApprox(Eigen::Vector3d(0.0, 0.5, 0.17)));
  // Front 0.04 from the nosing, back 0.03 from the next riser, 0.05 from each side.
  expectRegion(f, 0.04, 0.25, -0.45, 0.45);
  // The centre line crosses the region's middle, parallel to the nosing.
  EXPECT_TRUE(f.centre_start.isApprox(Eigen::Vector3d(0.145, -0.45, 0.17)));
  EXPECT_TRUE(f.centre_end.isApprox(Eigen::Vector3d(0.145, 0.45, 0.17)));
}

TEST(Footholds, EachMarginGrowsByKSigmaOfItsOwnEdge) {
  StairEstimate estimate = oneStep();
  StairStepEstimate& step = estimate.steps[0];
  // The estimator's own sigmas, which calibrate (edgeUncertainties) to 1 cm, 2 cm and 3 mm.
  step.nosing_stddev = 0.01 / kOwnNosingSigmaScale;
  step.back_stddev = 0.005;
  step.start_side_stddev = 0.02 / kOwnSideSigmaScale;
  step.end_side_stddev = 0.003 / kOwnSideSigmaScale;
  FootholdParams params;
  params.sigma_k = 2.0;
  expectRegion(footholdOf(estimate, params), 0.04 + 0.02, 0.28 - 0.03 - 0.01, -0.5 + 0.05 + 0.04,
               0.5 - 0.05 - 0.006);
  params.sigma_k = 3.0;
  expectRegion(footholdOf(estimate, params), 0.04 + 0.03, 0.28 - 0.03 - 0.015, -0.5 + 0.05 + 0.06,
               0.5 - 0.05 - 0.009);
  // An unknown uncertainty adds nothing to its margin.
  step.nosing_stddev = kNaN;
  expectRegion(footholdOf(estimate, params), 0.04, 0.28 - 0.03 - 0.015, -0.5 + 0.05 + 0.06,
               0.5 - 0.05 - 0.009);
}

TEST(Footholds, ATreadTooShallowIsFlaggedAndOneWithoutRoomIsEmpty) {
  // 0.11 m deep: 0.11 - 0.04 - 0.03 = 0.04 m left, under the 0.05 m a foot needs.
  Foothold shallow = footholdOf(oneStep(0.11));
  EXPECT_EQ(shallow.status, FootholdStatus::kTooShallow);
  EXPECT_FALSE(shallow.usable());
  expectRegion(shallow, 0.04, 0.08, -0.45, 0.45);
  // Nothing left at all.
  const Foothold empty = footholdOf(oneStep(0.06));
  EXPECT_EQ(empty.status, FootholdStatus::kEmpty);
  EXPECT_TRUE(empty.has_tread);
  EXPECT_FALSE(empty.has_region);
  EXPECT_EQ(empty.depth, 0.0);
  // A smaller minimum depth accepts the shallow tread.
  FootholdParams params;
  params.min_depth = 0.03;
  EXPECT_EQ(footholdOf(oneStep(0.11), params).status, FootholdStatus::kOk);
}

TEST(Footholds, ARegionTooNarrowForAFootIsFlaggedTooShallow) {
  // A nosing 0.14 m long: 0.14 - 2 * 0.05 = 0.04 m wide, under the 0.05 m a foot needs.
  StairEstimate estimate = oneStep();
  estimate.steps[0].nosing_end.y() = -0.36;
  const Foothold narrow = footholdOf(estimate);
  EXPECT_EQ(narrow.status, FootholdStatus::kTooShallow);
  EXPECT_FALSE(narrow.usable());
  expectRegion(narrow, 0.04, 0.25, -0.45, -0.41);
  // 0.16 m long leaves 0.06 m: usable.
  estimate.steps[0].nosing_end.y() = -0.34;
  EXPECT_EQ(footholdOf(estimate).status, FootholdStatus::kOk);
}

TEST(Footholds, AHiddenBackEdgeEndsTheRegionAtTheVisiblePartAndFlagsIt) {
  // No next riser: the run is unknown and the tread was seen 0.15 m deep, up to the image
  // border.
  StairEstimate estimate = oneStep(kNaN);
  StairStepEstimate& step = estimate.steps[0];
  step.visible_depth = 0.15;
  step.back_at_border = true;
  step.back_stddev = 0.01;
  const Foothold hidden = footholdOf(estimate);
  EXPECT_EQ(hidden.status, FootholdStatus::kBackEdgeHidden);
  EXPECT_FALSE(hidden.usable());
  EXPECT_NEAR(hidden.tread_polygon[1].x(), 0.15, 1e-12);
  expectRegion(hidden, 0.04, 0.15, -0.45, 0.45);
  // The tread's own end seen (a landing's far edge): an edge like any other, not flagged.
  step.back_at_border = false;
  const Foothold seen = footholdOf(estimate);
  EXPECT_EQ(seen.status, FootholdStatus::kOk);
  expectRegion(seen, 0.04, 0.15 - 0.03 - 0.02, -0.45, 0.45);
  // Neither a run nor a visible depth: no tread to stand on.
  step.visible_depth = kNaN;
  const Foothold unknown = footholdOf(estimate);
  EXPECT_EQ(unknown.status, FootholdStatus::kNoTread);
  EXPECT_FALSE(unknown.has_tread);
  EXPECT_FALSE(unknown.has_region);
}

TEST(Footholds, TheImageBorderIsNoEdge) {
  // The border cuts the tread at nosing_start's end: the region stops at the visible part, the
  // side margin and the visible end's sigma inside it (the true side may lie just beyond the
  // view), and nothing is flagged.
  StairEstimate estimate = oneStep();
  estimate.steps[0].start_side_stddev = 0.05 / kOwnSideSigmaScale;  // calibrates to 5 cm
  estimate.steps[0].end_side_stddev = 0.01 / kOwnSideSigmaScale;
  expectRegion(footholdOf(estimate), 0.04, 0.25, -0.5 + 0.05 + 0.1, 0.5 - 0.05 - 0.02);
  // Where the view ends the estimator's own sigma is kept (nothing calibrates it there).
  estimate.steps[0].start_side_at_border = true;
  estimate.steps[0].start_side_stddev = 0.05;
  estimate.steps[0].nosing_start.y() = -0.4;  // where the view ends
  const Foothold f = footholdOf(estimate);
  EXPECT_EQ(f.status, FootholdStatus::kOk);
  EXPECT_NEAR(f.tread_polygon[0].y(), -0.4, 1e-12);
  expectRegion(f, 0.04, 0.25, -0.4 + 0.05 + 0.1, 0.5 - 0.05 - 0.02);
  estimate.steps[0].end_side_at_border = true;
  estimate.steps[0].end_side_stddev = 0.01;
  expectRegion(footholdOf(estimate), 0.04, 0.25, -0.4 + 0.05 + 0.1, 0.5 - 0.05 - 0.02);
}

TEST(Footholds, FollowTheEstimateIntoAnotherFrame) {
  // A yawed, shifted frame: the footholds of the transformed estimate are the transformed
  // footholds.
  Eigen::Isometry3d new_from_old = Eigen::Isometry3d::Identity();
  new_from_old.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  new_from_old.translation() = Eigen::Vector3d(1.0, -2.0, 0.3);
  StairEstimate estimate = oneStep();
  estimate.steps[0].nosing_stddev = 0.01;
  const Foothold before = footholdOf(estimate);
  const Foothold after = footholdOf(transformEstimate(estimate, new_from_old));
  ASSERT_TRUE(after.has_region);
  for (int c = 0; c < 4; ++c) {
    EXPECT_TRUE(after.region[c].isApprox(new_from_old * before.region[c], 1e-9));
    EXPECT_TRUE(after.tread_polygon[c].isApprox(new_from_old * before.tread_polygon[c], 1e-9));
  }
  EXPECT_TRUE(after.centre_start.isApprox(new_from_old * before.centre_start, 1e-9));
}

TEST(Footholds, MarginsTooLargeForEveryStepLeaveNoRegion) {
  StairEstimate estimate = oneStep();
  estimate.steps.push_back(estimate.steps[0]);
  estimate.steps[1].index = 1;
  estimate.steps[1].nosing_start += Eigen::Vector3d(0.28, 0.0, 0.17);
  estimate.steps[1].nosing_end += Eigen::Vector3d(0.28, 0.0, 0.17);
  std::vector<Foothold> footholds;
  computeFootholds(estimate, FootholdParams(), footholds);
  EXPECT_FALSE(marginsLeaveNoRegion(footholds));
  FootholdParams wide;
  wide.front_margin = 0.2;
  wide.back_margin = 0.1;
  computeFootholds(estimate, wide, footholds);
  ASSERT_EQ(footholds.size(), 2u);
  EXPECT_EQ(footholds[0].status, FootholdStatus::kEmpty);
  EXPECT_EQ(footholds[1].status, FootholdStatus::kEmpty);
  EXPECT_EQ(footholds[1].step_index, 1);
  EXPECT_TRUE(marginsLeaveNoRegion(footholds));
  // No stair at all is no margin problem.
  computeFootholds(StairEstimate(), wide, footholds);
  EXPECT_TRUE(footholds.empty());
  EXPECT_FALSE(marginsLeaveNoRegion(footholds));
}

TEST(Footholds, NegativeOrNaNParametersAreNamed) {
  EXPECT_EQ(invalidFootholdParam(FootholdParams()), nullptr);
  FootholdParams params;
  params.back_margin = -0.01;
  double value = 0.0;
  EXPECT_STREQ(invalidFootholdParam(params, &value), "back_margin");
  EXPECT_EQ(value, -0.01);
  params = FootholdParams();
  params.sigma_k = kNaN;
  EXPECT_STREQ(invalidFootholdParam(params), "sigma_k");
  params = FootholdParams();
  params.side_margin = std::numeric_limits<double>::infinity();
  EXPECT_STREQ(invalidFootholdParam(params), "side_margin");
  params = FootholdParams();
  params.min_depth = -1.0;
  EXPECT_STREQ(invalidFootholdParam(params), "min_depth");
  params = FootholdParams();
  params.front_margin = 0.0;  // zero is allowed: no margin
  EXPECT_EQ(invalidFootholdParam(params), nullptr);
}

// The estimator's outline flags on a rendered stair: a 1 m flight seen whole has its sides,
// a 4 m one is cut by the image border at both ends; the footholds lie on the true treads.
struct RenderedFootholds {
  test::TestStair stair;
  StairEstimate estimate;
  std::vector<Foothold> footholds;
};

RenderedFootholds footholdsOfRenderedStair(double width) {
  RenderedFootholds r;
  r.stair.width = width;
  const PinholeIntrinsics k = test::testIntrinsics();
  const Eigen::Isometry3d stair_from_camera = test::cameraLookingAt(
      Eigen::Vector3d(-1.5, 0.0, 1.0 - r.stair.rise), Eigen::Vector3d(0.6, 0.0, 0.0));
  test::RenderedStair rendered;
  test::renderTestStair(r.stair, stair_from_camera, k, rendered);
  SurfaceClouds clouds;
  test::buildTestClouds(rendered, k, 1, clouds);
  StairObservation observation;
  observation.clouds = &clouds;
  observation.intrinsics = k;
  observation.target_from_camera = stair_from_camera;
  StairModelEstimator estimator;
  estimator.estimate(observation, r.estimate);
  computeFootholds(r.estimate, FootholdParams(), r.footholds);
  return r;
}

// Every corner of the region on step `step`'s true tread, at least the margins inside it.
void expectOnTrueTread(const RenderedFootholds& r, const Foothold& f, int true_step) {
  const FootholdParams margins;
  const double front = r.stair.nosingX(true_step) + margins.front_margin;
  const double back = true_step < r.stair.steps
                          ? r.stair.nosingX(true_step + 1) - margins.back_margin
                          : r.stair.nosingX(true_step) + r.stair.landing_depth;
  for (const Eigen::Vector3d& corner : f.region) {
    EXPECT_GE(corner.x(), front - 1e-3);
    EXPECT_LE(corner.x(), back + 1e-3);
    EXPECT_LE(std::abs(corner.y()), 0.5 * r.stair.width - margins.side_margin + 1e-3);
    EXPECT_NEAR(corner.z(), r.stair.treadHeight(true_step), 0.005);
  }
}

TEST(Footholds, TheEstimatorMarksSidesSeenAndSidesCutByTheBorder) {
  const RenderedFootholds whole = footholdsOfRenderedStair(1.0);
  ASSERT_TRUE(whole.estimate.detected);
  ASSERT_EQ(whole.estimate.step_count, whole.stair.steps);
  int usable = 0;
  for (std::size_t i = 0; i < whole.estimate.steps.size(); ++i) {
    const StairStepEstimate& step = whole.estimate.steps[i];
    EXPECT_FALSE(step.start_side_at_border) << "step " << i;
    EXPECT_FALSE(step.end_side_at_border) << "step " << i;
    EXPECT_GT(step.nosing_stddev, 0.0);
    const Foothold& f = whole.footholds[i];
    if (!f.has_region) continue;
    expectOnTrueTread(whole, f, static_cast<int>(i) + 1);
    usable += f.usable();
  }
  // The steps below the top have their next riser: usable regions. The top (the landing) is
  // seen up to the image border or its own far edge.
  EXPECT_GE(usable, whole.stair.steps - 1);
  for (std::size_t i = 0; i + 1 < whole.estimate.steps.size(); ++i) {
    EXPECT_FALSE(whole.estimate.steps[i].back_at_border) << "step " << i;
    EXPECT_NEAR(whole.footholds[i].width, 1.0 - 2 * FootholdParams().side_margin, 0.03);
  }

  const RenderedFootholds cut = footholdsOfRenderedStair(4.0);
  ASSERT_TRUE(cut.estimate.detected);
  ASSERT_GE(cut.estimate.step_count, 2);
  const StairStepEstimate& first = cut.estimate.steps[0];
  EXPECT_TRUE(first.start_side_at_border);
  EXPECT_TRUE(first.end_side_at_border);
  // The region spans the visible nosing less the side margins, each widened by k sigma of
  // where the view ends.
  const Foothold& f = cut.footholds[0];
  ASSERT_TRUE(f.has_region);
  const FootholdParams params;
  EXPECT_NEAR(f.width,
              (first.nosing_end - first.nosing_start).norm() - 2 * params.side_margin -
                  params.sigma_k * (first.start_side_stddev + first.end_side_stddev),
              1e-9);
  expectOnTrueTread(cut, f, 1);
}

}  // namespace
}  // namespace stairnet
