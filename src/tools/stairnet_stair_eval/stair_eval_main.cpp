// stairnet_stair_eval: accuracy of the 3D stair model on generated scenes with exact ground
// truth (`make eval`). For each scene the geometry runs on (a) the ground-truth class mask with
// the generator's D435i-like noisy depth and, with --model, (b) the network's own mask and lines
// (stairnet::StairPerception, as the node runs it). Prints errors by distance bin; --json
// writes them too.

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "accuracy_tables.hpp"
#include "eval_options.hpp"
#include "eval_statistics.hpp"
#include "foothold_scoring.hpp"
#include "frame_scoring.hpp"
#include "non_stair_eval.hpp"
#include "scene_dump.hpp"
#include "source_tables.hpp"
#include "stairnet/geometry/stair_model_fusion.hpp"
#include "stairnet/stair_perception.hpp"
#include "stairnet/stopwatch.hpp"
#include "stairnet/surface_cloud.hpp"
#include "stairnet/synth/frame_generator.hpp"
#include "stairnet/synth/scene_parameters.hpp"
#include "stairnet/synth/seeded_random.hpp"
#include "stairnet/synth/visible_lines.hpp"

namespace stairnet {
namespace {

using eval::Options;

bool fileExists(const std::string& path) { return std::ifstream(path).good(); }

// The chain as the node runs it, without the tracker (every scene is a new stair); the clouds
// are filtered so that both the masks' and the filtered clouds can be scored.
StairPerceptionParams perceptionParams(const Options& options, SurfaceSource source) {
  StairPerceptionParams params;
  params.post.cloud.stride = options.stride;
  params.post.cloud.with_color = false;
  params.model.extend_flight = options.extend_flight;
  params.model.relabel_by_depth = options.relabel_by_depth;
  params.model.surface_source = source;
  params.filter_clouds = true;
  params.track = false;
  return params;
}

// Every scene of the run: (a) the ground-truth masks, (b) the network, and the per-source
// studies on the network's outputs; then the tables, the false stairs and the JSON.
class StairEvaluation {
 public:
  explicit StairEvaluation(const Options& options)
      : options_(options),
        intrinsics_(synth::d435iColorIntrinsics({640, 480})),
        ground_truth_(perceptionParams(options, SurfaceSource::kNetwork)) {
    ground_truth_params_ = ground_truth_.params();
    for (const SurfaceSource source : eval::kEvaluatedSources) {
      source_fusions_.push_back(
          std::make_unique<StairModelFusion>(perceptionParams(options, source).model));
    }
    if (!options.foothold_csv.empty()) {
      foothold_csv_.reset(std::fopen(options.foothold_csv.c_str(), "w"));
      if (!foothold_csv_) throw std::runtime_error("cannot write " + options.foothold_csv);
      eval::writeFootholdCsvHeader(foothold_csv_.get());
    }
    if (options.model.empty()) return;
    if (!fileExists(options.model)) {
      std::printf("model %s not found: skipping the network evaluation\n", options.model.c_str());
      return;
    }
    ModelOptions model;
    model.path = options.model;
    model.device = options.device;
    network_ =
        std::make_unique<StairPerception>(model, perceptionParams(options, options.surface_source));
  }

  void scene(int index) {
    const std::uint64_t seed = synth::deriveSeed(options_.seed, static_cast<std::uint64_t>(index));
    generator_.generate(seed, intrinsics_, frame_);
    const Truth truth = eval::groundTruth(frame_, ground_truth_params_.model.min_surface_pixels);
    pose_.target_from_camera = frame_.world_from_camera;
    pose_.gravity = -Eigen::Vector3d::UnitZ();
    input_.image = frame_.bgr;
    input_.order = ColorOrder::kBGR;
    input_.depth = frame_.depth_mm;
    input_.depth_intrinsics = intrinsics_;
    groundTruthMasks(index, seed, truth);
    if (network_) {
      networkMasks(index, seed, truth);
    } else if (options_.depth_only) {
      depthSource(truth);
    }
  }

  int report();

