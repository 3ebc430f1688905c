// Riser/tread extraction side by side on the same generated D435i-like frames:
//   ours   the network's segmentation mapped back to the camera image and back-projected
//          (ClassMaskMapper + SurfaceCloudBuilder, what PostProcessor runs after the forward
//          pass), fed with a ground-truth-shaped segmentation and, when the demo model exists,
//          with the demo model's own segmentation;
//   PCL    what a user would pick instead: VoxelGrid, NormalEstimation, then iterative
//          normal-constrained RANSAC planes (SACSegmentationFromNormals), each plane classified
//          by its normal against gravity (tread: near horizontal, riser: near vertical).
// Time per frame, and per-point classification against the renderer's ground truth:
//   accuracy        3 classes (background, riser, tread) over every point of the method's cloud
//   stair_recall    ground-truth riser/tread points given their own class
//   stair_precision points labelled riser/tread that are that class in the ground truth
// Ours classifies the full-resolution cloud (every valid depth pixel); PCL classifies its
// voxel-grid points, whose ground truth is the majority class of the pixels in the voxel.
// Planes only know their orientation, so floors and landings count as treads and walls as
// risers: the gap in precision is the point of the comparison. The full cloud handed to PCL is
// built outside the timed region (a driver would publish it).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <pcl/features/normal_3d.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/pcl_config.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "stairnet/class_mask.hpp"
#include "stairnet/pipeline.hpp"
#include "stairnet/surface_cloud.hpp"
#include "stairnet/synth/frame_generator.hpp"

#include "demo_model.hpp"
#include "generated_stair_frames.hpp"

namespace stairnet {
namespace {

// pcl::index_t and pcl::Indices came with PCL 1.11; PCL 1.10 (ROS Noetic) indexes with int.
#if PCL_VERSION_COMPARE(>=, 1, 11, 0)
using PclIndex = pcl::index_t;
#else
using PclIndex = int;
#endif
using PclIndices = std::vector<PclIndex>;

constexpr int kScenes = 6;

// Both methods use the same depth range: 0.2-4 m, where a D435i's depth error stays below
// about 3 cm (sigma_z = 2 mm * z^2 in the generator's sensor model).
CloudParams benchCloudParams() {
  CloudParams params;
  params.min_depth = 0.2;
  params.max_depth = 4.0;
  return params;
}

// One generated frame with everything both methods need, built once.
struct BenchScene {
  cv::Mat bgr;
  cv::Mat depth_mm;  // D435i-like sensor depth, 0 = invalid
  cv::Mat truth;     // SurfaceClass per pixel
  PinholeIntrinsics intrinsics;
  Eigen::Vector3f up;  // gravity's opposite in the optical frame (from the renderer's pose)
  NetworkOutputs truth_outputs;  // segmentation logits shaped like the network's, from `truth`
  pcl::PointCloud<pcl::PointXYZ>::Ptr cloud;           // every valid depth pixel, in range
  pcl::PointCloud<pcl::PointXYZL>::Ptr labeled_cloud;  // the same, label = ground truth
};

void buildFullClouds(BenchScene& scene, const CloudParams& range) {
  scene.cloud.reset(new pcl::PointCloud<pcl::PointXYZ>);
  scene.labeled_cloud.reset(new pcl::PointCloud<pcl::PointXYZL>);
  const PinholeIntrinsics& k = scene.intrinsics;
  for (int v = 0; v < scene.depth_mm.rows; ++v) {
    const std::uint16_t* depth = scene.depth_mm.ptr<std::uint16_t>(v);
    const uchar* truth = scene.truth.ptr<uchar>(v);
    for (int u = 0; u < scene.depth_mm.cols; ++u) {
      const double z = depth[u] * 1e-3;
      if (depth[u] == 0 || z < range.min_depth || z > range.max_depth) continue;
      pcl::PointXYZL point;
      point.x = static_cast<float>((u - k.cx) / k.fx * z);
      point.y = static_cast<float>((v - k.cy) / k.fy * z);
      point.z = static_cast<float>(z);
      point.label = truth[u];
      scene.labeled_cloud->push_back(point);
      scene.cloud->push_back(pcl::PointXYZ(point.x, point.y, point.z));
    }
  }
}

// The shared benchmark frames (bench/generated_stair_frames.hpp), with their clouds.
const std::vector<BenchScene>& benchScenes() {
  static const std::vector<BenchScene> scenes = [] {
    std::vector<BenchScene> result;
    for (const synth::SyntheticFrame& frame : bench::stairFrames(kScenes)) {
      BenchScene scene;
      scene.bgr = frame.bgr;
      scene.depth_mm = frame.depth_mm;
      scene.truth = frame.class_mask;
      scene.intrinsics = frame.view.intrinsics;
      scene.up = (frame.world_from_camera.linear().transpose() * Eigen::Vector3d::UnitZ())
                     .cast<float>()
                     .normalized();
      bench::truthShapedOutputs(frame, scene.truth_outputs);
      buildFullClouds(scene, benchCloudParams());
      result.push_back(std::move(scene));
    }
    return result;
  }();
  return scenes;
}

// Per-point agreement with the ground truth, summed over frames.
struct PointScore {
  double points = 0, correct = 0;
  double truth_stair = 0, truth_stair_correct = 0;
  double labelled_stair = 0;

