#pragma once

#include <vector>

#include "stairnet/synth/scene.hpp"
#include "stairnet/synth/stair_geometry.hpp"

namespace stairnet {
namespace synth {

// Faces of a flight with open risers (StairShape::open_risers), stair frame.

// Step k's tread board (a step without a riser): its top is the tread, its front (below the
// nosing) is labelled riser like an overhang's board front; underside, back and ends are
// background. `look` gives the nosing strips / edge trims.
void addOpenTread(std::vector<Face>& faces, const StairShape& shape, const Appearance& look,
                  int step);

// What carries the boards: one pair of stringers per straight part of the flight (below and
// above a mid-flight landing), their top edge through the boards' back lower corners, and the
// front of the solid under the upper landing, below its riser (background, wall material).
void addOpenFlightSupports(std::vector<Face>& faces, const StairShape& shape);

}  // namespace synth
}  // namespace stairnet
