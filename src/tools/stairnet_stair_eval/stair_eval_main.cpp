// stairnet_stair_eval: accuracy of the 3D stair model on generated scenes with exact ground
// truth (`make eval`). For each scene the geometry runs on (a) the ground-truth class mask with
// the generator's D435i-like noisy depth and, with --model, (b) the network's own mask and lines
// (stairnet::Pipeline). Prints errors by distance bin; --json writes them too.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "eval_statistics.hpp"
#include "foothold_scoring.hpp"
#include "non_stair_eval.hpp"
#include "scene_dump.hpp"
#include "source_tables.hpp"
#include "stairnet/geometry/stair_model.hpp"
#include "stairnet/geometry/stair_model_fusion.hpp"
#include "stairnet/geometry/stair_surface_filter.hpp"
#include "stairnet/pipeline.hpp"
#include "stairnet/stopwatch.hpp"
#include "stairnet/surface_cloud.hpp"
#include "stairnet/synth/frame_generator.hpp"
#include "stairnet/synth/scene_parameters.hpp"
#include "stairnet/synth/seeded_random.hpp"
#include "stairnet/synth/visible_lines.hpp"
#include "stairnet/synth/visible_steps.hpp"

namespace stairnet {
namespace {

struct Options {
  int scenes = 200;
  unsigned long long seed = 1;
  std::string model;
  std::string device = "cpu";
  std::string json;
  std::string foothold_csv;  // one row per estimated step, both sources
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
  int only = -1;  // evaluate just this scene index, printing every step
};

void usage() {
  std::cerr
      << "usage: stairnet_stair_eval [--scenes N] [--seed S] [--model FILE.onnx] [--device D]\n"
         "                           [--stride K] [--gt-lines] [--no-extension] [--no-relabel]\n"
         "                           [--surface-source fused|network|depth] [--non-stair N]\n"
         "                           [--single-steps N] [--top-edge N] [--json OUT]\n"
         "                           [--foothold-breakdown CSV] [--verbose]\n"
         "  --scenes N   generated scenes (default 200)\n"
         "  --seed S     base seed; scene i uses deriveSeed(S, i) (default 1)\n"
         "  --model F    also evaluate the network's masks and lines (skipped if F is absent)\n"
         "  --stride K   cloud pixel stride (default 1)\n"
         "  --gt-lines   give the ground-truth nosing lines to the geometry in the mask run\n"
         "  --no-extension  without the flight extension (StairModelParams::extend_flight)\n"
         "  --no-relabel    without the depth-based class correction (relabel_by_depth)\n"
         "  --surface-source S  surfaces of the network table (b) (default network)\n"
         "  --non-stair N     scenes without a stair for the false stairs (make eval: 200)\n"
         "  --single-steps N  single steps and curbs, one-step stairs (make eval: 50)\n"
         "  --top-edge N      descending views from 2-4 m, drop-offs (make eval: 100)\n"
         "  --json OUT   write the rows as JSON\n"
         "  --foothold-breakdown CSV  one row per estimated step at 0.5-3 m: its foothold against\n"
         "               the true tread (slacks, edge errors and sigmas)\n";
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--scenes") {
      o.scenes = std::stoi(value());
    } else if (arg == "--seed") {
      o.seed = std::stoull(value());
    } else if (arg == "--model") {
      o.model = value();
    } else if (arg == "--device") {
      o.device = value();
    } else if (arg == "--json") {
      o.json = value();
    } else if (arg == "--foothold-breakdown") {
      o.foothold_csv = value();
    } else if (arg == "--stride") {
      o.stride = std::stoi(value());
    } else if (arg == "--gt-lines") {
      o.gt_lines = true;
    } else if (arg == "--no-extension") {
      o.extend_flight = false;
    } else if (arg == "--no-relabel") {
      o.relabel_by_depth = false;
    } else if (arg == "--surface-source") {
      const std::string name = value();
      if (!parseSurfaceSource(name, o.surface_source)) {
        throw std::invalid_argument("--surface-source must be fused, network or depth, not " +
                                    name);
      }
    } else if (arg == "--non-stair") {
      o.non_stair = std::stoi(value());
    } else if (arg == "--single-steps") {
      o.single_steps = std::stoi(value());
    } else if (arg == "--top-edge") {
      o.top_edge = std::stoi(value());
    } else if (arg == "--verbose") {
      o.verbose = true;
    } else if (arg == "--only") {
      o.only = std::stoi(value());
      o.verbose = true;
    } else if (arg == "--help" || arg == "-h") {
      usage();
      std::exit(0);
    } else {
      throw std::invalid_argument("unknown argument " + arg);
    }
  }
  if (o.scenes < 1) throw std::invalid_argument("--scenes must be at least 1");
  if (o.stride < 1) throw std::invalid_argument("--stride must be at least 1");
  return o;
}