  void add(int truth, int predicted) {
    points += 1;
    correct += truth == predicted;
    const bool truth_is_stair = truth == kRiser || truth == kTread;
    truth_stair += truth_is_stair;
    truth_stair_correct += truth_is_stair && truth == predicted;
    labelled_stair += predicted == kRiser || predicted == kTread;
  }
  void report(benchmark::State& state, int frames) const {
    state.counters["accuracy"] = 100.0 * correct / points;
    state.counters["stair_recall"] = 100.0 * truth_stair_correct / truth_stair;
    state.counters["stair_precision"] =
        labelled_stair > 0 ? 100.0 * truth_stair_correct / labelled_stair : 0.0;
    state.counters["points_per_frame"] = points / frames;
  }
};

// --- ours ----------------------------------------------------------------------------------

// Labels every full-cloud pixel by the clouds it ended up in (so the score checks the
// builder's output, not just the mask).
void scoreClouds(const BenchScene& scene, const SurfaceClouds& clouds, const CloudParams& range,
                 PointScore& score) {
  cv::Mat predicted(scene.truth.size(), CV_8U, cv::Scalar(kBackground));
  for (const cv::Point& p : clouds.riser_pixels) predicted.at<uchar>(p) = kRiser;
  for (const cv::Point& p : clouds.tread_pixels) predicted.at<uchar>(p) = kTread;
  for (int v = 0; v < scene.depth_mm.rows; ++v) {
    const std::uint16_t* depth = scene.depth_mm.ptr<std::uint16_t>(v);
    for (int u = 0; u < scene.depth_mm.cols; ++u) {
      const double z = depth[u] * 1e-3;
      if (depth[u] == 0 || z < range.min_depth || z > range.max_depth) continue;
      score.add(scene.truth.at<uchar>(v, u), predicted.at<uchar>(v, u));
    }
  }
}

// Times mask mapping + both clouds per frame from the given segmentation outputs.
void runOurs(benchmark::State& state, const std::vector<const NetworkOutputs*>& outputs) {
  const std::vector<BenchScene>& scenes = benchScenes();
  std::vector<Letterbox> letterboxes;
  for (const NetworkOutputs* out : outputs)
    letterboxes.emplace_back(bench::kBenchImageSize, out->inputSize());
  ClassMaskMapper mapper;
  SurfaceCloudBuilder builder(benchCloudParams());
  cv::Mat mask;
  SurfaceClouds clouds;
  PointScore score;
  for (size_t i = 0; i < scenes.size(); ++i) {
    mapper.run(*outputs[i], letterboxes[i], mask);
    builder.build(mask, scenes[i].depth_mm, scenes[i].intrinsics, scenes[i].bgr, ColorOrder::kBGR,
                  clouds);
    scoreClouds(scenes[i], clouds, builder.params(), score);
  }
  size_t frame = 0;
  for (auto _ : state) {
    const size_t i = frame++ % scenes.size();
    mapper.run(*outputs[i], letterboxes[i], mask);
    builder.build(mask, scenes[i].depth_mm, scenes[i].intrinsics, scenes[i].bgr, ColorOrder::kBGR,
                  clouds);
    benchmark::DoNotOptimize(clouds.tread.points.data());
  }
  score.report(state, static_cast<int>(scenes.size()));
}

void BM_SurfaceExtraction_Ours_TruthMask(benchmark::State& state) {
  std::vector<const NetworkOutputs*> outputs;
  for (const BenchScene& scene : benchScenes()) outputs.push_back(&scene.truth_outputs);
  runOurs(state, outputs);
  state.SetLabel("mask mapping + riser/tread clouds, ground-truth-shaped segmentation");
}
BENCHMARK(BM_SurfaceExtraction_Ours_TruthMask)->Unit(benchmark::kMillisecond);

// The demo model's segmentation for every scene (one forward pass each, outside the timing).
struct ModelSegmentations {
  std::vector<NetworkOutputs> outputs;
  double mean_forward_ms = 0.0;
  int input_size = 0;
  std::string error;
};

const ModelSegmentations& demoModelSegmentations() {
  static const ModelSegmentations result = [] {
    ModelSegmentations r;
    try {
      PipelineConfig config;
      config.model.path = bench::demoModelPath();
      Pipeline pipeline(config);
      r.input_size = pipeline.modelInfo().input_size;
      Detection detection;
      for (const BenchScene& scene : benchScenes()) {
        FrameInput frame;
        frame.image = scene.bgr;
        frame.order = ColorOrder::kBGR;
        pipeline.process(frame, detection);
        r.mean_forward_ms += detection.timings.inference_ms / kScenes;
        const NetworkOutputs& out = pipeline.lastOutputs();
        NetworkOutputs copy;
        copy.allocate(out.inputSize(), out.gridRows(), out.gridCols());
        out.segmentation.copyTo(copy.segmentation);
        r.outputs.push_back(std::move(copy));
      }
    } catch (const std::exception& error) {
      r.error = error.what();
    }
    return r;
  }();
  return result;
}

void BM_SurfaceExtraction_Ours_DemoModel(benchmark::State& state) {
  const ModelSegmentations& model = demoModelSegmentations();
  if (!model.error.empty()) {
    state.SkipWithError(("demo model unavailable: " + model.error).c_str());
    for (auto _ : state) {
    }
    return;
  }
  std::vector<const NetworkOutputs*> outputs;
  for (const NetworkOutputs& out : model.outputs) outputs.push_back(&out);
  runOurs(state, outputs);
  state.counters["forward_ms"] = model.mean_forward_ms;
  state.counters["input_size"] = model.input_size;
  state.SetLabel(
      "mask mapping + riser/tread clouds, demo model segmentation (forward pass "
      "excluded, see forward_ms)");
}
BENCHMARK(BM_SurfaceExtraction_Ours_DemoModel)->Unit(benchmark::kMillisecond);

// --- PCL ------------------------------------------------------------------------------------

// Settings a user would start from for a D435i at 0.5-4 m (PCL tutorials' values, scaled to a
// 2 cm voxel): ~20 neighbours per normal, 2 cm inlier band (D435i noise is ~1.8 cm at 3 m).
struct PlanePipelineParams {
  float leaf_size = 0.02f;
  double normal_radius = 0.05;
  double distance_threshold = 0.02;
  double normal_distance_weight = 0.1;
  int max_iterations = 200;
  int max_planes = 12;
  int min_plane_points = 80;  // voxel points
  double stop_remaining_fraction = 0.1;
  double tread_max_tilt_deg = 20.0;  // normal within this of "up": tread
  double riser_min_tilt_deg = 70.0;  // normal at least this far from "up": riser
};

// VoxelGrid -> NormalEstimation -> iterative SACSegmentationFromNormals (normal plane, RANSAC)
// over the points not yet explained, each plane labelled by its normal. Keeps every buffer.
template <typename PointT>
class PclPlanePipeline {
 public:
  using Cloud = pcl::PointCloud<PointT>;

