#pragma once

#include <vector>

#include "stairnet/network_outputs.hpp"
#include "stairnet/stair_line.hpp"

namespace stairnet {

// Reads the line heads: every cell of `type` with confidence above `min_confidence` becomes a
// CellSegment in network-input pixels (cell-normalized location undone). Appends to `cells`.
void decodeCells(const NetworkOutputs& outputs, LineType type, float min_confidence,
                 std::vector<CellSegment>& cells);

}  // namespace stairnet
