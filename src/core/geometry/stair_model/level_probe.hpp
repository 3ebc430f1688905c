#pragma once

// Depth samples on a level line of the stair frame: what the depth image shows where a level
// surface of the model would go on (in front of a tread's front edge, or of a riser's foot).

#include "stairnet/geometry/stair_model.hpp"
#include "types.hpp"

namespace stairnet {
namespace stair_passes {

// How the depth along the probed line compares with the level plane through it: of the
// samples, how many project past the image border, have depth, lie on the plane within
// planeTolerance, or lie beyond that tolerance nearer than where the ray meets the plane raised
// by `height_slack` (something in front hides the line) or farther than where it meets the
// plane lowered by it (the ray passes where a surface at that height would be).
struct LevelProbe {
  int samples = 0;
  int outside = 0;
  int valid = 0;
  int on_plane = 0;
  int nearer = 0;
  int farther = 0;
};

// Samples across y_low..y_high at stair-frame x (less `probe`, at least 2.5 plane tolerances at
// each sample's range, so that the line lies farther in front than the depth noise reaches) and
// height z; `height_slack` (metres) allows for an error of the line's height before a sample
// counts as nearer or farther. A sample without depth reads the nearest valid pixel up to 2 columns
// either side (dark or shiny surfaces leave speckles of valid depth). observation.depth must be
// set.
LevelProbe probeLevelLine(const StairObservation& observation, const Axes& axes, double x,
                          double probe, double y_low, double y_high, double z,
                          double height_slack = 0.0);

}  // namespace stair_passes
}  // namespace stairnet
