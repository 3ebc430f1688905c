#include "stairnet/line_encoder.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace stairnet {
namespace {

// Pieces shorter than this (px) do not claim a cell: a line that only touches a cell border or
// corner would otherwise give that cell a zero-length "segment".
constexpr double kMinPiecePx = 1e-3;

struct Segment {
  double x1, y1, x2, y2;
  double length() const { return std::hypot(x2 - x1, y2 - y1); }
};

Segment leftFirst(const Segment& s) {
  if (s.x1 > s.x2 || (s.x1 == s.x2 && s.y1 > s.y2)) return {s.x2, s.y2, s.x1, s.y1};
  return s;
}

// Liang-Barsky clip of `s` against the closed rectangle [xmin, xmax] x [ymin, ymax], in the same
// order of operations as training/labels.py so that both sides agree bit for bit in float64.
bool clipToRect(const Segment& s, double xmin, double xmax, double ymin, double ymax,
                Segment& piece) {
  const double dx = s.x2 - s.x1;
  const double dy = s.y2 - s.y1;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {s.x1 - xmin, xmax - s.x1, s.y1 - ymin, ymax - s.y1};
  double t0 = 0.0;
  double t1 = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;  // parallel to this border and outside it
      continue;
    }
    const double t = q[i] / p[i];
    if (p[i] < 0.0) {
      if (t > t1) return false;
      if (t > t0) t0 = t;
    } else {
      if (t < t0) return false;
      if (t < t1) t1 = t;
    }
  }
  piece = {s.x1 + t0 * dx, s.y1 + t0 * dy, s.x1 + t1 * dx, s.y1 + t1 * dy};
  return true;
}

// Where one line type is written: 2-D views into the output blobs plus the length of the piece
// that currently owns each cell (the longer piece wins).
struct TypeTargets {
  cv::Mat confidence;
  cv::Mat location[kLocationChannels];
  cv::Mat* mask = nullptr;
  std::vector<double>* owner_length = nullptr;
};

void encodeOne(const Segment& line, double cell_width, double cell_height, int rows, int cols,
               TypeTargets& targets) {
  const double length = line.length();
  if (length < kMinPiecePx) return;
  const double sigma = length / 2.0;
  // Only cells touching the bounding box can receive a piece; one extra cell on each side
  // because the closed rectangles make a point on a border reach the neighbouring cell too.
  const int c_lo =
      std::max(0, static_cast<int>(std::floor(std::min(line.x1, line.x2) / cell_width)) - 1);
  const int c_hi =
      std::min(cols - 1, static_cast<int>(std::floor(std::max(line.x1, line.x2) / cell_width)) + 1);
  const int r_lo =
      std::max(0, static_cast<int>(std::floor(std::min(line.y1, line.y2) / cell_height)) - 1);
  const int r_hi = std::min(
      rows - 1, static_cast<int>(std::floor(std::max(line.y1, line.y2) / cell_height)) + 1);
  std::vector<double>& owner_length = *targets.owner_length;
  for (int r = r_lo; r <= r_hi; ++r) {
    for (int c = c_lo; c <= c_hi; ++c) {
      Segment piece;
      if (!clipToRect(line, c * cell_width, (c + 1) * cell_width, r * cell_height,
                      (r + 1) * cell_height, piece)) {
        continue;
      }
      piece = leftFirst(piece);
      const double piece_length = piece.length();
      double& owner = owner_length[static_cast<size_t>(r) * cols + c];
      if (piece_length < kMinPiecePx || piece_length <= owner) continue;
      owner = piece_length;
      const double mx = (piece.x1 + piece.x2) / 2.0;
      const double my = (piece.y1 + piece.y2) / 2.0;
      const double d =
          std::min(std::hypot(mx - line.x1, my - line.y1), std::hypot(mx - line.x2, my - line.y2));
      targets.confidence.at<float>(r, c) =
          static_cast<float>(std::exp(-d * d / (2.0 * sigma * sigma)));
      targets.location[kStartX].at<float>(r, c) = static_cast<float>(piece.x1 / cell_width - c);
      targets.location[kStartY].at<float>(r, c) = static_cast<float>(piece.y1 / cell_height - r);
      targets.location[kEndX].at<float>(r, c) = static_cast<float>(piece.x2 / cell_width - c);
      targets.location[kEndY].at<float>(r, c) = static_cast<float>(piece.y2 / cell_height - r);
      if (targets.mask) targets.mask->at<unsigned char>(r, c) = 1;
    }
  }
}

}  // namespace

void encodeLines(const std::vector<LabeledLine>& lines, NetworkOutputs& outputs,
                 std::array<cv::Mat, kLineTypeCount>* masks) {
  if (outputs.confidence[0].dims != 4 || outputs.segmentation.dims != 4) {
    throw std::invalid_argument(
        "encodeLines: NetworkOutputs are not allocated (call NetworkOutputs::allocate first)");
  }
  const int rows = outputs.gridRows();
  const int cols = outputs.gridCols();
  // Cell size in float64 as in training/labels.py (outputs.cellWidth() is float).
  const double cell_width = static_cast<double>(outputs.inputSize()) / cols;
  const double cell_height = static_cast<double>(outputs.inputSize()) / rows;

  // Reused across calls so that encoding in a loop (benchmarks, synthesis) does not allocate.
  thread_local std::vector<double> owner_length;
  owner_length.resize(static_cast<size_t>(rows) * cols);

  for (int type = 0; type < kLineTypeCount; ++type) {
    TypeTargets targets;
    outputs.confidence[type].setTo(0.0f);
    outputs.location[type].setTo(0.0f);
    targets.confidence = outputs.confidenceMap(static_cast<LineType>(type));
    for (int channel = 0; channel < kLocationChannels; ++channel) {
      targets.location[channel] = outputs.locationMap(static_cast<LineType>(type), channel);
    }
    if (masks) {
      cv::Mat& mask = (*masks)[type];
      mask.create(rows, cols, CV_8U);
      mask.setTo(0);
      targets.mask = &mask;
    }
    std::fill(owner_length.begin(), owner_length.end(), -1.0);
    targets.owner_length = &owner_length;
    for (const LabeledLine& line : lines) {
      if (static_cast<int>(line.type) != type) continue;
      const Segment segment = leftFirst({line.start.x, line.start.y, line.end.x, line.end.y});
      encodeOne(segment, cell_width, cell_height, rows, cols, targets);
    }
  }
}

}  // namespace stairnet
