#include "stairnet/synth/color_sensor.hpp"

#include <cmath>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>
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

void ColorSensor::applyBeforeNoise(cv::Mat& bgr, const CameraEffects& effects) {
  const cv::Vec3f gains = effects.white_balance * static_cast<float>(effects.exposure);
  if (gains != cv::Vec3f(1.0f, 1.0f, 1.0f) || effects.vignetting > 0.0) {
    // One gain image: white balance and exposure, times 1 - vignetting * (r / r_corner)^2.
    gain_.create(bgr.size(), CV_32FC3);
    const float cx = 0.5f * static_cast<float>(bgr.cols - 1);
    const float cy = 0.5f * static_cast<float>(bgr.rows - 1);
    const float inv_corner = 1.0f / (cx * cx + cy * cy);
    const auto vignetting = static_cast<float>(effects.vignetting);
    for (int v = 0; v < bgr.rows; ++v) {
      cv::Vec3f* row = gain_.ptr<cv::Vec3f>(v);
      const float dy = static_cast<float>(v) - cy;
      for (int u = 0; u < bgr.cols; ++u) {
        const float dx = static_cast<float>(u) - cx;
        row[u] = gains * (1.0f - vignetting * (dx * dx + dy * dy) * inv_corner);
      }
    }
    cv::Mat image;
    bgr.convertTo(image, CV_32FC3);
    cv::multiply(image, gain_, image);
    image.convertTo(bgr, CV_8UC3);
  }
  if (effects.motion_blur_px >= 1.0) {
    // A line kernel of the smear's length and direction.
    const int size = 2 * static_cast<int>(std::ceil(0.5 * effects.motion_blur_px)) + 1;
    cv::Mat kernel = cv::Mat::zeros(size, size, CV_32F);
    const double angle = effects.motion_blur_angle_deg * M_PI / 180.0;
    const cv::Point2d centre(0.5 * (size - 1), 0.5 * (size - 1));
    const cv::Point2d half(0.5 * effects.motion_blur_px * std::cos(angle),
                           0.5 * effects.motion_blur_px * std::sin(angle));
    cv::line(kernel, centre - half, centre + half, cv::Scalar(1.0), 1, cv::LINE_AA);
    kernel /= cv::sum(kernel)[0];
    cv::filter2D(bgr, blurred_, -1, kernel, cv::Point(-1, -1), 0.0, cv::BORDER_REFLECT);
    blurred_.copyTo(bgr);
  }
}

void ColorSensor::applyAfterNoise(cv::Mat& bgr, const CameraEffects& effects) {
  if (effects.jpeg_quality <= 0) return;
  cv::imencode(".jpg", bgr, jpeg_, {cv::IMWRITE_JPEG_QUALITY, std::min(100, effects.jpeg_quality)});
  cv::imdecode(jpeg_, cv::IMREAD_COLOR, &bgr);
}

}  // namespace synth
}  // namespace stairnet
