#pragma once

#include <vector>

#include <opencv2/core.hpp>

namespace stairnet {

// Convex lines are step nosings (drawn blue); concave lines are the inner corners where a riser
// meets the tread below it (drawn red). The values are the label file's class ids.
enum class LineType { kConvex = 0, kConcave = 1 };
constexpr int kLineTypeCount = 2;
const char* lineTypeName(LineType type);

// The piece of a stair line that one grid cell predicts.
struct CellSegment {
  LineType type = LineType::kConvex;
  int row = 0;
  int col = 0;
  float confidence = 0.0f;
  // Left endpoint first.
  cv::Point2f start;
  cv::Point2f end;
};

// A linked stair line: y = slope * x + intercept between its endpoints (left endpoint first).
struct StairLine {
  LineType type = LineType::kConvex;
  cv::Point2f start;
  cv::Point2f end;
  double slope = 0.0;
  double intercept = 0.0;
  // Mean confidence of the cells that make up the line.
  float confidence = 0.0f;
  int cell_count = 0;

  double length() const;
};

// A ground-truth stair line of a label file ("cls x1 y1 x2 y2").
struct LabeledLine {
  LineType type = LineType::kConvex;
  cv::Point2f start;
  cv::Point2f end;
};

}  // namespace stairnet
