#include "foothold_scoring.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace stairnet {
namespace eval {

double FootholdScore::safePercent() const { return regions > 0 ? 100.0 * safe / regions : NAN; }

namespace {

double medianPercent(std::vector<double> values) {
  if (values.empty()) return NAN;
  const auto mid = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), mid, values.end());
  return 100.0 * *mid;
}

}  // namespace

double FootholdScore::medianAreaPercent() const { return medianPercent(area_fractions); }

double FootholdScore::medianAllAreaPercent() const { return medianPercent(all_area_fractions); }

FootholdScorer::FootholdScorer(FootholdParams params, double min_distance, double max_distance)
    : params_(params),
      min_distance_(min_distance),
      max_distance_(max_distance),
      breakdown_(params.sigma_k) {}

void FootholdScorer::add(const synth::SyntheticFrame& frame, const PinholeIntrinsics& intrinsics,
                         const StairEstimate& estimate, int scene, std::FILE* csv,
                         const std::string& source) {
  const double distance = frame.parameters.camera.distance;
  if (!(distance >= min_distance_ && distance < max_distance_)) return;
  ++score_.frames;
  if (!estimate.detected) return;
  computeFootholds(estimate, params_, footholds_);
  unchecked_ = footholds_;
  FootholdDepthView view;
  view.depth = &frame.depth_mm;
  view.intrinsics = intrinsics;
  view.frame_from_camera = frame.world_from_camera;
  checkFootholdsAgainstDepth(estimate, params_, view, footholds_);
  edgeUncertainties(estimate, sigmas_);
  const synth::StairShape& shape = frame.geometry.shape;
  const Eigen::Isometry3d stair_from_world = frame.geometry.world_from_stair.inverse();
  for (std::size_t i = 0; i < footholds_.size(); ++i) {
    const Foothold& foothold = footholds_[i];
    const StairStepEstimate& step = estimate.steps[i];
    const FootholdCheck check =
        checkFoothold(foothold, step, shape, stair_from_world, params_, kFootholdHeightTolerance);
    breakdown_.add(check, foothold, sigmas_[i]);
    if (csv) {
      writeFootholdCsvRow(csv, source, scene, frame.world_from_camera.translation(), estimate,
                          foothold, step, check, sigmas_[i], unchecked_[i]);
    }
    ++score_.steps;
    // The true safe area of the tread the step is on (none: a false step, no area to lose).
    const double safe_area = check.safe_area;
    const double fraction = safe_area > 0.0 ? foothold.depth * foothold.width / safe_area : 0.0;
    if (safe_area > 0.0) {
      score_.all_area_fractions.push_back(foothold.usable() && check.safe() ? fraction : 0.0);
    }
    if (!foothold.has_region) {
      ++score_.empty;
      continue;
    }
    if (!foothold.usable()) {
      ++score_.flagged;
      continue;
    }
    ++score_.regions;
    score_.safe += check.safe();
    if (check.tread >= 1 && safe_area > 0.0) score_.area_fractions.push_back(fraction);
  }
}

std::string FootholdScorer::line(const std::string& source) const {
  char text[256];
  std::snprintf(text, sizeof(text), "foothold %s: safe %.1f %%, area %.1f %%", source.c_str(),
                score_.safePercent(), score_.medianAreaPercent());
  return text;
}

std::string FootholdScorer::json() const {
  const auto number = [](double v) {
    if (!std::isfinite(v)) return std::string("null");
    char text[32];
    std::snprintf(text, sizeof(text), "%.6g", v);
    return std::string(text);
  };
  return "{\"distance\": \"" + number(min_distance_) + "-" + number(max_distance_) +
         " m\", \"frames\": " + std::to_string(score_.frames) +
         ", \"steps\": " + std::to_string(score_.steps) +
         ", \"regions\": " + std::to_string(score_.regions) +
         ", \"safe\": " + std::to_string(score_.safe) +
         ", \"flagged\": " + std::to_string(score_.flagged) +
         ", \"empty\": " + std::to_string(score_.empty) +
         ", \"safe_percent\": " + number(score_.safePercent()) +
         ", \"median_area_percent\": " + number(score_.medianAreaPercent()) +
         ", \"median_area_withheld_as_zero_percent\": " + number(score_.medianAllAreaPercent()) +
         ", \"breakdown\": " + breakdown_.json() + "}";
}

bool reportFootholds(const std::vector<FootholdSource>& sources, bool breakdown) {
  std::printf("\nfootholds at 0.5-3 m (default margins; usable regions, i.e. without a flag):\n");
  bool pass = true;
  std::string targets;
  for (const FootholdSource& source : sources) {
    if (!source.scorer) continue;
    std::printf("%s\n", source.scorer->line(source.name).c_str());
    const FootholdScore& s = source.scorer->score();
    pass = pass && s.safePercent() >= 99.0 && s.medianAreaPercent() >= source.area_target;
    char target[96];
    std::snprintf(target, sizeof(target), "%sarea >= %.0f %% (%s)", targets.empty() ? "" : ", ",
                  source.area_target, source.name.c_str());
    targets += target;
  }
  for (const FootholdSource& source : sources) {
    if (!source.scorer) continue;
    const FootholdScore& s = source.scorer->score();
    std::printf(
        "  %s: %d frames, %d steps: %d usable regions (%d safe), %d flagged, %d empty; "
        "median area with withheld and unsafe regions as 0: %.1f %%\n",
        source.name.c_str(), s.frames, s.steps, s.regions, s.safe, s.flagged, s.empty,
        s.medianAllAreaPercent());
    if (breakdown) source.scorer->breakdown().print(source.name);
  }
  std::printf("foothold targets 0.5-3 m: safe >= 99 %%, %s: %s\n", targets.c_str(),
              pass ? "PASS" : "MISSED");
  return pass;
}

}  // namespace eval
}  // namespace stairnet
