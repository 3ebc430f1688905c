#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include "foothold_breakdown.hpp"
#include "stairnet/geometry/foothold_depth_check.hpp"
#include "stairnet/geometry/footholds.hpp"
#include "stairnet/geometry/stair_estimate.hpp"
#include "stairnet/synth/frame_generator.hpp"

namespace stairnet {
namespace eval {

// Footholds scored against the generator's ground truth: a region is safe when every corner
// lies on the true tread it is on (within kFootholdHeightTolerance of its height), at least
// the margins inside the true nosing, the true next riser (the landing's wall for the top step)
// and the true sides. Its area counts as a fraction of that tread's true safe area (the tread
// shrunk by the margins), so that an always-empty region cannot pass.
constexpr double kFootholdHeightTolerance = 0.03;

struct FootholdScore {
  int frames = 0;
  int steps = 0;    // estimated steps
  int regions = 0;  // usable regions (Foothold::usable: a region without a flag)
  int safe = 0;
  int flagged = 0;  // steps with a region that carries a flag (too shallow, back edge hidden)
  int empty = 0;    // steps whose margins left no region, or without a known tread
  std::vector<double> area_fractions;  // per usable region on a true tread
  // Per step on a true tread, usable or not: a flagged, empty or unsafe region counts as 0
  // (withholding a region costs area).
  std::vector<double> all_area_fractions;

  double safePercent() const;
  double medianAreaPercent() const;
  double medianAllAreaPercent() const;
};

// Scores one source's footholds on frames whose camera is within [min_distance, max_distance)
// of the first nosing (the targets' 0.5-3 m). Any source (masks, network, depth surfaces) calls
// add() with its own frame's estimate; the estimate is in the world frame of `frame`.
class FootholdScorer {
 public:
  explicit FootholdScorer(FootholdParams params = {}, double min_distance = 0.5,
                          double max_distance = 3.0);

  // csv (optional): one row per step (writeFootholdCsvRow), labelled source and scene. The
  // regions are checked against the frame's depth (checkFootholdsAgainstDepth), as the node
  // does.
  void add(const synth::SyntheticFrame& frame, const PinholeIntrinsics& intrinsics,
           const StairEstimate& estimate, int scene = -1, std::FILE* csv = nullptr,
           const std::string& source = "");
  const FootholdScore& score() const { return score_; }
  const FootholdBreakdown& breakdown() const { return breakdown_; }
  // "foothold <source>: safe 99.6 %, area 74.2 %"
  std::string line(const std::string& source) const;
  // The score as a JSON object.
  std::string json() const;

 private:
  FootholdParams params_;
  double min_distance_, max_distance_;
  FootholdScore score_;
  FootholdBreakdown breakdown_;
  std::vector<Foothold> footholds_;
  std::vector<Foothold> unchecked_;  // before the depth check (the CSV's unchecked extent)
  std::vector<EdgeUncertainty> sigmas_;
};

// One source's footholds and its median-area target (percent).
struct FootholdSource {
  std::string name;
  const FootholdScorer* scorer = nullptr;  // null: the source did not run
  double area_target = 0.0;
};

// Prints one "foothold <source>: ..." line per source that ran, their counts, and whether the
// targets (safe >= 99 %, each source's area target) are met; returns whether they are. With
// breakdown, also why regions are unsafe and the edges' errors against their sigmas.
bool reportFootholds(const std::vector<FootholdSource>& sources, bool breakdown = false);

}  // namespace eval
}  // namespace stairnet