// Truth of one frame: scene_dump.hpp.

// Distance from p to the segment ab.
double segmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                       const Eigen::Vector3d& b) {
  const Eigen::Vector3d ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-12), 0.0, 1.0);
  return (a + t * ab - p).norm();
}

// The true step an estimated step lies on: the nearest nosing in stair-frame x and z, when
// within max_error (metres); 0 when none.
int matchStep(const synth::SyntheticFrame& frame, const Truth& truth, const StairStepEstimate& step,
              double max_error) {
  const synth::StairLayout layout(frame.geometry.shape);
  const Eigen::Vector3d nosing =
      truth.stair_from_world * (0.5 * (step.nosing_start + step.nosing_end));
  int best = 0;
  for (int k = 1; k <= frame.geometry.shape.step_count; ++k) {
    const double e = std::hypot(nosing.x() - layout.nosingX(k), nosing.z() - layout.treadHeight(k));
    if (e < max_error) {
      max_error = e;
      best = k;
    }
  }
  return best;
}

// Visible steps: synth::visibleSteps.
Truth groundTruth(const synth::SyntheticFrame& frame, int min_pixels) {
  Truth truth;
  truth.stair_from_world = frame.geometry.world_from_stair.inverse();
  const int steps = frame.geometry.shape.step_count;
  const synth::StairLayout layout(frame.geometry.shape);
  const Eigen::Vector3d camera = frame.world_from_camera.translation();
  truth.nosing_distance.assign(static_cast<std::size_t>(steps) + 1, NAN);
  for (int k = 1; k <= steps; ++k) {
    const Eigen::Vector3d a =
        frame.geometry.world_from_stair *
        Eigen::Vector3d(layout.nosingX(k), -layout.halfWidth(), layout.treadHeight(k));
    const Eigen::Vector3d b =
        frame.geometry.world_from_stair *
        Eigen::Vector3d(layout.nosingX(k), layout.halfWidth(), layout.treadHeight(k));
    truth.nosing_distance[static_cast<std::size_t>(k)] = segmentDistance(camera, a, b);
  }
  truth.visible = synth::visibleSteps(frame, min_pixels);
  for (int k : truth.visible) {
    if (truth.nosing_distance[static_cast<std::size_t>(k)] <= eval::kNearRange) ++truth.near_steps;
  }
  return truth;
}