 private:
  // (a) Ground-truth masks, noisy depth.
  void groundTruthMasks(int index, std::uint64_t seed, const Truth& truth) {
    SurfaceCloudBuilder(ground_truth_params_.post.cloud)
        .build(frame_.class_mask, frame_.depth_mm, intrinsics_, cv::Mat(), ColorOrder::kBGR,
               truth_detection_.clouds);
    truth_detection_.lines.clear();
    if (options_.gt_lines) truth_detection_.lines = synth::asStairLines(frame_.lines);
    const FrameResult& r = ground_truth_.processDetection(truth_detection_, input_, pose_);
    eval::FrameResult result = eval::compare(frame_, truth, r.stair, r.timings.stair_model_ms);
    result.seed = seed;
    gt_results_.push_back(result);
    gt_footholds_.add(frame_, intrinsics_, r.stair, index, foothold_csv_.get(), "masks");
    if (options_.verbose) {
      std::printf(
          "scene %3d seed %llu %s d %.2f vis %d -> det %d steps %d dir %s rise %.1f run %.1f "
          "width %.1f mm nosing %.1f mm yaw %.2f\n",
          index, static_cast<unsigned long long>(seed), result.gt_ascending ? "asc " : "desc",
          result.distance, result.gt_visible_steps, result.detected, result.steps,
          stairDirectionName(r.stair.direction), 1e3 * result.rise_error, 1e3 * result.run_error,
          1e3 * result.width_error, 1e3 * result.nosing_error, result.yaw_error_deg);
      std::printf("          masks :: %s\n", eval::describeSteps(r.stair).c_str());
    }
    if (options_.only >= 0) {
      dumpScene(frame_, truth, r.stair, ground_truth_.stairModel().networkEstimator());
    }
  }

  // (b) The network, and every surface source from the same network outputs, then with the
  // network blind.
  void networkMasks(int index, std::uint64_t seed, const Truth& truth) {
    const FrameResult& r = network_->process(input_, pose_);
    StairObservation observation;
    observation.clouds = &r.detection.clouds;
    observation.lines = &r.detection.lines;
    observation.intrinsics = intrinsics_;
    observation.line_image_size = frame_.bgr.size();
    observation.target_from_camera = frame_.world_from_camera;
    observation.gravity = *pose_.gravity;
    observation.depth = &frame_.depth_mm;
    StairEstimate estimate;
    for (std::size_t s = 0; s < source_fusions_.size(); ++s) {
      Stopwatch source_watch;
      source_fusions_[s]->estimate(observation, estimate);
      sources_.seen[s].push_back(eval::compare(frame_, truth, estimate, source_watch.lap()));
      if (eval::kEvaluatedSources[s] == SurfaceSource::kFused) {
        fused_footholds_.add(frame_, intrinsics_, estimate, index, foothold_csv_.get(), "fused");
      }
      if (options_.verbose) {
        const eval::FrameResult& seen = sources_.seen[s].back();
        std::printf("          source %s: det %d steps %d of %d dir %s :: %s | %s\n",
                    surfaceSourceName(eval::kEvaluatedSources[s]), seen.detected, seen.steps,
                    seen.gt_visible_steps, stairDirectionName(estimate.direction),
                    eval::describeSteps(estimate).c_str(),
                    eval::stepMatches(frame_, truth, estimate).c_str());
        if (eval::kEvaluatedSources[s] == SurfaceSource::kFused) {
          const StairEstimate& inner = source_fusions_[s]->depthEstimate();
          std::printf("          fused's depth: steps %d dir %s :: %s | %s\n", inner.step_count,
                      stairDirectionName(inner.direction), eval::describeSteps(inner).c_str(),
                      eval::stepMatches(frame_, truth, inner).c_str());
        }
      }
      StairObservation blind = observation;
      blind.clouds = &blind_clouds_;
      blind.lines = nullptr;
      source_fusions_[s]->estimate(blind, estimate);
      sources_.blind[s].push_back(eval::compare(frame_, truth, estimate, 0.0));
    }
    eval::FrameResult net = eval::compare(frame_, truth, r.stair, r.timings.stair_model_ms);
    mask_precision_.add(r.detection.clouds, frame_.class_mask);
    eval::CloudPrecision frame_precision;
    frame_precision.add(r.clouds(), frame_.class_mask);
    filtered_precision_ += frame_precision;
    net.seed = seed;
    net_results_.push_back(net);
    net_footholds_.add(frame_, intrinsics_, r.stair, index, foothold_csv_.get(), "network");
    if (options_.only >= 0) {
      dumpNetworkViews(frame_, r.detection, r.clouds());
      dumpScene(frame_, truth, r.stair, network_->stairModel().networkEstimator());
    }
    if (options_.verbose) {
      std::printf(
          "          network: det %d steps %d (near %d of %d) dir %s rise %.1f run %.1f mm "
          "nosing %.1f mm | tread points %lld on tread %.1f %% background %lld | %s\n",
          net.detected, net.steps, net.near_steps, net.gt_near_steps,
          stairDirectionName(r.stair.direction), 1e3 * net.rise_error, 1e3 * net.run_error,
          1e3 * net.nosing_error, frame_precision.total[1], frame_precision.percent(1),
          frame_precision.on_background[1], eval::stepMatches(frame_, truth, r.stair).c_str());
    }
  }

