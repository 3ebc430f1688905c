#include "stairnet/synth/visible_steps.hpp"

#include <algorithm>
#include <cstdint>

#include "stairnet/class_mask.hpp"

namespace stairnet {
namespace synth {

std::vector<int> visibleSteps(const SyntheticFrame& frame, int min_pixels) {
  const int steps = frame.geometry.shape.step_count;
  std::vector<int> tread_pixels(static_cast<std::size_t>(steps) + 1, 0);
  std::vector<int> riser_pixels(tread_pixels.size(), 0);
  for (int v = 0; v < frame.step_mask.rows; ++v) {
    const auto* step = frame.step_mask.ptr<std::uint8_t>(v);
    const auto* surface = frame.class_mask.ptr<std::uint8_t>(v);
    const auto* depth = frame.depth_mm.ptr<std::uint16_t>(v);
    for (int u = 0; u < frame.step_mask.cols; ++u) {
      if (step[u] == 0 || step[u] > steps || depth[u] == 0) continue;
      if (surface[u] == kTread) ++tread_pixels[step[u]];
      if (surface[u] == kRiser) ++riser_pixels[step[u]];
    }
  }
  std::vector<bool> nosing_seen(tread_pixels.size(), false);
  for (const GroundTruthLine& line : frame.lines) {
    if (line.line.type == LineType::kConvex && line.step >= 1 && line.step <= steps) {
      nosing_seen[static_cast<std::size_t>(line.step)] = true;
    }
  }
  std::vector<int> visible;
  for (int k = 1; k <= steps; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (nosing_seen[i] && std::max(tread_pixels[i], riser_pixels[i]) >= min_pixels) {
      visible.push_back(k);
    }
  }
  return visible;
}

}  // namespace synth
}  // namespace stairnet