eval::FrameResult compare(const synth::SyntheticFrame& frame, const Truth& truth,
                          const StairEstimate& estimate, double geometry_ms) {
  eval::FrameResult r;
  const synth::StairShape& shape = frame.geometry.shape;
  r.distance = frame.parameters.camera.distance;
  r.gt_ascending = frame.geometry.direction == synth::StairDirection::kAscending;
  r.gt_visible_steps = static_cast<int>(truth.visible.size());
  r.detected = estimate.detected;
  r.steps = estimate.step_count;
  // Near count: an estimated step on a true one takes that step's distance (a nosing placed a
  // few centimetres off must not move a step across the range's edge), others their own.
  r.gt_near_steps = truth.near_steps;
  for (const StairStepEstimate& step : estimate.steps) {
    const int k = matchStep(frame, truth, step, 0.5 * std::min(shape.rise, shape.run));
    const double distance = k > 0 ? truth.nosing_distance[static_cast<std::size_t>(k)]
                                  : segmentDistance(frame.world_from_camera.translation(),
                                                    step.nosing_start, step.nosing_end);
    if (distance <= eval::kNearRange) ++r.near_steps;
  }
  r.geometry_ms = geometry_ms;
  r.direction_right = estimate.direction ==
                      (r.gt_ascending ? StairDirection::kAscending : StairDirection::kDescending);
  r.rise_error = std::abs(estimate.mean_rise - shape.rise);
  r.run_error = std::abs(estimate.mean_run - shape.run);
  r.width_error = std::abs(estimate.width - shape.width);
  // Origin against the nearest true nosing (stair-frame x and z; the lateral centre depends on
  // how much of the width is in view).
  const Eigen::Vector3d origin = truth.stair_from_world * estimate.stair_pose.translation();
  const synth::StairLayout layout(shape);
  r.nosing_error = NAN;
  for (int k = 1; k <= shape.step_count; ++k) {
    const double e = std::hypot(origin.x() - layout.nosingX(k), origin.z() - layout.treadHeight(k));
    if (!(e >= r.nosing_error)) r.nosing_error = e;
  }
  const Eigen::Vector3d climb = truth.stair_from_world.linear() * estimate.climbDirection();
  r.yaw_error_deg = std::abs(std::atan2(climb.y(), climb.x())) * 180.0 / M_PI;
  return r;
}

// Which true steps the estimate's steps lie on (nearest nosing in x and z; "?" when none is
// within 5 cm), beside the visible ones: shows whether a count is off at an end or inside.
std::string stepMatches(const synth::SyntheticFrame& frame, const Truth& truth,
                        const StairEstimate& estimate) {
  std::string text = "visible";
  for (int k : truth.visible) text += " " + std::to_string(k);
  text += " | found";
  for (const StairStepEstimate& step : estimate.steps) {
    const int k = matchStep(frame, truth, step, 0.05);
    text += k > 0 ? " " + std::to_string(k) : " ?";
  }
  return text;
}

// Published cloud points on ground-truth pixels of their class, per class.
struct CloudPrecision {
  long long on_truth[2] = {0, 0};
  long long on_background[2] = {0, 0};  // ... on no stair surface (floor, walls)
  long long total[2] = {0, 0};

  void add(const SurfaceClouds& clouds, const cv::Mat& truth_mask) {
    const auto count = [&](const std::vector<cv::Point>& pixels, SurfaceClass surface, int slot) {
      for (const cv::Point& p : pixels) {
        const std::uint8_t truth = truth_mask.at<std::uint8_t>(p);
        on_truth[slot] += truth == surface;
        on_background[slot] += truth != kRiser && truth != kTread;
      }
      total[slot] += static_cast<long long>(pixels.size());
    };
    count(clouds.riser_pixels, kRiser, 0);
    count(clouds.tread_pixels, kTread, 1);
  }
  CloudPrecision& operator+=(const CloudPrecision& other) {
    for (int slot = 0; slot < 2; ++slot) {
      on_truth[slot] += other.on_truth[slot];
      on_background[slot] += other.on_background[slot];
      total[slot] += other.total[slot];
    }
    return *this;
  }
  double percent(int slot) const {
    return total[slot] > 0 ? 100.0 * static_cast<double>(on_truth[slot]) / total[slot] : NAN;
  }
};