  explicit PclPlanePipeline(PlanePipelineParams params = {}) : params_(params) {
    tree_.reset(new pcl::search::KdTree<PointT>);
    normals_.reset(new pcl::PointCloud<pcl::Normal>);
    downsampled_.reset(new Cloud);
    remaining_.reset(new PclIndices);
    segmentation_.setOptimizeCoefficients(true);
    segmentation_.setModelType(pcl::SACMODEL_NORMAL_PLANE);
    segmentation_.setMethodType(pcl::SAC_RANSAC);
    segmentation_.setNormalDistanceWeight(params.normal_distance_weight);
    segmentation_.setMaxIterations(params.max_iterations);
    segmentation_.setDistanceThreshold(params.distance_threshold);
  }

  // labels: one SurfaceClass per downsampled point. Returns the number of planes found.
  int run(const typename Cloud::ConstPtr& cloud, const Eigen::Vector3f& up,
          std::vector<std::uint8_t>& labels) {
    voxel_grid_.setInputCloud(cloud);
    voxel_grid_.setLeafSize(params_.leaf_size, params_.leaf_size, params_.leaf_size);
    voxel_grid_.filter(*downsampled_);

    // The filter refills the same cloud object, and Feature only rebuilds its search tree when
    // the cloud pointer changes: without this the normals would come from the previous frame's
    // tree.
    tree_->setInputCloud(downsampled_);
    normal_estimation_.setInputCloud(downsampled_);
    normal_estimation_.setSearchMethod(tree_);
    normal_estimation_.setRadiusSearch(params_.normal_radius);
    normal_estimation_.compute(*normals_);

    labels.assign(downsampled_->size(), kBackground);
    remaining_->clear();
    for (size_t i = 0; i < normals_->size(); ++i) {
      const pcl::Normal& n = (*normals_)[i];
      if (std::isfinite(n.normal_x) && std::isfinite(n.normal_y) && std::isfinite(n.normal_z)) {
        remaining_->push_back(static_cast<PclIndex>(i));
      }
    }
    const double stop_below = params_.stop_remaining_fraction * remaining_->size();
    const double tread_cos = std::cos(params_.tread_max_tilt_deg * M_PI / 180.0);
    const double riser_cos = std::cos(params_.riser_min_tilt_deg * M_PI / 180.0);
    segmentation_.setInputCloud(downsampled_);
    segmentation_.setInputNormals(normals_);
    int planes = 0;
    while (planes < params_.max_planes && remaining_->size() > stop_below &&
           static_cast<int>(remaining_->size()) >= params_.min_plane_points) {
      segmentation_.setIndices(remaining_);
      segmentation_.segment(inliers_, coefficients_);
      if (static_cast<int>(inliers_.indices.size()) < params_.min_plane_points) break;
      ++planes;
      const Eigen::Vector3f normal(coefficients_.values[0], coefficients_.values[1],
                                   coefficients_.values[2]);
      const double cos_tilt = std::abs(normal.normalized().dot(up));
      const std::uint8_t label = cos_tilt >= tread_cos   ? std::uint8_t{kTread}
                                 : cos_tilt <= riser_cos ? std::uint8_t{kRiser}
                                                         : std::uint8_t{kBackground};
      // Inliers leave the pool.
      std::vector<bool>& taken = taken_;
      taken.assign(downsampled_->size(), false);
      for (const PclIndex i : inliers_.indices) {
        taken[static_cast<size_t>(i)] = true;
        labels[static_cast<size_t>(i)] = label;
      }
      size_t kept = 0;
      for (const PclIndex i : *remaining_) {
        if (!taken[static_cast<size_t>(i)]) (*remaining_)[kept++] = i;
      }
      remaining_->resize(kept);
    }
    return planes;
  }

