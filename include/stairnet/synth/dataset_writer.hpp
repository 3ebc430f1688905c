#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include "stairnet/letterbox.hpp"
#include "stairnet/synth/domain_randomization.hpp"
#include "stairnet/synth/frame_generator.hpp"

namespace stairnet {
namespace synth {

// Depth PNGs of the dataset layout are 8-bit: value = round(min(z, 6 m) / 6 m * 255), 0 where
// there is no depth and in the letterbox padding.
constexpr double kDatasetDepthRange = 6.0;

struct DatasetOptions {
  std::string out_dir;
  long long count = 0;
  std::uint64_t seed = 0;
  long long start_index = 0;  // first sample index (file name); lets several runs share a set
  int input_size = 512;       // side of the letter-boxed images
  cv::Size camera_size{640, 480};
  // depthes/ from the exact depth (default: the cleaner regression target) or the D435i-like
  // sensor depth.
  bool sensor_depth = false;
  int jpeg_quality = 95;
  // Domain randomization (none: the base sampler, the files are as they always were), and the
  // shares of samples without a stair (sampleNonStairScene: floors, ramps, furniture, walls,
  // doorways; labelled all background, no lines) and of single steps or curbs (a one-step
  // stair). Which sample is which depends only on (seed, index).
  std::optional<DomainRandomization> randomization;
  double negatives_fraction = 0.0;
  double single_step_fraction = 0.0;
};

// Writes samples in the public RGB-D stair dataset layout (docs/design.md §3):
//   images/NNNNNN.jpg        letter-boxed RGB, input_size^2
//   depthes/NNNNNN.png       8-bit normalized depth (see kDatasetDepthRange)
//   segmentation/NNNNNN.png  gray 0 background, 128 riser, 255 tread
//   labels/NNNNNN.txt        "cls x1 y1 x2 y2" per line, input pixels, left end first
// plus camera-resolution ground truth for evaluation:
//   ground_truth/NNNNNN.json (see ground_truth_json.hpp), gt_masks/NNNNNN.png (class ids
//   0/1/2), gt_steps/NNNNNN.png (step ids), gt_depth/NNNNNN.png (exact depth, 16-bit mm).
class DatasetWriter {
 public:
  explicit DatasetWriter(const DatasetOptions& options);  // creates the folders

  void writeSample(long long index, const SyntheticFrame& frame);

  // The letter-boxed images of a frame, as written (exposed for tests).
  void letterbox(const SyntheticFrame& frame, cv::Mat& image, cv::Mat& depth8,
                 cv::Mat& segmentation) const;
  const Letterbox& geometry() const { return letterbox_; }

  static std::string sampleName(long long index);  // zero-padded to 6 digits

 private:
  DatasetOptions options_;
  Letterbox letterbox_;
  mutable cv::Mat padded_, depth_metres_, gray_;
  cv::Mat image_, depth8_, segmentation_;
};

// The scene seed of dataset sample `index` (each sample reproducible on its own).
std::uint64_t datasetSampleSeed(std::uint64_t seed, long long index);

// The scene of dataset sample `index` and the seed of its sensor noise.
SceneParameters sampleDatasetScene(const DatasetOptions& options, long long index,
                                   std::uint64_t& noise_seed);

// Generates options.count samples from options.start_index on; `progress` (optional) is
// called after each sample with the number written.
void generateDataset(const DatasetOptions& options,
                     const std::function<void(long long)>& progress = {});

}  // namespace synth
}  // namespace stairnet