void printRows(const std::string& title, const std::vector<eval::FrameResult>& frames,
               std::vector<eval::Row>& rows) {
  rows.clear();
  for (const eval::DistanceBin& bin : eval::reportBins()) {
    rows.push_back(eval::makeRow(bin.label(), frames, bin.low, bin.high));
  }
  rows.push_back(eval::makeRow("0.5-3.0 m", frames, 0.5, 3.0));
  rows.push_back(eval::makeRow("all", frames, 0.0, 1e9));
  std::printf("\n%s\n", title.c_str());
  // Detection rate: frames with at least two visible steps (one lone surface is no stair);
  // count exact among those; errors and direction over the detected frames.
  std::printf("%-10s %6s %6s %6s | %-13s | %-13s | %-13s | %6s | %-13s | %6s | %-6s %-6s | %5s\n",
              "distance", "frames", ">=2vis", "detect", "rise mm", "run mm", "width mm", "count",
              "count <= 3 m", "dir", "nosing", "yaw", "ms");
  std::printf("%-10s %6s %6s %6s | %-13s | %-13s | %-13s | %6s | %-13s | %6s | %-6s %-6s | %5s\n",
              "", "", "steps", "%", "med / p95", "med / p95", "med / p95", "exact%",
              "frames exact%", "right%", "med mm", "med deg", "mean");
  const auto percent = [](int a, int b) { return b > 0 ? 100.0 * a / b : NAN; };
  for (const eval::Row& row : rows) {
    std::printf(
        "%-10s %6d %6d %5.1f%% | %5.1f / %5.1f | %5.1f / %5.1f | %5.1f / %5.1f | %5.1f%% | "
        "%5d %5.1f%% | %5.1f%% | %6.1f %6.2f | %5.2f\n",
        row.label.c_str(), row.frames, row.multi_step, percent(row.detected_multi, row.multi_step),
        1e3 * row.rise.median, 1e3 * row.rise.p95, 1e3 * row.run.median, 1e3 * row.run.p95,
        1e3 * row.width.median, 1e3 * row.width.p95, percent(row.count_exact, row.multi_step),
        row.near_multi, percent(row.near_count_exact, row.near_multi),
        percent(row.direction_right, row.detected), 1e3 * row.nosing.median, row.yaw.median,
        row.mean_geometry_ms);
  }
}

// The 3D stair model's targets on the 0.5-3 m row.
bool checkTargets(const eval::Row& row, bool network) {
  const double rise_median = network ? 0.015 : 0.005;
  const double rise_p95 = network ? INFINITY : 0.015;
  bool pass = row.rise.median <= rise_median && row.run.median <= rise_median &&
              row.rise.p95 <= rise_p95 && row.run.p95 <= rise_p95;
  std::printf("targets 0.5-3 m: rise/run median <= %.0f mm%s", 1e3 * rise_median,
              network ? "" : ", 95th <= 15 mm");
  if (network) {
    const double count =
        row.multi_step > 0 ? static_cast<double>(row.count_exact) / row.multi_step : 0;
    const double direction =
        row.detected > 0 ? static_cast<double>(row.direction_right) / row.detected : 0;
    pass = pass && count >= 0.90 && direction >= 0.98;
    std::printf(", step count exact >= 90 %%, direction >= 98 %%");
  }
  std::printf(": %s\n", pass ? "PASS" : "FAIL");
  return pass;
}

void writeJson(std::ostream& out, const std::string& name, const std::vector<eval::Row>& rows,
               bool last) {
  const auto number = [](double v) {
    if (!std::isfinite(v)) return std::string("null");
    char text[32];
    std::snprintf(text, sizeof(text), "%.6g", v);
    return std::string(text);
  };
  const auto summary = [&](const eval::Summary& s) {
    return "{\"count\": " + std::to_string(s.count) + ", \"median\": " + number(s.median) +
           ", \"p95\": " + number(s.p95) + "}";
  };
  out << "  \"" << name << "\": [\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const eval::Row& r = rows[i];
    out << "    {\"distance\": \"" << r.label << "\", \"frames\": " << r.frames
        << ", \"with_visible_steps\": " << r.with_steps << ", \"detected\": " << r.detected
        << ", \"multi_step_frames\": " << r.multi_step
        << ", \"detected_multi_step\": " << r.detected_multi
        << ", \"step_count_exact\": " << r.count_exact
        << ", \"near_multi_step_frames\": " << r.near_multi
        << ", \"near_step_count_exact\": " << r.near_count_exact
        << ", \"direction_right\": " << r.direction_right
        << ", \"rise_error_m\": " << summary(r.rise) << ", \"run_error_m\": " << summary(r.run)
        << ", \"width_error_m\": " << summary(r.width)
        << ", \"nosing_error_m\": " << summary(r.nosing)
        << ", \"yaw_error_deg\": " << summary(r.yaw)
        << ", \"mean_geometry_ms\": " << number(r.mean_geometry_ms) << "}"
        << (i + 1 < rows.size() ? "," : "") << "\n";
  }
  out << "  ]" << (last ? "" : ",") << "\n";
}

