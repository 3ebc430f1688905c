#include "stairnet/debug_overlay.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "stairnet/class_mask.hpp"

namespace stairnet {
namespace {

// RGB order.
const cv::Scalar kRiserColor(255, 0, 0);
const cv::Scalar kTreadColor(0, 0, 255);
const cv::Scalar kConvexColor(0, 0, 255);
const cv::Scalar kConcaveColor(255, 0, 0);

}  // namespace

DebugOverlay::DebugOverlay(double tint) {
  tint = std::clamp(tint, 0.0, 1.0);
  const cv::Scalar colors[2] = {kRiserColor, kTreadColor};
  for (int cls = 0; cls < 2; ++cls) {
    for (int channel = 0; channel < 3; ++channel) {
      for (int value = 0; value < 256; ++value) {
        const double blended = (1.0 - tint) * value + tint * colors[cls][channel];
        tinted_[cls][channel][value] = static_cast<std::uint8_t>(std::lround(blended));
      }
    }
  }
}

void DebugOverlay::draw(const cv::Mat& image, stairnet::ColorOrder order, const cv::Mat& class_mask,
                        const std::vector<stairnet::StairLine>& lines, cv::Mat& out) const {
  if (image.depth() != CV_8U || (image.channels() != 3 && image.channels() != 1)) {
    throw std::invalid_argument("DebugOverlay: image type " + cv::typeToString(image.type()) +
                                " is not 8UC3 or 8UC1");
  }
  out.create(image.size(), CV_8UC3);  // no-op when `out` already fits
  if (image.channels() == 1) {
    cv::cvtColor(image, out, cv::COLOR_GRAY2RGB);
  } else if (order == stairnet::ColorOrder::kBGR) {
    cv::cvtColor(image, out, cv::COLOR_BGR2RGB);
  } else {
    image.copyTo(out);
  }

  if (!class_mask.empty()) {
    if (class_mask.size() != image.size() || class_mask.type() != CV_8UC1) {
      throw std::invalid_argument("DebugOverlay: class mask must be 8UC1 of the image's size");
    }
    for (int row = 0; row < out.rows; ++row) {
      const std::uint8_t* classes = class_mask.ptr<std::uint8_t>(row);
      std::uint8_t* pixel = out.ptr<std::uint8_t>(row);
      for (int col = 0; col < out.cols; ++col, pixel += 3) {
        const std::uint8_t cls = classes[col];
        if (cls == stairnet::kRiser || cls == stairnet::kTread) {
          const auto& lut = tinted_[cls - 1];
          pixel[0] = lut[0][pixel[0]];
          pixel[1] = lut[1][pixel[1]];
          pixel[2] = lut[2][pixel[2]];
        }
      }
    }
  }

  const int thickness = std::max(2, out.cols / 320);
  // Endpoints are continuous coordinates; OpenCV draws at pixel indices (4 fractional bits).
  constexpr int kShift = 4;
  const auto fixed = [](cv::Point2f p) {
    return cv::Point(static_cast<int>(std::lround((p.x - 0.5f) * (1 << kShift))),
                     static_cast<int>(std::lround((p.y - 0.5f) * (1 << kShift))));
  };
  for (const stairnet::StairLine& line : lines) {
    const cv::Scalar& color =
        line.type == stairnet::LineType::kConvex ? kConvexColor : kConcaveColor;
    cv::line(out, fixed(line.start), fixed(line.end), color, thickness, cv::LINE_AA, kShift);
    cv::circle(out, fixed(line.start), (thickness + 2) << kShift, color, cv::FILLED, cv::LINE_AA,
               kShift);
    cv::circle(out, fixed(line.end), (thickness + 2) << kShift, color, cv::FILLED, cv::LINE_AA,
               kShift);
  }
}

std::string DebugOverlay::millimetresText(double metres) {
  return std::isfinite(metres) ? std::to_string(std::lround(metres * 1000.0)) + " mm"
                               : std::string("-");
}

std::string DebugOverlay::geometryText(unsigned step_count, double rise_m, double run_m) {
  if (step_count == 0) return "no steps";
  return std::to_string(step_count) + (step_count == 1 ? " step" : " steps") + ", rise " +
         millimetresText(rise_m) + ", run " + millimetresText(run_m);
}

void DebugOverlay::drawCornerText(const std::string& text, cv::Mat& rgb) {
  if (rgb.type() != CV_8UC3) {
    throw std::invalid_argument("DebugOverlay::drawCornerText: the image must be CV_8UC3");
  }
  // Scaled with the image: 0.8 (text about 18 px high, strokes 2 px) on a 480-row image.
  const double scale = std::max(0.5, 0.8 * rgb.rows / 480.0);
  const int thickness = std::max(2, static_cast<int>(std::lround(scale * 2.0)));
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, font, scale, thickness, &baseline);
  const int margin = std::max(2, size.height / 3);
  const cv::Rect box =
      cv::Rect(0, 0, size.width + 2 * margin, size.height + baseline + 2 * margin) &
      cv::Rect(0, 0, rgb.cols, rgb.rows);
  rgb(box).setTo(cv::Scalar(0, 0, 0));
  cv::Mat inside = rgb(box);  // putText clips to the box, so nothing outside it changes
  cv::putText(inside, text, cv::Point(margin, margin + size.height), font, scale,
              cv::Scalar(255, 255, 255), thickness, cv::LINE_AA);
}

}  // namespace stairnet
