#include "stairnet/synth/output_files.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

namespace stairnet {
namespace synth {

void makeFolder(const std::string& path) {
  std::error_code error;
  std::filesystem::create_directories(path, error);
  if (error) throw std::runtime_error("cannot create folder " + path + ": " + error.message());
}

void writeImage(const std::string& path, const cv::Mat& image, const std::vector<int>& params) {
  bool written = false;
  try {
    written = cv::imwrite(path, image, params);
  } catch (const cv::Exception& e) {
    throw std::runtime_error("cannot write image " + path + ": " + e.what());
  }
  if (!written) throw std::runtime_error("cannot write image " + path);
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream file(path, std::ios::binary);
  file << text;
  if (!file.good()) throw std::runtime_error("cannot write file " + path);
}

void writeDepthMillimetres(const std::string& path, const cv::Mat& depth_metres) {
  if (depth_metres.type() != CV_32F) {
    throw std::invalid_argument("writeDepthMillimetres: depth for " + path + " is " +
                                cv::typeToString(depth_metres.type()) + ", not CV_32F metres");
  }
  cv::Mat millimetres;
  depth_metres.convertTo(millimetres, CV_16U, 1000.0);
  writeImage(path, millimetres);
}

}  // namespace synth
}  // namespace stairnet