  // The depth source alone, as its row of the per-source tables with the network blind.
  void depthSource(const Truth& truth) {
    StairObservation observation;
    observation.clouds = &blind_clouds_;
    observation.intrinsics = intrinsics_;
    observation.line_image_size = frame_.bgr.size();
    observation.target_from_camera = frame_.world_from_camera;
    observation.gravity = *pose_.gravity;
    observation.depth = &frame_.depth_mm;
    for (std::size_t s = 0; s < source_fusions_.size(); ++s) {
      if (eval::kEvaluatedSources[s] != SurfaceSource::kDepth) continue;
      StairEstimate estimate;
      source_fusions_[s]->estimate(observation, estimate);
      sources_.seen[s].push_back(eval::compare(frame_, truth, estimate, 0.0));
      sources_.blind[s].push_back(sources_.seen[s].back());
      if (options_.verbose) {
        const eval::FrameResult& seen = sources_.seen[s].back();
        std::printf("          source depth: det %d steps %d of %d dir %s :: %s | %s\n",
                    seen.detected, seen.steps, seen.gt_visible_steps,
                    stairDirectionName(estimate.direction), eval::describeSteps(estimate).c_str(),
                    eval::stepMatches(frame_, truth, estimate).c_str());
      }
    }
  }

  void printCloudPrecision() const;
  void writeJsonReport(const std::vector<eval::Row>& gt_rows,
                       const std::vector<eval::Row>& net_rows,
                       const std::array<std::vector<eval::Row>, 3>& source_rows,
                       const eval::NonStairResults& non_stair) const;

