#include "stairnet/geometry/stair_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace stairnet {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegree = kPi / 180.0;

double square(double v) { return v * v; }

// The estimate's lowest step (lattice step 0 of a track it starts). Needs a step.
const StairStepEstimate& lowestStep(const StairEstimate& estimate) {
  return *std::min_element(
      estimate.steps.begin(), estimate.steps.end(),
      [](const StairStepEstimate& a, const StairStepEstimate& b) { return a.height < b.height; });
}

// Whether the sideways extent of the nosings of steps [first, last) (their endpoints where
// known, else their centres), measured from `origin` along `lateral`, overlaps [-reach, reach]:
// a view close to a wide stair sees only part of its nosings, whose centres then lie off the
// stair's centre.
bool overlapsSideways(const StairStepEstimate* first, const StairStepEstimate* last,
                      const Eigen::Vector2d& origin, const Eigen::Vector2d& lateral, double reach) {
  double low = std::numeric_limits<double>::infinity();
  double high = -low;
  for (const StairStepEstimate* step = first; step != last; ++step) {
    for (const Eigen::Vector3d& end :
         {step->nosing_start, step->nosing_end, step->nosingCentre()}) {
      if (!end.allFinite()) continue;
      const double offset = (end.head<2>() - origin).dot(lateral);
      low = std::min(low, offset);
      high = std::max(high, offset);
    }
  }
  return low <= high && high >= -reach && low <= reach;
}

}  // namespace

StairTracker::StairTracker(StairTrackerParams params) : params_(params) {}

LatticeFit StairTracker::fitLattice(const Track& track, const StairEstimate& detection) const {
  LatticeFit fit;
  const double yaw = climbYaw(detection);
  if (std::abs(wrapAngle(yaw - track.yaw.mean)) > params_.max_yaw_difference_deg * kDegree) {
    return fit;
  }
  const Eigen::Vector2d climb(std::cos(track.yaw.mean), std::sin(track.yaw.mean));
  const Eigen::Vector2d lateral(-climb.y(), climb.x());
  const double run = track.run.mean;
  const double rise = track.rise.mean;
  std::vector<double> run_residuals, rise_residuals;
  for (const StairStepEstimate& step : detection.steps) {
    const Eigen::Vector3d centre = step.nosingCentre();
    const Eigen::Vector2d offset = centre.head<2>() - track.xy.mean;
    const double along = offset.dot(climb);
    const double height = centre.z() - track.z.mean;
    // One index from both coordinates: a neighbour stair at another height does not fit.
    const int k = static_cast<int>(std::lround(0.5 * (along / run + height / rise)));
    if (std::find(fit.lattice.begin(), fit.lattice.end(), k) != fit.lattice.end()) return fit;
    fit.lattice.push_back(k);
    run_residuals.push_back(std::abs(along - k * run) / run);
    rise_residuals.push_back(std::abs(height - k * rise) / rise);
  }
  if (fit.lattice.empty()) return fit;
  // Medians: one badly placed step does not break the association (it is gated when fused).
  const auto median = [](std::vector<double>& v) {
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
    return v[v.size() / 2];
  };
  fit.run_residual = median(run_residuals);
  fit.rise_residual = median(rise_residuals);
  const double half_width = 0.5 * finiteOr(track.width.mean, 1.0);
  fit.valid =
      fit.run_residual <= params_.max_lattice_run_fraction &&
      fit.rise_residual <= params_.max_lattice_rise_fraction &&
      overlapsSideways(detection.steps.data(), detection.steps.data() + detection.steps.size(),
                       track.xy.mean, lateral, half_width + params_.lateral_margin);
  return fit;
}

const StairTracker::Track* StairTracker::trackUnder(const StairEstimate& detection) const {
  const StairStepEstimate& lowest_step = lowestStep(detection);
  const Eigen::Vector2d lowest = lowest_step.nosingCentre().head<2>();
  const double detection_yaw = climbYaw(detection);
  const Track* found = nullptr;
  for (const Track& track : tracks_) {
    if (track.hits < params_.min_hits || track.steps.empty()) continue;
    if (std::abs(wrapAngle(detection_yaw - track.yaw.mean)) >
        params_.max_yaw_difference_deg * kDegree) {
      continue;
    }
    const Eigen::Vector2d climb(std::cos(track.yaw.mean), std::sin(track.yaw.mean));
    const Eigen::Vector2d lateral(-climb.y(), climb.x());
    const Eigen::Vector2d offset = lowest - track.xy.mean;
    const double run = track.run.mean;
    const double along_low = (track.steps.begin()->first - 1) * run;
    const double along_high = (track.steps.rbegin()->first + 1) * run;
    const double along = offset.dot(climb);
    const double half_width = 0.5 * finiteOr(track.width.mean, 1.0);
    if (along >= along_low && along <= along_high &&
        overlapsSideways(&lowest_step, &lowest_step + 1, track.xy.mean, lateral,
                         half_width + params_.lateral_margin) &&
        (found == nullptr || track.hits > found->hits)) {
      found = &track;
    }
  }
  return found;
}

