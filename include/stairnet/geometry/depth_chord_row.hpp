#pragma once

// chordVerdict (depth_chords.hpp) for a whole row of grid cells at once, for the
// DepthSurfaceClassifier: the chords' end points are gathered per cell first, then every test
// runs in branch-free loops over the row that the compiler vectorizes. Each
// value comes from the same float operations in the same order as in DepthSampler::chord and
// chordVerdict (Eigen sums a 3-vector's products as x + (y + z)), so the verdicts are the same
// bit for bit.

#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "stairnet/geometry/depth_chords.hpp"
#include "stairnet/geometry/root_compare.hpp"

namespace stairnet {

class DepthChordRow {
 public:
  // Room for `cells` cells, every one without a verdict until setDown() (a cell's values without
  // its flags are left over and masked).
  void reset(int cells) {
    cells_ = cells;
    values_.resize(static_cast<std::size_t>(cells) * kFields);
    valid_.assign(static_cast<std::size_t>(cells) * 2, 0);
    verdict_.resize(static_cast<std::size_t>(cells));
  }

  // Cell i: its centre's point, the down chord's end points (above, below; both with depth:
  // down_ok) and the bend noise of its chords.
  void setDown(int i, const Eigen::Vector3f& centre, bool down_ok, const Eigen::Vector3f& above,
               const Eigen::Vector3f& below, float bend_noise) {
    store(kCentre, i, centre);
    store(kAbove, i, above);
    store(kBelow, i, below);
    field(kBendNoise)[i] = bend_noise;
    field(kTolerance)[i] = static_cast<float>(planeTolerance(centre.squaredNorm()));
    valid_[static_cast<std::size_t>(i)] = down_ok;
  }
  // Every cell's down chord; then needsAcross() tells which cells' verdicts need the across
  // chord too (chordVerdict's order: the across chord only for a tread's normal or a riser).
  void decideDown(const ChordVoteThresholds& thresholds, const Eigen::Vector3f& up);
  bool needsAcross(int i) const { return field(kNeedsAcross)[i] != 0.0f; }
  // The across chord's end points of a cell that needs them (left, right; both with depth:
  // across_ok).
  void setAcross(int i, bool across_ok, const Eigen::Vector3f& left, const Eigen::Vector3f& right) {
    store(kLeft, i, left);
    store(kRight, i, right);
    valid_[static_cast<std::size_t>(cells_ + i)] = across_ok;
  }

  // Every cell's chordVerdict (+1, -1, 0) into verdict(), and a riser's unit horizontal normal
  // into riserNormal().
  void decide(const ChordVoteThresholds& thresholds, const Eigen::Vector3f& up);

  float verdict(int i) const { return verdict_[static_cast<std::size_t>(i)]; }
  Eigen::Vector3f riserNormal(int i) const {
    return Eigen::Vector3f(field(kNormal)[i], field(kNormal + 1)[i], field(kNormal + 2)[i]);
  }

 private:
  // The fields' first rows in values_ (3-vectors take three consecutive rows).
  enum Field {
    kCentre = 0,
    kAbove = 3,
    kBelow = 6,
    kLeft = 9,
    kRight = 12,
    kBendNoise = 15,
    kTolerance = 16,
    kDown = 17,  // the down chord
    // The down chord's flags (1 or 0: floats like the rest, so that the loops vectorize).
    kHolds = 20,
    kHorizontal = 21,
    kNeedsAcross = 22,
    kNormal = 23,
    kFields = 26
  };
  float* field(int f) { return values_.data() + static_cast<std::size_t>(f) * cells_; }
  const float* field(int f) const { return values_.data() + static_cast<std::size_t>(f) * cells_; }
  void store(int f, int i, const Eigen::Vector3f& v) {
    field(f)[i] = v.x();
    field(f + 1)[i] = v.y();
    field(f + 2)[i] = v.z();
  }

  int cells_ = 0;
  std::vector<float> values_;
  std::vector<std::uint8_t> valid_;  // per cell: down_ok, then (second half) across_ok
  std::vector<float> verdict_;
};

}  // namespace stairnet
