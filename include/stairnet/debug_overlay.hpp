#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "stairnet/letterbox.hpp"
#include "stairnet/stair_line.hpp"

namespace stairnet {

// The ~debug_image: the camera image with risers tinted red and treads blue (the paper's
// colours), convex lines drawn blue and concave lines red, in RGB order.
class DebugOverlay {
 public:
  // How much of the class colour replaces the image colour on riser/tread pixels, [0, 1].
  explicit DebugOverlay(double tint = 0.4);

  // image: 8-bit, 3 channels in `order` or 1 channel (kGray). class_mask: CV_8U of the image's
  // size with stairnet::SurfaceClass values, or empty. out: CV_8UC3 RGB; when it already has
  // the image's size and type (e.g. a header over a message buffer) it is drawn in place.
  void draw(const cv::Mat& image, stairnet::ColorOrder order, const cv::Mat& class_mask,
            const std::vector<stairnet::StairLine>& lines, cv::Mat& out) const;

  // The 3D stair model in words for the image's corner: "3 steps, rise 172 mm, run 281 mm";
  // "no steps" without steps, "rise -" / "run -" where a value is not measured (NaN).
  static std::string geometryText(unsigned step_count, double rise_m, double run_m);
  // A length in whole millimetres ("172 mm"); "-" where it is not measured (NaN, infinite).
  static std::string millimetresText(double metres);

  // `text` in white on a dark box in the top-left corner of `rgb` (CV_8UC3), scaled with the
  // image so that it stays readable; nothing outside the box changes.
  static void drawCornerText(const std::string& text, cv::Mat& rgb);

 private:
  // tinted_[class - 1][channel][value]: the blended value, so tinting is one lookup per byte.
  std::array<std::array<std::array<std::uint8_t, 256>, 3>, 2> tinted_{};
};

}  // namespace stairnet
