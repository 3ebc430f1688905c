#include "stairnet/geometry/depth_chord_row.hpp"

#include <algorithm>
#include <cmath>

namespace stairnet {
namespace {

// belowBySquares (root_compare.hpp) with the exact answer already computed: no branch.
inline bool belowBySquaresOr(float lhs_squared, float rhs_squared, bool exact) {
  const bool surely_below = lhs_squared < (1.0f - kSquareGuard) * rhs_squared;
  const bool surely_above = lhs_squared > (1.0f + kSquareGuard) * rhs_squared;
  return surely_below | (!surely_above & exact);
}

// Where `by_squares` holds belowBySquaresOr(lhs_squared, rhs_squared, exact), else exact alone
// (a negative limit), without a branch.
inline bool belowOr(bool by_squares, float lhs_squared, float rhs_squared, bool exact) {
  return (by_squares & belowBySquaresOr(lhs_squared, rhs_squared, exact)) | (!by_squares & exact);
}

// rootAtMost (root_compare.hpp) without a branch.
inline bool rootAtMostOr(float squared, float limit) {
  return belowOr(limit >= 0.0f, squared, limit * limit, std::sqrt(squared) <= limit);
}

// a . b as Eigen computes it for 3-vectors.
inline float dot3(float ax, float ay, float az, float bx, float by, float bz) {
  return ax * bx + (ay * by + az * bz);
}

// DepthSampler::chord's tests on the chord a - b through `centre` (c); the chord in o.
inline bool chordHolds(float ax, float ay, float az, float bx, float by, float bz, float cx,
                       float cy, float cz, float tolerance, float bend_noise, float& ox, float& oy,
                       float& oz, float& length_squared) {
  ox = ax - bx;
  oy = ay - by;
  oz = az - bz;
  length_squared = dot3(ox, oy, oz, ox, oy, oz);
  const float fx = cx - bx, fy = cy - by, fz = cz - bz;  // offset = centre - b
  const float along = dot3(fx, fy, fz, ox, oy, oz) / length_squared;
  const float lx = fx - along * ox, ly = fy - along * oy, lz = fz - along * oz;
  const float off_line_squared = dot3(lx, ly, lz, lx, ly, lz);
  const bool on_line = rootAtMostOr(off_line_squared, tolerance);
  const bool straight =
      belowBySquaresOr(off_line_squared, 0.0324f * length_squared,
                       std::sqrt(off_line_squared) <= 0.18f * std::sqrt(length_squared)) |
      rootAtMostOr(off_line_squared, bend_noise);
  const float near_squared = dot3(fx, fy, fz, fx, fy, fz);
  const float gx = ax - cx, gy = ay - cy, gz = az - cz;  // a - centre
  const float far_squared = dot3(gx, gy, gz, gx, gy, gz);
  const float near_half = std::sqrt(near_squared), far_half = std::sqrt(far_squared);
  const bool surely_halves = (near_squared < (1.0f - kSquareGuard) * (4.0f * far_squared)) &
                             (far_squared < (1.0f - kSquareGuard) * (4.0f * near_squared));
  const bool halves =
      surely_halves | ((near_half <= 2.0f * far_half) & (far_half <= 2.0f * near_half));
  return (length_squared > 1e-12f) & on_line & straight & halves;
}

}  // namespace

void DepthChordRow::decideDown(const ChordVoteThresholds& thresholds, const Eigen::Vector3f& up) {
  const float ux = up.x(), uy = up.y(), uz = up.z();
  const float tread_limit = thresholds.tread_max_vertical;
  const float riser_limit = thresholds.riser_min_vertical;
  const float tread_normal_flag = thresholds.tread_min_normal_up > 0.0f ? 1.0f : 0.0f;
  const bool tread_by_squares = tread_limit >= 0.0f, riser_by_squares = riser_limit >= 0.0f;
  const float *cx = field(kCentre), *cy = field(kCentre + 1), *cz = field(kCentre + 2);
  const float *ax = field(kAbove), *ay = field(kAbove + 1), *az = field(kAbove + 2);
  const float *bx = field(kBelow), *by = field(kBelow + 1), *bz = field(kBelow + 2);
  const float* bend_noise = field(kBendNoise);
  const float* tolerance = field(kTolerance);
  float *dx_out = field(kDown), *dy_out = field(kDown + 1), *dz_out = field(kDown + 2);
  const std::uint8_t* down_ok = valid_.data();
  float *holds_out = field(kHolds), *horizontal_out = field(kHorizontal);
  float* needs_across_out = field(kNeedsAcross);
  // Every cell reads only its own inputs and writes only its own outputs (disjoint fields).
#pragma GCC ivdep
  for (int i = 0; i < cells_; ++i) {
    float dx, dy, dz, down_squared;
    const bool holds = chordHolds(ax[i], ay[i], az[i], bx[i], by[i], bz[i], cx[i], cy[i], cz[i],
                                  tolerance[i], bend_noise[i], dx, dy, dz, down_squared);
    const float up_part = std::abs(dot3(dx, dy, dz, ux, uy, uz));
    const float up_cosine = up_part / std::sqrt(down_squared);
    const bool horizontal =
        belowOr(tread_by_squares, up_part * up_part, tread_limit * tread_limit * down_squared,
                up_cosine <= tread_limit);
    const bool oblique = belowOr(riser_by_squares, up_part * up_part,
                                 riser_limit * riser_limit * down_squared, up_cosine < riser_limit);
    const bool chord = (down_ok[i] != 0) & holds;
    // A tread's normal needs the across chord only under a normal limit; a riser always does.
    const float riser_candidate = oblique ? 0.0f : 1.0f;
    const float needs_across = chord ? (horizontal ? tread_normal_flag : riser_candidate) : 0.0f;
    holds_out[i] = chord ? 1.0f : 0.0f;
    horizontal_out[i] = horizontal ? 1.0f : 0.0f;
    needs_across_out[i] = needs_across;
    dx_out[i] = dx;
    dy_out[i] = dy;
    dz_out[i] = dz;
  }
}

void DepthChordRow::decide(const ChordVoteThresholds& thresholds, const Eigen::Vector3f& up) {
  const float ux = up.x(), uy = up.y(), uz = up.z();
  const float min_normal_up = thresholds.tread_min_normal_up;
  const float min_facing = thresholds.riser_min_facing;
  const float *cx = field(kCentre), *cy = field(kCentre + 1), *cz = field(kCentre + 2);
  const float *lx = field(kLeft), *ly = field(kLeft + 1), *lz = field(kLeft + 2);
  const float *rx = field(kRight), *ry = field(kRight + 1), *rz = field(kRight + 2);
  const float *dx = field(kDown), *dy = field(kDown + 1), *dz = field(kDown + 2);
  const float* bend_noise = field(kBendNoise);
  const float* tolerance = field(kTolerance);
  float *nx_out = field(kNormal), *ny_out = field(kNormal + 1), *nz_out = field(kNormal + 2);
  const std::uint8_t* across_ok = valid_.data() + cells_;
  const float *holds = field(kHolds), *horizontals = field(kHorizontal);
  const float* needs = field(kNeedsAcross);
  float* verdict = verdict_.data();
  // As in decideDown().
#pragma GCC ivdep
  for (int i = 0; i < cells_; ++i) {
    const bool chord = holds[i] != 0.0f;
    const bool horizontal = horizontals[i] != 0.0f;
    const bool needs_across = needs[i] != 0.0f;
    float ex, ey, ez, across_squared;
    const bool across = chordHolds(lx[i], ly[i], lz[i], rx[i], ry[i], rz[i], cx[i], cy[i], cz[i],
                                   tolerance[i], bend_noise[i], ex, ey, ez, across_squared);
    // The surface's normal: the down chord crossed with the across one.
    const float nx = dy[i] * ez - dz[i] * ey, ny = dz[i] * ex - dx[i] * ez,
                nz = dx[i] * ey - dy[i] * ex;
    const float normal_norm = std::sqrt(dot3(nx, ny, nz, nx, ny, nz));
    const bool level_normal = (normal_norm > 1e-12f) & (std::abs(dot3(nx, ny, nz, ux, uy, uz)) >=
                                                        min_normal_up * normal_norm);
    const float facing_norm =
        normal_norm * std::sqrt(dot3(cx[i], cy[i], cz[i], cx[i], cy[i], cz[i]));
    const bool faces_camera =
        (facing_norm > 1e-12f) &
        !(std::abs(dot3(nx, ny, nz, cx[i], cy[i], cz[i])) < min_facing * facing_norm);
    const bool both = needs_across & (across_ok[i] != 0) & across;
    // needs_across holds for exactly the treads that need the normal and the riser candidates.
    const bool tread = chord & horizontal & ((!needs_across) | (both & level_normal));
    const bool riser = both & !horizontal & faces_camera;
    verdict[i] = (tread ? 1.0f : 0.0f) - (riser ? 1.0f : 0.0f);
    // A riser's normal made level and unit.
    const float normal_up = dot3(nx, ny, nz, ux, uy, uz);
    const float hx = nx - normal_up * ux, hy = ny - normal_up * uy, hz = nz - normal_up * uz;
    const float level_norm = std::sqrt(dot3(hx, hy, hz, hx, hy, hz));
    const float divisor = std::max(level_norm, 1e-12f);
    nx_out[i] = hx / divisor;
    ny_out[i] = hy / divisor;
    nz_out[i] = hz / divisor;
  }
}

}  // namespace stairnet
