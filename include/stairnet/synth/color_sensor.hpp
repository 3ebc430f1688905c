#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "stairnet/synth/scene_parameters.hpp"

namespace stairnet {
namespace synth {

// Camera imperfections on the rendered colour image: optical blur, then per-channel sensor
// noise. Deterministic for a given seed.
class ColorSensor {
 public:
  // bgr: CV_8UC3, modified in place. blur_sigma in pixels (0 = none), noise_sigma in 8-bit levels.
  void apply(cv::Mat& bgr, double blur_sigma, double noise_sigma, std::uint64_t seed);
  // Before apply: exposure, white balance, vignetting, then motion blur (CameraEffects). Does
  // nothing with the defaults.
  void applyBeforeNoise(cv::Mat& bgr, const CameraEffects& effects);
  // After apply: the JPEG round trip, when effects.jpeg_quality > 0.
  void applyAfterNoise(cv::Mat& bgr, const CameraEffects& effects);

 private:
  cv::Mat blurred_, gain_;
  std::vector<std::uint8_t> jpeg_;
};

}  // namespace synth
}  // namespace stairnet
