#pragma once

#include "stairnet/letterbox.hpp"
#include "stairnet/stair_line.hpp"

namespace stairnet {

// Network-input pixels -> camera-image pixels through the letterbox inverse.
CellSegment toImage(const CellSegment& cell, const Letterbox& letterbox);
StairLine toImage(const StairLine& line, const Letterbox& letterbox);

}  // namespace stairnet