bool fileExists(const std::string& path) { return std::ifstream(path).good(); }

int run(const Options& options) {
  const PinholeIntrinsics intrinsics = synth::d435iColorIntrinsics({640, 480});
  synth::FrameGenerator generator;
  synth::SyntheticFrame frame;
  CloudParams cloud_params;
  cloud_params.stride = options.stride;
  cloud_params.with_color = false;
  const SurfaceCloudBuilder cloud_builder(cloud_params);
  StairModelParams model_params;
  model_params.extend_flight = options.extend_flight;
  model_params.relabel_by_depth = options.relabel_by_depth;
  StairModelEstimator estimator(model_params);
  // Table (b)'s surfaces, and one fusion per evaluated source for the per-source tables.
  StairModelParams table_params = model_params;
  table_params.surface_source = options.surface_source;
  StairModelFusion table_fusion(table_params);
  std::vector<std::unique_ptr<StairModelFusion>> source_fusions;
  for (const SurfaceSource source : eval::kEvaluatedSources) {
    StairModelParams params = model_params;
    params.surface_source = source;
    source_fusions.push_back(std::make_unique<StairModelFusion>(params));
  }
  eval::SourceResults source_results;
  const SurfaceClouds blind_clouds;
  const int min_pixels = estimator.params().min_surface_pixels;

  std::unique_ptr<Pipeline> pipeline;
  if (!options.model.empty()) {
    if (fileExists(options.model)) {
      PipelineConfig config;
      config.model.path = options.model;
      config.model.device = options.device;
      config.post.cloud = cloud_params;
      pipeline = std::make_unique<Pipeline>(config);
    } else {
      std::printf("model %s not found: skipping the network evaluation\n", options.model.c_str());
    }
  }

  std::vector<eval::FrameResult> gt_results, net_results;
  // Footholds per source, at the targets' 0.5-3 m.
  eval::FootholdScorer gt_footholds, net_footholds;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> foothold_csv(nullptr, &std::fclose);
  if (!options.foothold_csv.empty()) {
    foothold_csv.reset(std::fopen(options.foothold_csv.c_str(), "w"));
    if (!foothold_csv) throw std::runtime_error("cannot write " + options.foothold_csv);
    eval::writeFootholdCsvHeader(foothold_csv.get());
  }
  // The network's clouds as the node publishes them: the masks' points, and with ~filter_clouds
  // those on the estimated stair's surfaces.
  CloudPrecision mask_precision, filtered_precision;
  StairSurfaceFilter surface_filter;
  SurfaceClouds filtered_clouds;
  SurfaceClouds clouds;
  StairEstimate estimate;
  std::vector<StairLine> lines;
  Detection detection;
  for (int i = 0; i < options.scenes; ++i) {
    if (options.only >= 0 && i != options.only) continue;
    const std::uint64_t seed = synth::deriveSeed(options.seed, static_cast<std::uint64_t>(i));
    generator.generate(seed, intrinsics, frame);
    const Truth truth = groundTruth(frame, min_pixels);

    StairObservation observation;
    observation.intrinsics = intrinsics;
    observation.target_from_camera = frame.world_from_camera;
    observation.gravity = -Eigen::Vector3d::UnitZ();
    observation.gravity_aligned = true;
    observation.depth = &frame.depth_mm;

    // (a) Ground-truth masks, noisy depth.
    cloud_builder.build(frame.class_mask, frame.depth_mm, intrinsics, cv::Mat(), ColorOrder::kBGR,
                        clouds);
    lines = synth::asStairLines(frame.lines);
    observation.clouds = &clouds;
    observation.lines = options.gt_lines ? &lines : nullptr;
    Stopwatch watch;
    estimator.estimate(observation, estimate);
    eval::FrameResult result = compare(frame, truth, estimate, watch.lap());
    result.seed = seed;
    gt_results.push_back(result);
    gt_footholds.add(frame, estimate, i, foothold_csv.get(), "masks");
    if (options.verbose) {
      std::printf(
          "scene %3d seed %llu %s d %.2f vis %d -> det %d steps %d dir %s rise %.1f run %.1f "
          "width %.1f mm nosing %.1f mm yaw %.2f\n",
          i, static_cast<unsigned long long>(seed), result.gt_ascending ? "asc " : "desc",
          result.distance, result.gt_visible_steps, result.detected, result.steps,
          stairDirectionName(estimate.direction), 1e3 * result.rise_error, 1e3 * result.run_error,
          1e3 * result.width_error, 1e3 * result.nosing_error, result.yaw_error_deg);
    }
    if (options.only >= 0) dumpScene(frame, truth, estimate, estimator);

    // (b) The network.
    if (pipeline) {
      eval::runNetwork(*pipeline, frame.bgr, frame.depth_mm, intrinsics, detection, observation);
      // Every source from the same network outputs, then with the network blind.
      for (std::size_t s = 0; s < source_fusions.size(); ++s) {
        Stopwatch source_watch;
        source_fusions[s]->estimate(observation, estimate);
        source_results.seen[s].push_back(compare(frame, truth, estimate, source_watch.lap()));
        StairObservation blind = observation;
        blind.clouds = &blind_clouds;
        blind.lines = nullptr;
        source_fusions[s]->estimate(blind, estimate);
        source_results.blind[s].push_back(compare(frame, truth, estimate, 0.0));
      }
      Stopwatch net_watch;
      table_fusion.estimate(observation, estimate);
      eval::FrameResult net = compare(frame, truth, estimate, net_watch.lap());
      mask_precision.add(detection.clouds, frame.class_mask);
      filtered_clouds = detection.clouds;
      surface_filter.apply(estimate, frame.world_from_camera, filtered_clouds);
      CloudPrecision frame_precision;
      frame_precision.add(filtered_clouds, frame.class_mask);
      filtered_precision += frame_precision;
      net.seed = seed;
      net_results.push_back(net);
      net_footholds.add(frame, estimate, i, foothold_csv.get(), "network");
      if (options.only >= 0) {
        cv::Mat overlay = frame.bgr.clone();
        overlay.setTo(cv::Scalar(0, 0, 255), detection.class_mask == kRiser);
        overlay.setTo(cv::Scalar(255, 0, 0), detection.class_mask == kTread);
        cv::addWeighted(frame.bgr, 0.5, overlay, 0.5, 0.0, overlay);
        for (const StairLine& line : detection.lines) {
          cv::line(
              overlay, line.start, line.end,
              line.type == LineType::kConvex ? cv::Scalar(255, 255, 0) : cv::Scalar(0, 255, 255),
              2);
        }
        cv::imwrite("/tmp/stair_eval_network.png", overlay);
        cv::Mat depth_view;
        frame.depth_mm.convertTo(depth_view, CV_8U, 255.0 / 4000.0);
        cv::imwrite("/tmp/stair_eval_depth.png", depth_view);
        // Filtered points: tread blue, riser red; on a pixel of another class white / green.
        cv::Mat filtered_view(frame.bgr.size(), CV_8UC3, cv::Scalar(0, 0, 0));
        for (const cv::Point& p : filtered_clouds.tread_pixels) {
          const bool right = frame.class_mask.at<std::uint8_t>(p) == kTread;
          filtered_view.at<cv::Vec3b>(p) = right ? cv::Vec3b(255, 0, 0) : cv::Vec3b(255, 255, 255);
        }
        for (const cv::Point& p : filtered_clouds.riser_pixels) {
          const bool right = frame.class_mask.at<std::uint8_t>(p) == kRiser;
          filtered_view.at<cv::Vec3b>(p) = right ? cv::Vec3b(0, 0, 255) : cv::Vec3b(0, 255, 0);
        }
        cv::imwrite("/tmp/stair_eval_filtered.png", filtered_view);
        dumpScene(frame, truth, estimate, table_fusion.networkEstimator());
      }
      if (options.verbose) {
        std::printf(
            "          network: det %d steps %d (near %d of %d) dir %s rise %.1f run %.1f mm "
            "nosing %.1f mm | tread points %lld on tread %.1f %% background %lld | %s\n",
            net.detected, net.steps, net.near_steps, net.gt_near_steps,
            stairDirectionName(estimate.direction), 1e3 * net.rise_error, 1e3 * net.run_error,
            1e3 * net.nosing_error, frame_precision.total[1], frame_precision.percent(1),
            frame_precision.on_background[1], stepMatches(frame, truth, estimate).c_str());
      }
    }
  }

  std::printf("stairnet_stair_eval: %d scenes, seed %llu, stride %d\n", options.scenes,
              options.seed, options.stride);
  std::vector<eval::Row> gt_rows, net_rows;
  printRows("(a) ground-truth masks + noisy depth" +
                std::string(options.gt_lines ? " + ground-truth lines" : ""),
            gt_results, gt_rows);
  bool pass = checkTargets(gt_rows[eval::reportBins().size()], false);
  if (pipeline) {
    printRows("(b) network masks and lines (" + options.model + "), surface source " +
                  surfaceSourceName(options.surface_source),
              net_results, net_rows);
    pass = checkTargets(net_rows[eval::reportBins().size()], true) && pass;
    std::printf(
        "cloud points on ground-truth pixels of their class (all frames): masks riser %.1f %% "
        "tread %.1f %%; filtered to the stair (~filter_clouds) riser %.1f %% tread %.1f %% "
        "(off the stair: riser %.1f %% tread %.1f %%; keeps riser %.1f %% tread %.1f %% of the "
        "masks' right points)\n",
        mask_precision.percent(0), mask_precision.percent(1), filtered_precision.percent(0),
        filtered_precision.percent(1),
        100.0 * filtered_precision.on_background[0] / std::max(1LL, filtered_precision.total[0]),
        100.0 * filtered_precision.on_background[1] / std::max(1LL, filtered_precision.total[1]),
        100.0 * filtered_precision.on_truth[0] / std::max(1LL, mask_precision.on_truth[0]),
        100.0 * filtered_precision.on_truth[1] / std::max(1LL, mask_precision.on_truth[1]));
  }
  // Footholds per source; reported, not (yet) part of the exit status.
  eval::reportFootholds({{"ground-truth-masks", &gt_footholds, 70.0},
                         {"network", pipeline ? &net_footholds : nullptr, 50.0}},
                        true);
  std::array<std::vector<eval::Row>, 3> source_rows;
  if (pipeline) source_rows = eval::printSourceTables(source_results);
  const eval::NonStairResults non_stair =
      options.only >= 0
          ? eval::NonStairResults()
          : eval::evaluateNonStairScenes(options.seed, options.non_stair, options.single_steps,
                                         options.top_edge, pipeline.get(), source_fusions);
  eval::printNonStairResults(non_stair);
  if (!options.json.empty()) {
    std::ofstream out(options.json);
    if (!out) throw std::runtime_error("cannot write " + options.json);
    out << "{\n  \"scenes\": " << options.scenes << ",\n  \"seed\": " << options.seed
        << ",\n  \"stride\": " << options.stride << ",\n";
    writeJson(out, "ground_truth_masks", gt_rows, false);
    if (pipeline) {
      writeJson(out, "network", net_rows, false);
      eval::writeSourceJson(out, source_rows);
      out << ",\n";
    }
    eval::writeNonStairJson(out, non_stair);
    out << ",\n  \"footholds\": {\"ground_truth_masks\": " << gt_footholds.json();
    if (pipeline) out << ", \"network\": " << net_footholds.json();
    out << "}\n}\n";
  }
  return pass ? 0 : 2;
}

}  // namespace
}  // namespace stairnet

int main(int argc, char** argv) {
  try {
    return stairnet::run(stairnet::parse(argc, argv));
  } catch (const std::exception& error) {
    std::cerr << "stairnet_stair_eval: " << error.what() << "\n";
    stairnet::usage();
    return 1;
  }
}
