#include "stairnet/synth/dataset_writer.hpp"

#include <cstdio>
#include <stdexcept>
#include <utility>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stairnet/nearest_resize.hpp"
#include "stairnet/synth/ground_truth_json.hpp"
#include "stairnet/synth/non_stair_scenes.hpp"
#include "stairnet/synth/output_files.hpp"
#include "stairnet/synth/scene_sampler.hpp"
#include "stairnet/synth/seeded_random.hpp"

namespace stairnet {
namespace synth {

namespace {
const char* const kFolders[] = {"images",       "depthes",  "segmentation", "labels",
                                "ground_truth", "gt_masks", "gt_steps",     "gt_depth"};
}  // namespace

DatasetWriter::DatasetWriter(const DatasetOptions& options)
    : options_(options), letterbox_(options.camera_size, options.input_size) {
  if (options.out_dir.empty()) throw std::invalid_argument("DatasetWriter: no output folder");
  for (const char* folder : kFolders) makeFolder(options.out_dir + "/" + folder);
}

std::string DatasetWriter::sampleName(long long index) {
  char name[32];
  std::snprintf(name, sizeof(name), "%06lld", index);
  return name;
}

void DatasetWriter::letterbox(const SyntheticFrame& frame, cv::Mat& image, cv::Mat& depth8,
                              cv::Mat& segmentation) const {
  if (frame.bgr.size() != letterbox_.imageSize()) {
    throw std::invalid_argument("DatasetWriter: frame is " + std::to_string(frame.bgr.cols) + "x" +
                                std::to_string(frame.bgr.rows) + ", the dataset's camera is " +
                                std::to_string(letterbox_.imageSize().width) + "x" +
                                std::to_string(letterbox_.imageSize().height));
  }
  const cv::Point pad = letterbox_.padding();
  const int side = letterbox_.paddedSide();
  const cv::Size input(letterbox_.inputSize(), letterbox_.inputSize());
  const int bottom = side - frame.bgr.rows - pad.y, right = side - frame.bgr.cols - pad.x;
  const int shrink = letterbox_.inputSize() < side ? cv::INTER_AREA : cv::INTER_LINEAR;

  cv::copyMakeBorder(frame.bgr, padded_, pad.y, bottom, pad.x, right, cv::BORDER_CONSTANT, 0);
  cv::resize(padded_, image, input, 0, 0, shrink);

  // Depth in metres (0 = none), then normalized to 8 bits.
  if (options_.sensor_depth) {
    frame.depth_mm.convertTo(depth_metres_, CV_32F, 0.001);
  } else {
    frame.clean_depth.copyTo(depth_metres_);
  }
  cv::min(depth_metres_, kDatasetDepthRange, depth_metres_);
  cv::copyMakeBorder(depth_metres_, padded_, pad.y, bottom, pad.x, right, cv::BORDER_CONSTANT, 0);
  // Sensor depth has holes (0): nearest neighbour keeps them from blending into valid depth.
  // (resizeNearestExact samples at pixel centres, like INTER_AREA; INTER_NEAREST does not.)
  if (options_.sensor_depth) {
    resizeNearestExact(padded_, depth_metres_, input);
  } else {
    cv::resize(padded_, depth_metres_, input, 0, 0, shrink);
  }
  depth_metres_.convertTo(depth8, CV_8U, 255.0 / kDatasetDepthRange);

  static const std::uint8_t kGray[3] = {0, 128, 255};
  gray_.create(frame.class_mask.size(), CV_8U);
  for (int v = 0; v < gray_.rows; ++v) {
    const std::uint8_t* classes = frame.class_mask.ptr<std::uint8_t>(v);
    std::uint8_t* out = gray_.ptr<std::uint8_t>(v);
    for (int u = 0; u < gray_.cols; ++u) out[u] = kGray[classes[u] < 3 ? classes[u] : 0];
  }
  cv::copyMakeBorder(gray_, padded_, pad.y, bottom, pad.x, right, cv::BORDER_CONSTANT, 0);
  resizeNearestExact(padded_, segmentation, input);
}

void DatasetWriter::writeSample(long long index, const SyntheticFrame& frame) {
  const std::string name = sampleName(index);
  const std::string& root = options_.out_dir;
  letterbox(frame, image_, depth8_, segmentation_);
  writeImage(root + "/images/" + name + ".jpg", image_,
             {cv::IMWRITE_JPEG_QUALITY, options_.jpeg_quality});
  writeImage(root + "/depthes/" + name + ".png", depth8_);
  writeImage(root + "/segmentation/" + name + ".png", segmentation_);

  std::string labels;
  char row[128];
  for (const GroundTruthLine& line : frame.lines) {
    cv::Point2f a = letterbox_.imageToInput(line.line.start);
    cv::Point2f b = letterbox_.imageToInput(line.line.end);
    if (a.x > b.x || (a.x == b.x && a.y > b.y)) std::swap(a, b);
    std::snprintf(row, sizeof(row), "%d %.2f %.2f %.2f %.2f\n", static_cast<int>(line.line.type),
                  a.x, a.y, b.x, b.y);
    labels += row;
  }
  writeText(root + "/labels/" + name + ".txt", labels);

  writeImage(root + "/gt_masks/" + name + ".png", frame.class_mask);
  writeImage(root + "/gt_steps/" + name + ".png", frame.step_mask);
  writeDepthMillimetres(root + "/gt_depth/" + name + ".png", frame.clean_depth);

  FrameRecord record;
  record.index = index;
  record.letterbox = &letterbox_;
  record.files = {{"image", "images/" + name + ".jpg"},
                  {"depth", "depthes/" + name + ".png"},
                  {"segmentation", "segmentation/" + name + ".png"},
                  {"labels", "labels/" + name + ".txt"},
                  {"class_mask", "gt_masks/" + name + ".png"},
                  {"step_mask", "gt_steps/" + name + ".png"},
                  {"clean_depth_mm", "gt_depth/" + name + ".png"}};
  writeText(root + "/ground_truth/" + name + ".json", frameGroundTruthJson(frame, record));
}

std::uint64_t datasetSampleSeed(std::uint64_t seed, long long index) {
  return deriveSeed(seed, static_cast<std::uint64_t>(index), 7);
}

SceneParameters sampleDatasetScene(const DatasetOptions& options, long long index,
                                   std::uint64_t& noise_seed) {
  const std::uint64_t seed = datasetSampleSeed(options.seed, index);
  noise_seed = deriveSeed(seed, 0, 2);
  const PinholeIntrinsics intrinsics = d435iColorIntrinsics(options.camera_size);
  const double pick = SeededRandom(deriveSeed(seed, 0, 41)).uniform01();
  const bool negative = pick < options.negatives_fraction;
  const bool single_step =
      !negative && pick < options.negatives_fraction + options.single_step_fraction;
  if (!options.randomization) {
    if (negative) return sampleNonStairScene(seed, intrinsics);
    if (single_step) return sampleSingleStepScene(seed, intrinsics);
    return sampleScene(seed, intrinsics);
  }
  const DomainRandomization& style = *options.randomization;
  if (single_step) return sampleRandomizedScene(seed, intrinsics, style, singleStepRanges());
  if (!negative) return sampleRandomizedScene(seed, intrinsics, style);
  SceneParameters scene = sampleNonStairScene(seed, intrinsics);
  SeededRandom random(deriveSeed(seed, 0, 32));
  PosePreset preset = drawPosePreset(random, style);
  // No flight to look down from: the top-landing preset becomes the legged robot's.
  if (preset == PosePreset::kTopLanding) preset = PosePreset::kLeggedRobot;
  randomizeLook(random, style, preset, scene);
  return scene;
}

void generateDataset(const DatasetOptions& options,
                     const std::function<void(long long)>& progress) {
  DatasetWriter writer(options);
  FrameGenerator generator;
  SyntheticFrame frame;
  for (long long i = 0; i < options.count; ++i) {
    const long long index = options.start_index + i;
    std::uint64_t noise_seed = 0;
    const SceneParameters scene = sampleDatasetScene(options, index, noise_seed);
    generator.generate(scene, noise_seed, frame);
    writer.writeSample(index, frame);
    if (progress) progress(i + 1);
  }
}

}  // namespace synth
}  // namespace stairnet