std::uint32_t StairTracker::inheritId(std::size_t index) {
  Track& track = tracks_[index];
  if (track.supersedes == 0 || track.hits < params_.min_hits) return track.id;
  const auto old = std::find_if(tracks_.begin(), tracks_.end(),
                                [&](const Track& other) { return other.id == track.supersedes; });
  if (old != tracks_.end() && old->last_update >= track.created) return track.id;  // both seen
  const std::uint32_t id = track.supersedes;
  track.id = id;
  track.supersedes = 0;
  // The old track's detections are evidence for this stair too: the id's track keeps its
  // standing against younger duplicates.
  if (old != tracks_.end()) {
    track.hits += old->hits;
    tracks_.erase(old);  // invalidates `track`
  }
  return id;
}

bool StairTracker::start(const StairEstimate& detection, double time) {
  Track track;
  const Track* under = trackUnder(detection);
  // On a known stair, a detection whose rise disagrees with it is a bad detection (close to a
  // stair the masks halve the rise), not the stair measured better: no track of its own.
  if (under != nullptr && std::abs(detection.mean_rise - under->rise.mean) >
                              params_.max_lattice_rise_fraction * under->rise.mean) {
    return false;
  }
  track.id = next_id_++;
  track.created = track.last_update = track.last_predict = time;
  if (under != nullptr) {
    // The same stair, re-anchored: its shape carries over (only where its steps are was wrong),
    // so the published geometry does not jump when this track takes over the id; the shape is
    // settled, so outlying detections are gated from the start.
    track.supersedes = under->id;
    track.shape_settled = true;
    track.yaw = under->yaw;
    track.rise = under->rise;
    track.run = under->run;
    track.width = under->width;
  } else {
    track.yaw.reset(climbYaw(detection), square(params_.yaw_stddev_deg * kDegree));
    track.rise.reset(detection.mean_rise, square(std::max(finiteOr(detection.mean_rise_stddev, 0.0),
                                                          params_.min_parameter_stddev)));
    track.run.reset(detection.mean_run, square(std::max(finiteOr(detection.mean_run_stddev, 0.0),
                                                        params_.min_parameter_stddev)));
  }
  // Lattice step 0 is the detection's lowest step.
  const StairStepEstimate& lowest = lowestStep(detection);
  const Eigen::Vector3d origin = lowest.nosingCentre();
  const double variance = square(params_.min_position_stddev);
  track.xy.reset(origin.head<2>(), variance);
  track.z.reset(origin.z(), variance);
  LatticeFit fit;
  for (const StairStepEstimate& step : detection.steps) {
    fit.lattice.push_back(
        static_cast<int>(std::lround((step.height - lowest.height) / detection.mean_rise)));
  }
  fit.valid = true;
  // The first detection initialises the position (and a new stair's shape): fuse skips those.
  tracks_.push_back(track);
  fuseDetection(params_, detection, fit, time, tracks_.back());
  return true;
}

std::uint32_t StairTracker::update(const StairEstimate& detection, double time,
                                   const Eigen::Vector3d& /*robot_position*/) {
  for (Track& track : tracks_) predictTrack(params_, time, track);
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [&](const Track& track) {
                                 return time - track.last_update > params_.timeout_s;
                               }),
                tracks_.end());
  if (!detection.detected || detection.steps.empty() || !std::isfinite(detection.mean_rise) ||
      detection.mean_rise <= 0.0) {
    return 0;
  }
  Track* best = nullptr;
  LatticeFit best_fit;
  double best_score = std::numeric_limits<double>::infinity();
  for (Track& track : tracks_) {
    LatticeFit fit = fitLattice(track, detection);
    if (!fit.valid) continue;
    const double score = fit.run_residual + fit.rise_residual;
    if (score < best_score) {
      best = &track;
      best_fit = fit;
      best_score = score;
    }
  }
  if (best != nullptr) {
    fuseDetection(params_, detection, best_fit, time, *best);
    return inheritId(static_cast<std::size_t>(best - tracks_.data()));
  }
  // A new stair needs a run to lay its lattice out: at least two steps.
  if (!std::isfinite(detection.mean_run) || detection.mean_run <= 0.0) return 0;
  if (!start(detection, time)) return 0;
  return inheritId(tracks_.size() - 1);
}

bool StairTracker::tracked(StairEstimate& out, const Eigen::Vector3d& robot_position) const {
  out.clear();
  double newest_update = -std::numeric_limits<double>::infinity();
  for (const Track& track : tracks_) {
    if (track.hits >= params_.min_hits) newest_update = std::max(newest_update, track.last_update);
  }
  const Track* best = nullptr;
  for (const Track& track : tracks_) {
    if (track.hits < params_.min_hits || newest_update - track.last_update > params_.recent_s) {
      continue;
    }
    if (best == nullptr || track.hits > best->hits ||
        (track.hits == best->hits && track.last_update > best->last_update)) {
      best = &track;
    }
  }
  if (best == nullptr) return false;
  return reportTrack(params_, *best, robot_position, out);
}

}  // namespace stairnet
