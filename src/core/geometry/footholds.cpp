#include "stairnet/geometry/footholds.hpp"

#include <cmath>
#include <utility>

#include "stairnet/geometry/edge_uncertainty.hpp"
#include "stairnet/geometry/tread_back.hpp"

namespace stairnet {

namespace {

// An unknown uncertainty adds nothing: the margin alone still applies.
double widening(double sigma_k, double stddev) { return sigma_k * finiteOr(stddev, 0.0); }

}  // namespace

const char* invalidFootholdParam(const FootholdParams& params, double* value) {
  const std::pair<const char*, double> fields[] = {{"front_margin", params.front_margin},
                                                   {"back_margin", params.back_margin},
                                                   {"side_margin", params.side_margin},
                                                   {"sigma_k", params.sigma_k},
                                                   {"min_depth", params.min_depth}};
  for (const auto& [name, field_value] : fields) {
    if (std::isfinite(field_value) && field_value >= 0.0) continue;
    if (value) *value = field_value;
    return name;
  }
  return nullptr;
}

const char* footholdStatusName(FootholdStatus status) {
  switch (status) {
    case FootholdStatus::kOk:
      return "ok";
    case FootholdStatus::kEmpty:
      return "empty";
    case FootholdStatus::kTooShallow:
      return "too shallow";
    case FootholdStatus::kBackEdgeHidden:
      return "back edge hidden";
    case FootholdStatus::kUncertain:
      return "edge too uncertain";
    case FootholdStatus::kNoDepthSupport:
      return "no tread in the depth";
    case FootholdStatus::kNotSeen:
      return "tread not seen by the depth";
    case FootholdStatus::kNoTread:
      break;
  }
  return "no tread";
}

void computeFootholds(const StairEstimate& estimate, const FootholdParams& params,
                      std::vector<Foothold>& footholds) {
  footholds.resize(estimate.steps.size());
  std::vector<EdgeUncertainty> sigmas;
  edgeUncertainties(estimate, sigmas);
  for (std::size_t i = 0; i < estimate.steps.size(); ++i) {
    const StairStepEstimate& step = estimate.steps[i];
    Foothold& foothold = footholds[i];
    foothold = Foothold();
    foothold.step_index = step.index;

    // The tread's outline: nosing_start -> nosing_end sideways, along the climbing direction
    // to the next riser's face where it was measured, else the run (the next nosing) or what
    // was seen of the tread (treadBack).
    const Eigen::Vector3d along_nosing = step.nosing_end - step.nosing_start;
    const double nosing_length = along_nosing.norm();
    const bool back_known = std::isfinite(step.run) && step.run > 0.0;
    const double tread_depth = treadBack(estimate, i).depth;
    if (!(nosing_length > 0.0) || !std::isfinite(nosing_length) || !(tread_depth > 0.0) ||
        !std::isfinite(tread_depth)) {
      continue;
    }
    const Eigen::Vector3d lateral = along_nosing / nosing_length;
    Eigen::Vector3d climb = estimate.climbDirection();
    climb = (climb - climb.dot(lateral) * lateral).normalized();
    const auto corner = [&](double x, double y) {
      return Eigen::Vector3d(step.nosing_start + x * climb + y * lateral);
    };
    foothold.has_tread = true;
    foothold.tread_polygon = {corner(0.0, 0.0), corner(tread_depth, 0.0),
                              corner(tread_depth, nosing_length), corner(0.0, nosing_length)};

    // Insets from each edge, each widened by its calibrated uncertainty (edgeUncertainties).
    // Where the view ends (the image border) the tread may go on: a side there keeps the
    // margin and the widening (the visible end is known only to its sigma, and the true side
    // may lie just beyond it); a hidden back edge gets none (the region ends at what was seen,
    // and is flagged).
    const EdgeUncertainty& sigma = sigmas[i];
    const double k = params.sigma_k;
    const double front = params.front_margin + widening(k, sigma.nosing);
    const bool back_hidden = !back_known && step.back_at_border;
    const double back = back_hidden ? 0.0 : params.back_margin + widening(k, sigma.back);
    const double right = params.side_margin + widening(k, sigma.start_side);
    const double left = params.side_margin + widening(k, sigma.end_side);
    const double x0 = front, x1 = tread_depth - back;
    const double y0 = right, y1 = nosing_length - left;
    if (!(x1 > x0) || !(y1 > y0)) {
      foothold.status = FootholdStatus::kEmpty;
      continue;
    }
    foothold.has_region = true;
    foothold.region = {corner(x0, y0), corner(x1, y0), corner(x1, y1), corner(x0, y1)};
    foothold.depth = x1 - x0;
    foothold.width = y1 - y0;
    const double middle = 0.5 * (x0 + x1);
    foothold.centre_start = corner(middle, y0);
    foothold.centre_end = corner(middle, y1);
    // A foot needs min_depth both ways: a sliver between a side and the border is no foothold.
    if (foothold.depth < params.min_depth || foothold.width < params.min_depth) {
      foothold.status = FootholdStatus::kTooShallow;
    } else if (sigma.nosing > kMaxEdgeStddev || (!back_hidden && sigma.back > kMaxEdgeStddev)) {
      foothold.status = FootholdStatus::kUncertain;
    } else if (back_hidden) {
      foothold.status = FootholdStatus::kBackEdgeHidden;
    } else {
      foothold.status = FootholdStatus::kOk;
    }
  }
}

bool marginsLeaveNoRegion(const std::vector<Foothold>& footholds) {
  bool any_tread = false;
  for (const Foothold& foothold : footholds) {
    if (foothold.has_region) return false;
    any_tread = any_tread || foothold.has_tread;
  }
  return any_tread;
}

}  // namespace stairnet
