#include "foothold_breakdown.hpp"

#include <algorithm>
#include <cmath>

#include "stairnet/synth/stair_geometry.hpp"

namespace stairnet {
namespace eval {

namespace {

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return NAN;
  std::sort(values.begin(), values.end());
  const auto i = static_cast<std::size_t>(std::lround(q * static_cast<double>(values.size() - 1)));
  return values[i];
}

std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", v);
  return text;
}

}  // namespace

FootholdCheck checkFoothold(const Foothold& foothold, const StairStepEstimate& step,
                            const synth::StairShape& shape,
                            const Eigen::Isometry3d& stair_from_world, const FootholdParams& params,
                            double height_tolerance) {
  FootholdCheck check;
  const synth::StairLayout layout(shape);
  // The true tread nearest the region's height (the nosing's when there is no region).
  Eigen::Vector3d centre = stair_from_world * step.nosingCentre();
  if (foothold.has_region) {
    centre.setZero();
    for (const Eigen::Vector3d& corner : foothold.region)
      centre += 0.25 * (stair_from_world * corner);
  }
  const int k = static_cast<int>(std::lround(centre.z() / shape.rise)) + 1;
  if (k < 1 || k > shape.step_count) return check;
  check.tread = k;
  const double front = layout.nosingX(k) + params.front_margin;
  const double back = layout.treadEndX(k) - params.back_margin;
  const double side = layout.halfWidth() - params.side_margin;
  check.safe_area = std::max(0.0, back - front) * std::max(0.0, 2.0 * side);
  if (foothold.has_region) {
    check.on_tread = true;
    check.front_slack = check.back_slack = check.side_slack = INFINITY;
    check.start_side_slack = check.end_side_slack = INFINITY;
    for (const Eigen::Vector3d& world_corner : foothold.region) {
      const Eigen::Vector3d c = stair_from_world * world_corner;
      check.on_tread =
          check.on_tread && std::abs(c.z() - layout.treadHeight(k)) <= height_tolerance;
      check.front_slack = std::min(check.front_slack, c.x() - front);
      check.back_slack = std::min(check.back_slack, back - c.x());
      check.side_slack = std::min(check.side_slack, side - std::abs(c.y()));
      check.start_side_slack = std::min(check.start_side_slack, c.y() + side);
      check.end_side_slack = std::min(check.end_side_slack, side - c.y());
    }
  }
  if (!foothold.has_tread) return check;
  // Tread polygon corners: front right, back right, back left, front left.
  std::array<Eigen::Vector3d, 4> c;
  for (std::size_t i = 0; i < 4; ++i) c[i] = stair_from_world * foothold.tread_polygon[i];
  check.nosing_error = std::max(layout.nosingX(k) - c[0].x(), layout.nosingX(k) - c[3].x());
  const bool back_hidden = !(std::isfinite(step.run) && step.run > 0.0) && step.back_at_border;
  if (!back_hidden) {
    check.back_error = std::max(c[1].x(), c[2].x()) - layout.treadEndX(k);
  }
  if (!step.start_side_at_border) {
    check.start_side_error = -layout.halfWidth() - std::min(c[0].y(), c[1].y());
  }
  if (!step.end_side_at_border) {
    check.end_side_error = std::max(c[2].y(), c[3].y()) - layout.halfWidth();
  }
  return check;
}

void FootholdBreakdown::addEdge(EdgeStats& stats, double error, double sigma, double k) {
  if (!std::isfinite(error)) return;
  const double sd = finiteOr(sigma, 0.0);
  stats.errors.push_back(error);
  stats.z.push_back(sd > 0.0 ? error / sd : (error > 0.0 ? INFINITY : 0.0));
  stats.beyond_k += error > k * sd;
}

void FootholdBreakdown::add(const FootholdCheck& check, const Foothold& foothold,
                            const EdgeUncertainty& sigma) {
  if (foothold.usable() && !check.safe()) {
    ++unsafe_;
    wrong_step_ += !check.on_tread;
    if (check.on_tread) {
      front_ += check.front_slack < 0.0;
      back_ += check.back_slack < 0.0;
      side_ += check.side_slack < 0.0;
    }
  }
  if (check.tread < 1) return;
  addEdge(nosing_, check.nosing_error, sigma.nosing, sigma_k_);
  addEdge(back_edge_, check.back_error, sigma.back, sigma_k_);
  addEdge(sides_, check.start_side_error, sigma.start_side, sigma_k_);
  addEdge(sides_, check.end_side_error, sigma.end_side, sigma_k_);
}

