# One step of a stair, in the StairModel's header.frame_id (gravity-aligned when
# StairModel.gravity_aligned is true: z up). Filled by the 3D stair model; steps are ordered from
# the robot outwards (index 0 = the step nearest the robot).
uint32 index

# Metres. rise: height of this step's tread above the previous surface (floor for index 0);
# run: depth of the tread along the climbing direction; width: extent along the nosing.
float32 rise
float32 run
float32 width
# One-sigma uncertainties of the three (metres); NaN when not estimated.
float32 rise_stddev
float32 run_stddev
float32 width_stddev

# The nosing line (front top edge) of this step.
geometry_msgs/Point nosing_start
geometry_msgs/Point nosing_end

# Planes a*x + b*y + c*z + d = 0 with unit normal (a, b, c): the tread's normal points up, the
# riser's towards the robot. All zero when the surface was not seen.
float64[4] tread_plane
float64[4] riser_plane

# Points of the riser/tread clouds assigned to this step.
uint32 tread_point_count
uint32 riser_point_count

# Footholds for a footstep planner, in the same frame. Polygons are horizontal rectangles at the
# nosing's height, corners counter-clockwise seen from above: front right (nosing_start's end),
# back right, back left, front left.
# tread_polygon: the tread as measured, from the nosing back to the next riser (or as far as it
# was seen); empty when its extent is unknown.
geometry_msgs/Polygon tread_polygon
# foothold: the tread shrunk by ~foothold_front_margin from the nosing, ~foothold_back_margin
# from the next riser and ~foothold_side_margin from the sides, each plus ~foothold_sigma_k
# times that edge's one-sigma uncertainty; no margin from where the view ends (the image
# border). Empty when nothing is left.
geometry_msgs/Polygon foothold
# The line across the foothold's middle, parallel to the nosing (right end first); NaN when the
# foothold is empty.
geometry_msgs/Point foothold_centre_start
geometry_msgs/Point foothold_centre_end
# The foothold's extent along the climbing direction and along the nosing (metres, 0 if empty).
float32 foothold_depth
float32 foothold_width
# FOOTHOLD_OK: the foothold is usable; any other value flags it, with the reason.
uint8 FOOTHOLD_OK=0
uint8 FOOTHOLD_EMPTY=1             # the margins leave nothing of the tread
uint8 FOOTHOLD_TOO_SHALLOW=2       # shallower or narrower than ~min_foothold_depth
uint8 FOOTHOLD_BACK_EDGE_HIDDEN=3  # next riser not seen: the foothold ends where the view does
uint8 FOOTHOLD_NO_TREAD=4          # the tread's extent is unknown
uint8 FOOTHOLD_UNCERTAIN=5         # an edge is known only to worse than 3 cm (one sigma)
uint8 FOOTHOLD_NO_DEPTH_SUPPORT=6  # the measured depth lies beyond the region: no tread there
uint8 FOOTHOLD_NOT_SEEN=7          # the depth did not show the region's front or sides (unchecked)
uint8 foothold_status

# Evidence: what found this step (~surface_source). NETWORK: the network's riser/tread masks;
# DEPTH: the depth surface classifier alone (horizontal and vertical surfaces in the depth
# image); BOTH: both, at the same place. NONE in ~tracked_stair_model.
uint8 SOURCE_NONE=0
uint8 SOURCE_NETWORK=1
uint8 SOURCE_DEPTH=2
uint8 SOURCE_BOTH=3
uint8 source
