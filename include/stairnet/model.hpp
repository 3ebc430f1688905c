#pragma once

#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/dnn.hpp>

#include "stairnet/letterbox.hpp"
#include "stairnet/network_outputs.hpp"

namespace stairnet {

// Any problem with a model file: missing, unreadable, not ONNX, or not shaped like StairNetV3.
// The message names the file and, for shape problems, the tensor and the shape found.
class ModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Where OpenCV DNN runs the network. Names: cpu, cuda, cuda_fp16, openvino, vulkan.
enum class ComputeDevice { kCpu, kCuda, kCudaFp16, kOpenVino, kVulkan };
// Throws std::invalid_argument listing the valid names.
ComputeDevice parseComputeDevice(const std::string& name);
const char* computeDeviceName(ComputeDevice device);
// The devices that the running OpenCV build can use.
std::vector<ComputeDevice> availableComputeDevices();

struct ModelOptions {
  std::string path;
  std::string device = "cpu";
  // When the device is unavailable: false (default) is a ModelError; true falls back to cpu and
  // reports it through `warn`.
  bool allow_fallback_to_cpu = false;
  std::function<void(const std::string&)> warn;
};

struct ModelInfo {
  std::string path;
  ComputeDevice device = ComputeDevice::kCpu;
  int input_size = 0;
  int grid_rows = 0;
  int grid_cols = 0;
  // Width multiplier from the metadata; 0 when the file does not say.
  double width = 0.0;
  std::vector<std::string> class_names = {"background", "riser", "tread"};
  InputNormalization normalization;
  std::map<std::string, std::string> metadata;
};

// A StairNetV3 ONNX model run by OpenCV DNN. Input size and grid come from the file; the six
// outputs are checked at load time by one forward pass on a blank image.
class StairNetModel {
 public:
  explicit StairNetModel(const ModelOptions& options);

  const ModelInfo& info() const { return info_; }
  // blob: 1x3xSxS CV_32F from Preprocessor. Fills `outputs` (buffers reused between calls).
  void forward(const cv::Mat& blob, NetworkOutputs& outputs);

 private:
  void validateOutputs(const NetworkOutputs& outputs) const;

  cv::dnn::Net net_;
  ModelInfo info_;
  std::vector<cv::String> output_names_;
  std::vector<cv::Mat> raw_outputs_;
};

}  // namespace stairnet
