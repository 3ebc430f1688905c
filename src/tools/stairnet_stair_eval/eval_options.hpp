#pragma once

// The command line of stairnet_stair_eval.

#include <string>

#include "stairnet/geometry/surface_source.hpp"

namespace stairnet {
namespace eval {

struct Options {
  int scenes = 200;
  unsigned long long seed = 1;
  std::string model;
  std::string device = "cpu";
  std::string json;
  std::string foothold_csv;  // one row per estimated step, every source scored
  int stride = 1;
  bool gt_lines = false;
  bool extend_flight = true;
  bool relabel_by_depth = true;
  // The surfaces of the network table (b); the per-source tables show all three.
  SurfaceSource surface_source = SurfaceSource::kNetwork;
  // Scenes without a stair (false stairs) and single steps (one-step stairs).
  int non_stair = 0;
  int single_steps = 0;
  int top_edge = 0;
  bool verbose = false;
  // Without --model: the depth source's table alone (its classifier needs no network).
  bool depth_only = false;
  int only = -1;  // evaluate just this scene index, printing every step
};

void usage();
// Throws std::invalid_argument naming the argument that is wrong.
Options parseOptions(int argc, char** argv);

}  // namespace eval
}  // namespace stairnet
