#include "stairnet/head_decoder.hpp"

#include <cmath>
#include <utility>

namespace stairnet {

void decodeCells(const NetworkOutputs& outputs, LineType type, float min_confidence,
                 std::vector<CellSegment>& cells) {
  const int rows = outputs.gridRows();
  const int cols = outputs.gridCols();
  const float cell_width = outputs.cellWidth();
  const float cell_height = outputs.cellHeight();
  const cv::Mat confidence = outputs.confidenceMap(type);
  const cv::Mat start_x = outputs.locationMap(type, kStartX);
  const cv::Mat start_y = outputs.locationMap(type, kStartY);
  const cv::Mat end_x = outputs.locationMap(type, kEndX);
  const cv::Mat end_y = outputs.locationMap(type, kEndY);
  for (int r = 0; r < rows; ++r) {
    const float* conf_row = confidence.ptr<float>(r);
    for (int c = 0; c < cols; ++c) {
      if (!(conf_row[c] > min_confidence)) continue;
      CellSegment cell;
      cell.type = type;
      cell.row = r;
      cell.col = c;
      cell.confidence = conf_row[c];
      cell.start = {(c + start_x.at<float>(r, c)) * cell_width,
                    (r + start_y.at<float>(r, c)) * cell_height};
      cell.end = {(c + end_x.at<float>(r, c)) * cell_width,
                  (r + end_y.at<float>(r, c)) * cell_height};
      // The label rule puts the left endpoint first; a network may not, so restore it here.
      if (cell.start.x > cell.end.x || (cell.start.x == cell.end.x && cell.start.y > cell.end.y)) {
        std::swap(cell.start, cell.end);
      }
      // A broken model (or a bad export) can emit NaN; one such cell would poison a whole fit.
      if (!std::isfinite(cell.start.x) || !std::isfinite(cell.start.y) ||
          !std::isfinite(cell.end.x) || !std::isfinite(cell.end.y)) {
        continue;
      }
      cells.push_back(cell);
    }
  }
}

}  // namespace stairnet
