# One stair line found in the colour image.
uint8 CONVEX=0    # a step's nosing (front top edge); drawn blue
uint8 CONCAVE=1   # the inner corner where a riser meets the surface below it; drawn red
uint8 type

# Mean confidence of the grid cells that make up the line, [0, 1].
float32 confidence
# Number of grid cells that were linked into this line.
uint32 cell_count

# Endpoints in colour-image pixels (z = 0), left endpoint first.
geometry_msgs/Point image_start
geometry_msgs/Point image_end

# The same endpoints in 3D, in the StairModel's header.frame_id, metres: the median depth along
# the line near each end, back-projected. NaN when no valid depth was found (or no depth input).
geometry_msgs/Point start
geometry_msgs/Point end
