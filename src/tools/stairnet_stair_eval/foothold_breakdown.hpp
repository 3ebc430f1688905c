#pragma once

#include <cstdio>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "stairnet/geometry/edge_uncertainty.hpp"
#include "stairnet/geometry/footholds.hpp"
#include "stairnet/geometry/stair_estimate.hpp"
#include "stairnet/synth/scene_parameters.hpp"

namespace stairnet {
namespace eval {

// A step's foothold against the generator's true stair (stair frame). Slacks are how far the
// region's worst corner lies inside the true safe limit (the true edge moved in by the margin;
// negative: past it). Edge errors are how far the tread polygon's worst corner lies outside the
// true edge (positive: on the unsafe side), NaN where the estimate has no such edge (at the
// border, or the back edge hidden).
struct FootholdCheck {
  int tread = 0;          // the true tread (1-based) nearest the step's height, 0: none
  bool on_tread = false;  // every region corner within the height tolerance of that tread
  double front_slack = kNotEstimated, back_slack = kNotEstimated, side_slack = kNotEstimated;
  double start_side_slack = kNotEstimated, end_side_slack = kNotEstimated;
  // The true tread's area inside the margins (m^2; 0 without a true tread).
  double safe_area = 0.0;
  double nosing_error = kNotEstimated, back_error = kNotEstimated;
  double start_side_error = kNotEstimated, end_side_error = kNotEstimated;

  bool safe() const {
    return on_tread && front_slack >= 0.0 && back_slack >= 0.0 && side_slack >= 0.0;
  }
};

FootholdCheck checkFoothold(const Foothold& foothold, const StairStepEstimate& step,
                            const synth::StairShape& shape,
                            const Eigen::Isometry3d& stair_from_world, const FootholdParams& params,
                            double height_tolerance);

// Why usable regions are unsafe (a region counts under every constraint it breaks), and how the
// edges' errors compare with the sigmas the footholds used (edgeUncertainties), over every step
// matched to a true tread.
class FootholdBreakdown {
 public:
  explicit FootholdBreakdown(double sigma_k) : sigma_k_(sigma_k) {}
  void add(const FootholdCheck& check, const Foothold& foothold, const EdgeUncertainty& sigma);
  void print(const std::string& source) const;
  std::string json() const;

 private:
  struct EdgeStats {
    std::vector<double> errors, z;  // metres; error / sigma
    int beyond_k = 0;               // error > k sigma: the sigma widening does not cover it
  };
  static void addEdge(EdgeStats& stats, double error, double sigma, double k);
  double sigma_k_;
  int unsafe_ = 0, wrong_step_ = 0, front_ = 0, back_ = 0, side_ = 0;
  EdgeStats nosing_, back_edge_, sides_;
};

// One CSV row per estimated step (--foothold-breakdown FILE), for offline analysis.
void writeFootholdCsvHeader(std::FILE* file);
// camera: the camera's centre in the estimate's frame (for the step's range).
void writeFootholdCsvRow(std::FILE* file, const std::string& source, int scene,
                         const Eigen::Vector3d& camera, const StairEstimate& estimate,
                         const Foothold& foothold, const StairStepEstimate& step,
                         const FootholdCheck& check, const EdgeUncertainty& sigma,
                         const Foothold& unchecked);

}  // namespace eval
}  // namespace stairnet