  const Cloud& downsampled() const { return *downsampled_; }

 private:
  PlanePipelineParams params_;
  pcl::VoxelGrid<PointT> voxel_grid_;
  pcl::NormalEstimation<PointT, pcl::Normal> normal_estimation_;
  pcl::SACSegmentationFromNormals<PointT, pcl::Normal> segmentation_;
  typename pcl::search::KdTree<PointT>::Ptr tree_;
  typename Cloud::Ptr downsampled_;
  pcl::PointCloud<pcl::Normal>::Ptr normals_;
  pcl::IndicesPtr remaining_;
  pcl::PointIndices inliers_;
  pcl::ModelCoefficients coefficients_;
  std::vector<bool> taken_;
};

// Accuracy of the PCL pipeline: the same pipeline on the labelled copy of each cloud (the label
// only rides along: VoxelGrid gives each voxel its points' majority label). Computed once, not
// per repetition: a frame takes seconds.
struct PclAccuracy {
  PointScore score;
  double planes_found = 0;
};

const PclAccuracy& pclAccuracy() {
  static const PclAccuracy accuracy = [] {
    PclAccuracy result;
    PclPlanePipeline<pcl::PointXYZL> labelled;
    std::vector<std::uint8_t> labels;
    for (const BenchScene& scene : benchScenes()) {
      result.planes_found += labelled.run(scene.labeled_cloud, scene.up, labels);
      const auto& points = labelled.downsampled();
      for (size_t i = 0; i < points.size(); ++i) {
        result.score.add(static_cast<int>(points[i].label), labels[i]);
      }
    }
    return result;
  }();
  return accuracy;
}

// A frame takes longer than the minimum benchmark time, so each repetition is one frame; the
// frame index lives across repetitions, so that the six repetitions time the six scenes once
// each and the median is over scenes.
void BM_SurfaceExtraction_PclRansacPlanes(benchmark::State& state) {
  const std::vector<BenchScene>& scenes = benchScenes();
  const PclAccuracy& accuracy = pclAccuracy();
  static PclPlanePipeline<pcl::PointXYZ> pipeline;
  static size_t frame = 0;
  std::vector<std::uint8_t> labels;
  for (auto _ : state) {
    const BenchScene& scene = scenes[frame++ % scenes.size()];
    benchmark::DoNotOptimize(pipeline.run(scene.cloud, scene.up, labels));
  }
  accuracy.score.report(state, static_cast<int>(scenes.size()));
  state.counters["planes_per_frame"] = accuracy.planes_found / scenes.size();
  double full_points = 0;
  for (const BenchScene& scene : scenes) full_points += scene.cloud->size();
  state.counters["input_points_per_frame"] = full_points / scenes.size();
  state.SetLabel("VoxelGrid 2 cm + NormalEstimation r 5 cm + iterative RANSAC normal planes");
}
BENCHMARK(BM_SurfaceExtraction_PclRansacPlanes)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(kScenes)
    ->Iterations(1);

}  // namespace
}  // namespace stairnet