  const Options options_;
  const PinholeIntrinsics intrinsics_;
  synth::FrameGenerator generator_;
  synth::SyntheticFrame frame_;
  FrameInput input_;
  FramePose pose_;
  StairPerception ground_truth_;
  StairPerceptionParams ground_truth_params_;
  Detection truth_detection_;
  std::unique_ptr<StairPerception> network_;
  // One fusion per evaluated source for the per-source tables.
  std::vector<std::unique_ptr<StairModelFusion>> source_fusions_;
  const SurfaceClouds blind_clouds_;
  std::vector<eval::FrameResult> gt_results_, net_results_;
  eval::SourceResults sources_;
  // Footholds per source, at the targets' 0.5-3 m.
  // fused: the per-source study's fused surfaces (network masks and depth labels).
  eval::FootholdScorer gt_footholds_, net_footholds_, fused_footholds_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> foothold_csv_{nullptr, &std::fclose};
  // The network's clouds as the node publishes them: the masks' points, and with ~filter_clouds
  // those on the estimated stair's surfaces.
  eval::CloudPrecision mask_precision_, filtered_precision_;
};

void StairEvaluation::printCloudPrecision() const {
  const eval::CloudPrecision& mask = mask_precision_;
  const eval::CloudPrecision& filtered = filtered_precision_;
  std::printf(
      "cloud points on ground-truth pixels of their class (all frames): masks riser %.1f %% "
      "tread %.1f %%; filtered to the stair (~filter_clouds) riser %.1f %% tread %.1f %% "
      "(off the stair: riser %.1f %% tread %.1f %%; keeps riser %.1f %% tread %.1f %% of the "
      "masks' right points)\n",
      mask.percent(0), mask.percent(1), filtered.percent(0), filtered.percent(1),
      100.0 * filtered.on_background[0] / std::max(1LL, filtered.total[0]),
      100.0 * filtered.on_background[1] / std::max(1LL, filtered.total[1]),
      100.0 * filtered.on_truth[0] / std::max(1LL, mask.on_truth[0]),
      100.0 * filtered.on_truth[1] / std::max(1LL, mask.on_truth[1]));
}

void StairEvaluation::writeJsonReport(const std::vector<eval::Row>& gt_rows,
                                      const std::vector<eval::Row>& net_rows,
                                      const std::array<std::vector<eval::Row>, 3>& source_rows,
                                      const eval::NonStairResults& non_stair) const {
  std::ofstream out(options_.json);
  if (!out) throw std::runtime_error("cannot write " + options_.json);
  out << "{\n  \"scenes\": " << options_.scenes << ",\n  \"seed\": " << options_.seed
      << ",\n  \"stride\": " << options_.stride << ",\n";
  eval::writeJson(out, "ground_truth_masks", gt_rows, false);
  if (network_) {
    eval::writeJson(out, "network", net_rows, false);
    eval::writeSourceJson(out, source_rows);
    out << ",\n";
  }
  eval::writeNonStairJson(out, non_stair);
  out << ",\n  \"footholds\": {\"ground_truth_masks\": " << gt_footholds_.json();
  if (network_) {
    out << ", \"network\": " << net_footholds_.json() << ", \"fused\": " << fused_footholds_.json();
  }
  out << "}\n}\n";
}

int StairEvaluation::report() {
  std::printf("stairnet_stair_eval: %d scenes, seed %llu, stride %d\n", options_.scenes,
              options_.seed, options_.stride);
  std::vector<eval::Row> gt_rows, net_rows;
  eval::printRows("(a) ground-truth masks + noisy depth" +
                      std::string(options_.gt_lines ? " + ground-truth lines" : ""),
                  gt_results_, gt_rows);
  bool pass = eval::checkTargets(gt_rows[eval::reportBins().size()], false);
  if (network_) {
    eval::printRows("(b) network masks and lines (" + options_.model + "), surface source " +
                        surfaceSourceName(options_.surface_source),
                    net_results_, net_rows);
    pass = eval::checkTargets(net_rows[eval::reportBins().size()], true) && pass;
    printCloudPrecision();
  }
  // Footholds per source; reported, not (yet) part of the exit status.
  eval::reportFootholds({{"ground-truth-masks", &gt_footholds_, 70.0},
                         {"network", network_ ? &net_footholds_ : nullptr, 50.0},
                         {"fused", network_ ? &fused_footholds_ : nullptr, 50.0}},
                        true);
  std::array<std::vector<eval::Row>, 3> source_rows;
  if (network_ || options_.depth_only) source_rows = eval::printSourceTables(sources_);
  const eval::NonStairResults non_stair =
      options_.only >= 0
          ? eval::NonStairResults()
          : eval::evaluateNonStairScenes(
                options_.seed, options_.non_stair, options_.single_steps, options_.top_edge,
                network_ ? network_->pipeline() : nullptr, source_fusions_, options_.verbose);
  eval::printNonStairResults(non_stair);
  if (!options_.json.empty()) writeJsonReport(gt_rows, net_rows, source_rows, non_stair);
  return pass ? 0 : 2;
}

int run(const Options& options) {
  StairEvaluation evaluation(options);
  for (int i = 0; i < options.scenes; ++i) {
    if (options.only < 0 || i == options.only) evaluation.scene(i);
  }
  return evaluation.report();
}

}  // namespace
}  // namespace stairnet

int main(int argc, char** argv) {
  try {
    return stairnet::run(stairnet::eval::parseOptions(argc, argv));
  } catch (const std::exception& error) {
    std::cerr << "stairnet_stair_eval: " << error.what() << "\n";
    stairnet::eval::usage();
    return 1;
  }
}
