#include "stairnet/synth/color_sensor.hpp"

#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "stairnet/synth/seeded_random.hpp"

namespace stairnet {
namespace synth {

void ColorSensor::apply(cv::Mat& bgr, double blur_sigma, double noise_sigma, std::uint64_t seed) {
  if (bgr.type() != CV_8UC3) {
    throw std::invalid_argument("ColorSensor: image type " + cv::typeToString(bgr.type()) +
                                " is not CV_8UC3");
  }
  const cv::Mat* source = &bgr;
  if (blur_sigma > 0.0) {
    cv::GaussianBlur(bgr, blurred_, cv::Size(0, 0), blur_sigma, blur_sigma, cv::BORDER_REFLECT);
    source = &blurred_;
  }
  if (noise_sigma <= 0.0) {
    if (source != &bgr) source->copyTo(bgr);
    return;
  }
  PixelNoise noise(seed);
  const auto sigma = static_cast<float>(noise_sigma);
  for (int v = 0; v < bgr.rows; ++v) {
    const cv::Vec3b* in = source->ptr<cv::Vec3b>(v);
    cv::Vec3b* out = bgr.ptr<cv::Vec3b>(v);
    for (int u = 0; u < bgr.cols; ++u) {
      const std::uint64_t first = noise.next(), second = noise.next();
      const float n0 = PixelNoise::approxNormal(static_cast<std::uint32_t>(first));
      const float n1 = PixelNoise::approxNormal(static_cast<std::uint32_t>(first >> 32));
      const float n2 = PixelNoise::approxNormal(static_cast<std::uint32_t>(second));
      out[u] = cv::Vec3b(cv::saturate_cast<std::uint8_t>(in[u][0] + sigma * n0),
                         cv::saturate_cast<std::uint8_t>(in[u][1] + sigma * n1),
                         cv::saturate_cast<std::uint8_t>(in[u][2] + sigma * n2));
    }
  }
}

}  // namespace synth
}  // namespace stairnet
