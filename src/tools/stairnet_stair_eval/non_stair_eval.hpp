#pragma once

// False stairs of stairnet_stair_eval: generated scenes without a stair (floors, ramps,
// furniture, walls, doorways; ground truth "no stair") and single steps or curbs (ground truth a
// one-step stair), scored for each surface source.

#include <array>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "source_tables.hpp"
#include "stairnet/geometry/stair_model_fusion.hpp"
#include "stairnet/pipeline.hpp"

namespace stairnet {
namespace eval {

// The network on a generated frame (BGR image, aligned depth); `observation` then points at
// the detection's clouds and lines.
void runNetwork(Pipeline& pipeline, const cv::Mat& bgr, const cv::Mat& depth,
                const PinholeIntrinsics& intrinsics, Detection& detection,
                StairObservation& observation);

// The estimate's direction, step count and each step's rise, run, width and surfaces.
std::string describeSteps(const StairEstimate& estimate);

struct NonStairResults {
  int non_stair_scenes = 0;
  int single_step_scenes = 0;
  // Per kEvaluatedSources entry.
  std::array<int, 3> false_stairs{};  // non-stair scenes with a stair of >= 1 step
  // The same per scene kind (synth::SceneKind: floor, ramp, furniture, wall, doorway).
  std::array<std::array<int, 6>, 3> false_stairs_by_kind{};
  std::array<int, 6> scenes_by_kind{};
  std::array<int, 3> false_drop_offs{};  // non-stair scenes with a drop-off
  std::array<int, 3> single_found{};     // single-step scenes with exactly one step
  std::array<bool, 3> evaluated{};       // network-dependent sources need the pipeline
  // Descending flights seen from 2-4 m back, frames with only the top edge visible: a drop-off
  // with its edge within 5 cm of the true top nosing. Frames that show no edge at all (the
  // camera pitched past it) are counted apart, not scored.
  int top_edge_scenes = 0;
  int no_edge_scenes = 0;
  std::array<int, 3> drop_offs_right{};
};

// Scenes i = 0..count-1 of stream 9 (non-stair), 10 (single steps) and 11 (descending views
// from far back, of which those showing only the top edge count) of `seed`. Without a
// pipeline the network is blind (its sources are then not evaluated; depth still is). Verbose:
// a line per false stair and per single step missed.
NonStairResults evaluateNonStairScenes(unsigned long long seed, int non_stair_count,
                                       int single_step_count, int top_edge_count,
                                       Pipeline* pipeline,
                                       std::vector<std::unique_ptr<StairModelFusion>>& fusions,
                                       bool verbose = false);

// "false stairs <source>: X % of N non-stair scenes" lines, and the single steps found.
void printNonStairResults(const NonStairResults& results);
// `"non_stair": {...}` (no trailing comma).
void writeNonStairJson(std::ostream& out, const NonStairResults& results);

}  // namespace eval
}  // namespace stairnet
