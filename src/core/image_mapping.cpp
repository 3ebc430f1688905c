#include "stairnet/image_mapping.hpp"

#include <utility>

namespace stairnet {

CellSegment toImage(const CellSegment& cell, const Letterbox& letterbox) {
  CellSegment mapped = cell;
  mapped.start = letterbox.inputToImage(cell.start);
  mapped.end = letterbox.inputToImage(cell.end);
  // The letterbox is a uniform scale plus a shift, so left stays left; this only guards a
  // mirrored transform.
  if (mapped.start.x > mapped.end.x) std::swap(mapped.start, mapped.end);
  return mapped;
}

StairLine toImage(const StairLine& line, const Letterbox& letterbox) {
  StairLine mapped = line;
  mapped.start = letterbox.inputToImage(line.start);
  mapped.end = letterbox.inputToImage(line.end);
  if (mapped.start.x > mapped.end.x) std::swap(mapped.start, mapped.end);
  // A uniform scale plus shift keeps the slope; the intercept follows from one mapped point of
  // the fitted line, so y = kx + b still passes through the mapped endpoints.
  const double mid_x = 0.5 * (double(line.start.x) + line.end.x);
  const cv::Point2f on_line(static_cast<float>(mid_x),
                            static_cast<float>(line.slope * mid_x + line.intercept));
  const cv::Point2f mapped_on_line = letterbox.inputToImage(on_line);
  mapped.intercept = mapped_on_line.y - line.slope * mapped_on_line.x;
  return mapped;
}

}  // namespace stairnet
