#include "stairnet/geometry/flight_extension.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "stairnet/depth_pixel.hpp"
#include "stairnet/geometry/depth_tolerance.hpp"

namespace stairnet {
namespace {

// About this many depth pixels are tested per predicted step (a coarser grid beyond).
constexpr double kMaxSamples = 8000.0;
// Evidence is taken from the middle of a predicted surface only: this share of its extent is
// left out at each end (the neighbours' edges, the nosing's rounding, the mask's blur).
constexpr double kEndMargin = 0.03;
constexpr double kLateralMargin = 0.01;
constexpr double kMinWidth = 0.1;
// The floor and landing tests of a tread seen without its riser: the band this many runs deep
// in front of its nosing, or behind its back edge (from this far off the edge, metres), lies on
// its plane in this share of the band's pixels (at least this many).
constexpr double kBand = 0.5;
constexpr double kBandGap = 0.03;
constexpr double kBandContinuesShare = 0.5;
constexpr double kMinBandPixels = 100.0;
// The nosing must be in the image: samples along it, projected.
constexpr int kNosingSamples = 9;
// The prediction is refined from the depth over this many runs in front of the predicted
// nosing; the tread's front edge is this quantile of its on-plane points along the stair, or
// the edge the passing rays place (frontEdge) where that lies behind it.
constexpr double kSearchRuns = 0.3;
constexpr double kFrontQuantile = 0.03;
// At most this share of a tread's on-plane points lies in front of its edge (strays): where more
// do, the plane goes on there (a floor, with holes), and the quantile stands.
constexpr double kMaxStrayShare = 0.15;
// A riser's plane lies this far (metres) behind its nosing at most (the overhang).
constexpr double kMaxRiserOffset = 0.08;
constexpr double kMinStddev = 0.002;
// A surface's evidence may lie on its edges' neighbours in at most this share.
constexpr double kMaxAmbiguousShare = 0.5;
constexpr double kEdgeBand = 0.15;
// A new step's measured rise and run lie within this share of the flight's (at least
// kMinUniformSlack, metres).
constexpr double kUniformShare = 0.5;
constexpr double kMinUniformSlack = 0.03;

// Rank trunc(q (n - 1)), the lower middle for an even count; robust_statistics' quantile() takes
// rank floor(q n), which moves the extension's results (one frame of make eval's 144).
double quantileOf(std::vector<float>& values, double quantile) {
  const auto at = values.begin() + static_cast<std::ptrdiff_t>(quantile * (values.size() - 1));
  std::nth_element(values.begin(), at, values.end());
  return *at;
}

double medianOf(std::vector<float>& values) { return quantileOf(values, 0.5); }

// Where a tread's front edge lies along x: in front of a nosing the rays pass the plane (they
// meet the step below), behind it they end on it. The edge that the fewest rays contradict (on
// the plane in front of it, passing it behind it), at an on-plane ray's x; the front-most of
// equals. A few stray points within the tolerance in front of the nosing (mixed depth at the
// edge, at a grazing view) are outvoted by the rays that pass there. Sorts both lists.
double frontEdge(std::vector<float>& on_plane, std::vector<float>& passing) {
  std::sort(on_plane.begin(), on_plane.end());
  std::sort(passing.begin(), passing.end());
  std::size_t best = 0, best_errors = std::numeric_limits<std::size_t>::max();
  auto pass = passing.begin();
  for (std::size_t i = 0; i < on_plane.size(); ++i) {
    while (pass != passing.end() && *pass <= on_plane[i]) ++pass;
    if (i > kMaxStrayShare * on_plane.size()) break;
    const std::size_t errors = i + static_cast<std::size_t>(passing.end() - pass);
    if (errors < best_errors) {
      best_errors = errors;
      best = i;
    }
  }
  return on_plane.empty() ? kNotEstimated : on_plane[best];
}

// Standard error of the median from the median absolute deviation.
double medianStddev(std::vector<float>& values, double median) {
  if (values.size() < 2) return kNotEstimated;
  for (float& v : values) v = std::abs(v - static_cast<float>(median));
  const double sigma = 1.4826 * medianOf(values);
  return std::max(kMinStddev, 1.2533 * sigma / std::sqrt(static_cast<double>(values.size())));
}

// x of a riser plane (stair frame) at (y, z).
double riserX(const Plane& riser, double y, double z) {
  if (std::abs(riser.normal.x()) < 1e-6) return kNotEstimated;
  return -(riser.normal.y() * y + riser.normal.z() * z + riser.offset) / riser.normal.x();
}

bool uniform(double step, double typical) {
  return std::abs(step - typical) <= std::max(kUniformShare * typical, kMinUniformSlack);
}

bool projects(const PinholeIntrinsics& k, const Eigen::Vector3d& camera_point) {
  if (!(camera_point.z() > 0.0)) return false;
  const double u = k.fx * camera_point.x() / camera_point.z() + k.cx;
  const double v = k.fy * camera_point.y() / camera_point.z() + k.cy;
  return u >= 0.0 && v >= 0.0 && u < k.width && v < k.height;
}

}  // namespace

FlightExtender::FlightExtender(FlightExtensionParams params) : params_(params) {
  patches_.setMinSeparationTolerances(params_.min_separation_tolerances);
}

void FlightExtender::setParams(const FlightExtensionParams& params) {
  params_ = params;
  patches_.setMinSeparationTolerances(params_.min_separation_tolerances);
}

DepthPatchSupport::Support FlightExtender::bandSupport(double height, double x_min, double x_max,
                                                       const Flight& flight) const {
  return patches_.treadSupport(height, x_min, x_max, flight.y_min, flight.y_max, flight.rise,
                               Edges(), nullptr, nullptr);
}

bool FlightExtender::nosingInView(const FlightExtensionInput& input, const Flight& flight,
                                  double nosing_x, double height) const {
  for (int s = 0; s < kNosingSamples; ++s) {
    const double y = flight.y_low + s / (kNosingSamples - 1.0) * (flight.y_high - flight.y_low);
    if (projects(input.intrinsics,
                 flight.camera_from_stair * Eigen::Vector3d(nosing_x, y, height))) {
      return true;
    }
  }
  return false;
}

// The prediction carries the flight's errors (a rise off by 1 cm is 5 cm after five steps):
// first move it to what the depth shows. The tread's height is its points' median and its
// nosing where they begin (rays in front of a nosing pass the plane and meet the step below);
// the riser's position is its points' median. False without enough points for either: no step.
bool FlightExtender::refinePrediction(const Flight& flight, double min_points, double& nosing_x,
                                      double& height) {
  const double rise = flight.rise, run = flight.run;
  tread_heights_.clear();
  tread_fronts_.clear();
  tread_passes_.clear();
  const Support wide_tread = patches_.treadSupport(
      height, nosing_x - kSearchRuns * run, nosing_x + (1.0 - kEndMargin) * run, flight.y_min,
      flight.y_max, rise, Edges(), &tread_heights_, &tread_fronts_, &tread_passes_);
  if (wide_tread.on_plane >= min_points) {
    height = medianOf(tread_heights_);
    nosing_x = quantileOf(tread_fronts_, kFrontQuantile);
    nosing_x = std::max(nosing_x, frontEdge(tread_fronts_, tread_passes_));
  }
  riser_positions_.clear();
  const Support near_riser =
      patches_.riserSupport(nosing_x + flight.riser_offset, height - (1.0 - kEndMargin) * rise,
                            height - kEndMargin * rise, flight.y_min, flight.y_max, run,
                            Edges{height - rise, height}, &riser_positions_);
  if (near_riser.on_plane >= min_points) {
    nosing_x = medianOf(riser_positions_) - flight.riser_offset;
  }
  // The final patches lie within these: without enough points here there is no step.
  return wide_tread.on_plane >= min_points || near_riser.on_plane >= min_points;
}

// The final patches' support, their on-plane points into tread_heights_ / riser_positions_.
void FlightExtender::measureCandidate(const Flight& flight, double min_points,
                                      Candidate& candidate) {
  const double rise = flight.rise, run = flight.run;
  const double nosing_x = candidate.nosing_x, height = candidate.height;
  const Eigen::Vector3f& camera = patches_.camera();
  tread_heights_.clear();
  riser_positions_.clear();
  // The surfaces meeting the tread at its edges are its own riser and the next one up, the
  // riser's the tread below and its own: alternatives only where they face the camera
  // (risers downstairs, treads up).
  const auto facing = [](bool seen, double value) { return seen ? value : kNotEstimated; };
  const double riser_x = nosing_x + flight.riser_offset;
  // Points within a sixth of the run (rise) of those planes, or their depth noise, could be
  // either surface's.
  const double band_x = kEdgeBand * run, band_z = kEdgeBand * rise;
  const Edges riser_planes{facing(camera.x() < riser_x, riser_x),
                           facing(camera.x() < riser_x + run, riser_x + run), band_x};
  const Edges tread_planes{facing(camera.z() > height - rise, height - rise),
                           facing(camera.z() > height, height), band_z};
  candidate.tread_support = patches_.treadSupport(
      height, nosing_x + kEndMargin * run, nosing_x + (1.0 - kEndMargin) * run, flight.y_min,
      flight.y_max, rise, riser_planes, &tread_heights_, nullptr);
  candidate.riser_support = patches_.riserSupport(
      nosing_x + flight.riser_offset, height - (1.0 - kEndMargin) * rise,
      height - kEndMargin * rise, flight.y_min, flight.y_max, run, tread_planes, &riser_positions_);
  // Enough pixels reach the surface, most of those end on it, and most of those could not
  // lie on the surfaces meeting it at its edges instead (a "riser" below the floor is only
  // the floor's points at the corner).
  const double min_share = params_.min_on_plane_share;
  const auto supported = [&](const Support& s) {
    return s.on_plane >= min_points && s.on_plane >= min_share * s.candidates &&
           s.ambiguous <= kMaxAmbiguousShare * s.on_plane;
  };
  candidate.tread = supported(candidate.tread_support);
  candidate.riser = supported(candidate.riser_support);
  if (candidate.tread) {
    candidate.height = medianOf(tread_heights_);
    candidate.height_stddev = medianStddev(tread_heights_, candidate.height);
  }
  if (candidate.riser) {
    const double position = medianOf(riser_positions_);
    candidate.nosing_stddev = medianStddev(riser_positions_, position);
    candidate.nosing_x = position - flight.riser_offset;
  }
}

// A tread seen without its riser is a step only where the depth shows its nosing: in front of
// it the rays pass the plane and meet the step below (the floor goes on, and where that band is
// out of view nothing shows a nosing); and a landing goes on behind its back edge, where a real
// tread ends at the next riser up.
bool FlightExtender::treadShowsNosing(const Flight& flight, const Candidate& candidate) const {
  const double run = flight.run;
  const Support front = bandSupport(candidate.height, candidate.nosing_x - kBand * run,
                                    candidate.nosing_x - kBandGap, flight);
  const Support behind = bandSupport(candidate.height, candidate.nosing_x + run + kBandGap,
                                     candidate.nosing_x + (1.0 + kBand) * run, flight);
  const double weight = patches_.pointWeight();
  const auto seen = [&](const Support& band) { return band.candidates * weight >= kMinBandPixels; };
  const auto continues = [&](const Support& band) {
    return band.on_plane >= kBandContinuesShare * band.candidates;
  };
  return seen(front) && !continues(front) && !(seen(behind) && continues(behind));
}

// The new step: its outline (the nosing as measured, or predicted to a band; the sides as the
// joined step's; the back unknown until a step above joins) and the planes it was seen on.
StairStepEstimate FlightExtender::stepOf(const Flight& flight, const Candidate& candidate,
                                         const StairStepEstimate& joined,
                                         StairEstimate& estimate) const {
  const double weight = patches_.pointWeight();
  StairStepEstimate step;
  step.height = candidate.height;
  step.nosing_x = candidate.nosing_x;
  const Eigen::Vector3d up = estimate.up();
  const Eigen::Vector3d downstairs = -estimate.climbDirection();
  step.nosing_start =
      estimate.stair_pose * Eigen::Vector3d(step.nosing_x, flight.y_low, step.height);
  step.nosing_end =
      estimate.stair_pose * Eigen::Vector3d(step.nosing_x, flight.y_high, step.height);
  step.nosing_stddev =
      std::hypot(finiteOr(candidate.nosing_stddev, kEdgeBand * flight.run), kMinStddev);
  step.start_side_stddev = joined.start_side_stddev;
  step.end_side_stddev = joined.end_side_stddev;
  step.start_side_at_border = joined.start_side_at_border;
  step.end_side_at_border = joined.end_side_at_border;
  step.back_at_border = true;
  if (candidate.tread) {
    step.has_tread = true;
    step.tread_plane = Plane{up, -up.dot(step.nosing_start)};
    step.tread_point_count = static_cast<int>(candidate.tread_support.on_plane * weight);
    estimate.tread_point_count += step.tread_point_count;
  }
  if (candidate.riser) {
    step.has_riser = true;
    const Eigen::Vector3d on_riser =
        estimate.stair_pose *
        Eigen::Vector3d(step.nosing_x + flight.riser_offset, flight.y_low, step.height);
    step.riser_plane = Plane{downstairs, -downstairs.dot(on_riser)};
    step.riser_point_count = static_cast<int>(candidate.riser_support.on_plane * weight);
    estimate.riser_point_count += step.riser_point_count;
  }
  return step;
}

int FlightExtender::extendEnd(const FlightExtensionInput& input, const Flight& flight, double climb,
                              bool at_back, StairEstimate& estimate) {
  const double rise = flight.rise, run = flight.run;
  int added = 0;
  bool joined_height_measured = true, joined_nosing_measured = true;
  while (added < params_.max_added_steps) {
    StairStepEstimate& joined = at_back ? estimate.steps.back() : estimate.steps.front();
    Candidate candidate;
    candidate.nosing_x = joined.nosing_x + climb * run;
    candidate.height = joined.height + climb * rise;
    if (!nosingInView(input, flight, candidate.nosing_x, candidate.height)) break;
    DepthPatchSupport::StepBox box;
    box.nosing_x = candidate.nosing_x;
    box.height = candidate.height;
    box.rise = rise;
    box.run = run;
    box.riser_offset = flight.riser_offset;
    // The refinement may move the nosing by up to kSearchRuns; the floor and landing bands lie
    // beyond that.
    box.reach = (kBand + kSearchRuns) * run;
    box.y_low = flight.y_low;
    box.y_high = flight.y_high;
    patches_.sampleRays(input.intrinsics, *input.depth, flight.camera_from_stair, box, kMaxSamples);
    const double min_points = params_.min_surface_pixels / patches_.pointWeight();
    if (!refinePrediction(flight, min_points, candidate.nosing_x, candidate.height)) break;
    measureCandidate(flight, min_points, candidate);
    if (!candidate.tread && !candidate.riser) break;
    if (candidate.tread && !candidate.riser && !treadShowsNosing(flight, candidate)) break;
    // A riser or tread measured far from the flight's run or rise off the joined step is not
    // the next step (the joined step's own riser seen again, a wall's edge): the flight ends.
    if ((candidate.riser && !uniform(std::abs(candidate.nosing_x - joined.nosing_x), run)) ||
        (candidate.tread && !uniform(std::abs(candidate.height - joined.height), rise))) {
      break;
    }
    StairStepEstimate step = stepOf(flight, candidate, joined, estimate);

    // The rise and run between the new step and the one it joins, where both were measured (a
    // rise belongs to the upper step of the pair, a run to the lower, as in the estimator).
    StairStepEstimate& upper = climb > 0 ? step : joined;
    StairStepEstimate& lower = climb > 0 ? joined : step;
    if (candidate.tread && joined_height_measured && !std::isfinite(upper.rise)) {
      upper.rise = upper.height - lower.height;
      upper.rise_stddev = std::hypot(candidate.height_stddev, kMinStddev);
    }
    if (candidate.riser && joined_nosing_measured && !std::isfinite(lower.run)) {
      lower.run = upper.nosing_x - lower.nosing_x;
      lower.run_stddev = std::hypot(candidate.nosing_stddev, kMinStddev);
      lower.back_stddev = std::hypot(lower.nosing_stddev, lower.run_stddev);
      lower.back_at_border = false;
    }
    if (at_back) {
      estimate.steps.push_back(step);
    } else {
      estimate.steps.insert(estimate.steps.begin(), step);
    }
    joined_height_measured = candidate.tread;
    joined_nosing_measured = candidate.riser;
    ++added;
  }
  return added;
}

int FlightExtender::extend(const FlightExtensionInput& input, StairEstimate& estimate) {
  if (!estimate.detected || estimate.steps.size() < 2 ||
      estimate.direction == StairDirection::kUnknown || !std::isfinite(estimate.mean_rise) ||
      !std::isfinite(estimate.mean_run) || estimate.mean_rise <= 0.0 || estimate.mean_run <= 0.0 ||
      !input.intrinsics.valid() || input.depth == nullptr || input.depth->empty()) {
    return 0;
  }
  Flight flight;
  flight.rise = estimate.mean_rise;
  flight.run = estimate.mean_run;
  const Eigen::Isometry3d stair_from_target = estimate.stair_pose.inverse();
  flight.camera_from_stair = input.target_from_camera.inverse() * estimate.stair_pose;
  patches_.setCamera((stair_from_target * input.target_from_camera.translation()).cast<float>());

  // Where the risers stand behind their nosings (the overhang), from the flight's own.
  std::vector<float> offsets;
  for (const StairStepEstimate& step : estimate.steps) {
    if (!step.has_riser || !std::isfinite(step.rise)) continue;
    const double y = (stair_from_target * step.nosingCentre()).y();
    const double x =
        riserX(step.riser_plane.transformed(stair_from_target), y, step.height - 0.5 * step.rise);
    if (std::isfinite(x)) offsets.push_back(static_cast<float>(x - step.nosing_x));
  }
  flight.riser_offset = offsets.empty() ? 0.0 : std::clamp(medianOf(offsets), 0.0, kMaxRiserOffset);

  // Sideways the flight spans its steps' nosings (one step's mask may stop short of the stair's
  // side).
  flight.y_low = std::numeric_limits<double>::infinity();
  flight.y_high = -std::numeric_limits<double>::infinity();
  for (const StairStepEstimate& step : estimate.steps) {
    for (const Eigen::Vector3d& end : {step.nosing_start, step.nosing_end}) {
      const double y = (stair_from_target * end).y();
      if (!std::isfinite(y)) continue;
      flight.y_low = std::min(flight.y_low, y);
      flight.y_high = std::max(flight.y_high, y);
    }
  }
  if (!(flight.y_high - flight.y_low >= kMinWidth)) return 0;
  flight.y_min = flight.y_low + kLateralMargin;
  flight.y_max = flight.y_high - kLateralMargin;

  // The far end first (up an ascending flight, down a descending one), then the near end.
  const double far_climb = estimate.direction == StairDirection::kAscending ? 1.0 : -1.0;
  const int added_back = extendEnd(input, flight, far_climb, true, estimate);
  const int added_front = extendEnd(input, flight, -far_climb, false, estimate);
  if (added_front > 0) {
    // The stair frame's origin moves to the new first nosing's centre.
    const StairStepEstimate first = estimate.steps.front();
    const Eigen::Vector3d origin(first.nosing_x, 0.5 * (flight.y_low + flight.y_high),
                                 first.height);
    for (StairStepEstimate& step : estimate.steps) {
      step.height -= first.height;
      step.nosing_x -= first.nosing_x;
    }
    estimate.stair_pose.translation() = estimate.stair_pose * origin;
    estimate.distance_to_first_step =
        std::abs(estimate.climbDirection().dot(estimate.stair_pose.translation()));
  }
  for (std::size_t i = 0; i < estimate.steps.size(); ++i) {
    estimate.steps[i].index = static_cast<int>(i);
  }
  estimate.step_count = static_cast<int>(estimate.steps.size());
  return added_back + added_front;
}

}  // namespace stairnet
