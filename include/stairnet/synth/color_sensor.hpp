#pragma once

#include <cstdint>

#include <opencv2/core.hpp>

namespace stairnet {
namespace synth {

// Camera imperfections on the rendered colour image: optical blur, then per-channel sensor
// noise. Deterministic for a given seed.
class ColorSensor {
 public:
  // bgr: CV_8UC3, modified in place. blur_sigma in pixels (0 = none), noise_sigma in 8-bit levels.
  void apply(cv::Mat& bgr, double blur_sigma, double noise_sigma, std::uint64_t seed);

 private:
  cv::Mat blurred_;
};

}  // namespace synth
}  // namespace stairnet
