#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace stairnet {
namespace synth {

// File output that fails loudly: each throws std::runtime_error naming the path.
void makeFolder(const std::string& path);
void writeImage(const std::string& path, const cv::Mat& image, const std::vector<int>& params = {});
void writeText(const std::string& path, const std::string& text);
// CV_32F metres -> 16-bit PNG in millimetres (0 stays 0 = invalid; clipped at 65.535 m).
void writeDepthMillimetres(const std::string& path, const cv::Mat& depth_metres);

}  // namespace synth
}  // namespace stairnet