void FootholdBreakdown::print(const std::string& source) const {
  std::printf(
      "  %s unsafe regions %d: wrong step or height %d, true nosing margin %d, true next "
      "riser margin %d, true sides %d\n",
      source.c_str(), unsafe_, wrong_step_, front_, back_, side_);
  const auto edge = [&](const char* name, const EdgeStats& s) {
    std::printf(
        "    %-6s edges %4zu: error mm p50 %6.1f p95 %6.1f p99 %6.1f | error/sigma p95 "
        "%5.2f p99 %5.2f | beyond %.0f sigma %.1f %%\n",
        name, s.errors.size(), 1e3 * quantile(s.errors, 0.5), 1e3 * quantile(s.errors, 0.95),
        1e3 * quantile(s.errors, 0.99), quantile(s.z, 0.95), quantile(s.z, 0.99), sigma_k_,
        s.errors.empty() ? NAN : 100.0 * s.beyond_k / static_cast<double>(s.errors.size()));
  };
  edge("nosing", nosing_);
  edge("back", back_edge_);
  edge("sides", sides_);
}

std::string FootholdBreakdown::json() const {
  const auto edge = [&](const EdgeStats& s) {
    return "{\"edges\": " + std::to_string(s.errors.size()) +
           ", \"error_p50_m\": " + number(quantile(s.errors, 0.5)) +
           ", \"error_p99_m\": " + number(quantile(s.errors, 0.99)) +
           ", \"z_p99\": " + number(quantile(s.z, 0.99)) +
           ", \"beyond_k\": " + std::to_string(s.beyond_k) + "}";
  };
  return "{\"unsafe\": " + std::to_string(unsafe_) +
         ", \"wrong_step\": " + std::to_string(wrong_step_) +
         ", \"nosing_margin\": " + std::to_string(front_) +
         ", \"riser_margin\": " + std::to_string(back_) + ", \"sides\": " + std::to_string(side_) +
         ", \"nosing\": " + edge(nosing_) + ", \"back\": " + edge(back_edge_) +
         ", \"side\": " + edge(sides_) + "}";
}

void writeFootholdCsvHeader(std::FILE* file) {
  std::fprintf(file,
               "source,scene,step,range,tread,on_tread,status,has_region,"
               "front_slack,back_slack,side_slack,nosing_err,nosing_sd,back_err,back_sd,"
               "back_at_border,run,run_sd,start_err,start_sd,start_border,end_err,end_sd,"
               "end_border,visible_depth,tread_points,riser_points,has_tread,has_riser,"
               "from_line,evidence,rise,depth,width,start_slack,end_slack,riser_angle,half_length,"
               "nosing_x,height,steps,mean_run,mean_rise,rise_sd,safe_area,nosing_sigma,back_sigma,"
               "start_sigma,end_sigma,yaw_sigma,unchecked_depth,unchecked_width,overhang_spread\n");
}

void writeFootholdCsvRow(std::FILE* file, const std::string& source, int scene,
                         const Eigen::Vector3d& camera, const StairEstimate& estimate,
                         const Foothold& foothold, const StairStepEstimate& step,
                         const FootholdCheck& check, const EdgeUncertainty& sigma,
                         const Foothold& unchecked) {
  const double range = (step.nosingCentre() - camera).norm();
  // The riser's horizontal normal against the climbing direction (radians, signed).
  double riser_angle = kNotEstimated;
  if (step.has_riser) {
    const Eigen::Vector3d n = -step.riser_plane.normal;
    const Eigen::Vector3d x = estimate.climbDirection(), z = estimate.up();
    const Eigen::Vector3d y = z.cross(x);
    riser_angle = std::atan2(n.dot(y), n.dot(x));
  }
  std::fprintf(
      file,
      "%s,%d,%d,%.4f,%d,%d,%d,%d,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%.5f,%d,%.5f,%.5f,"
      "%.5f,%.5f,%d,%.5f,%.5f,%d,%.5f,%d,%d,%d,%d,%d,%d,%.5f,%.5f,%.5f,%.5f,%.5f,%.6f,"
      "%.5f,%.5f,%.5f,%d,%.5f,%.5f,%.5f,%.6f,%.5f,%.5f,%.5f,%.5f,%.6f,%.5f,%.5f,%.5f\n",
      source.c_str(), scene, step.index, range, check.tread, check.on_tread,
      static_cast<int>(foothold.status), foothold.has_region, check.front_slack, check.back_slack,
      check.side_slack, check.nosing_error, step.nosing_stddev, check.back_error, step.back_stddev,
      step.back_at_border, step.run, step.run_stddev, check.start_side_error,
      step.start_side_stddev, step.start_side_at_border, check.end_side_error, step.end_side_stddev,
      step.end_side_at_border, step.visible_depth, step.tread_point_count, step.riser_point_count,
      step.has_tread, step.has_riser, step.nosing_from_line, static_cast<int>(step.source),
      step.rise, foothold.depth, foothold.width, check.start_side_slack, check.end_side_slack,
      riser_angle, 0.5 * (step.nosing_end - step.nosing_start).norm(), step.nosing_x, step.height,
      estimate.step_count, estimate.mean_run, estimate.mean_rise, step.rise_stddev, check.safe_area,
      sigma.nosing, sigma.back, sigma.start_side, sigma.end_side, sigma.yaw_rad, unchecked.depth,
      unchecked.width, step.overhang_spread);
}

}  // namespace eval
}  // namespace stairnet
