#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "stairnet/camera_intrinsics.hpp"

namespace stairnet {
namespace synth {

// Relative to the camera: ascending = the camera stands on the lower floor facing up the
// flight, descending = it stands on the upper landing facing down.
enum class StairDirection { kAscending, kDescending };
// The first six are the base sampler's; the others only domain randomization draws
// (domain_randomization.hpp): marble and brick only in the held-out style.
enum class MaterialKind {
  kWood,
  kStone,
  kCarpet,
  kConcrete,
  kTiles,
  kPaint,
  kGranite,
  kTerrazzo,
  kGrating,
  kRubber,
  kGrass,
  kStripes,
  kMarble,
  kBrick
};
// Bright room, dim room, nearly dark room; then domain randomization's sunlight (hard shadows)
// and the held-out style's headlamp (a light at the camera, the only light at night).
enum class LightingLevel { kAmbient, kDim, kDark, kSun, kHeadlamp };

const char* directionName(StairDirection direction);
const char* materialName(MaterialKind kind);
const char* lightingName(LightingLevel level);

// A straight flight in the stair frame (x horizontal up the flight, y to the left, z up, origin
// at the centre of step 1's nosing). Step k (1-based) has its nosing at x = (k-1)*run,
// z = (k-1)*rise (after a mid-flight landing, x moves on by its depth minus run: StairLayout);
// its riser is the vertical face below that nosing, set back by `nosing`; its tread is the
// horizontal face behind the nosing. The top of step N is the upper landing.
struct StairShape {
  int step_count = 5;
  double rise = 0.17;
  double run = 0.28;
  double width = 1.2;
  // Overhang of each tread beyond the riser below it (0 = none) and the tread board's thickness.
  double nosing = 0.0;
  double nosing_thickness = 0.03;
  bool side_walls = true;
  // Depth of the upper landing behind the top nosing, and of the lower floor in front of step
  // 1's nosing; each ends at a wall (the camera side is open).
  double landing_depth = 1.5;
  double lower_floor_depth = 4.0;
  // Open risers (domain randomization only): steps 1..N-1 have no riser board, so what lies
  // under and behind the flight shows between the treads. Each of their treads is a board
  // nosing_thickness thick (no overhang) on two stringers, beams under the treads
  // stringer_inset from the flight's sides; the upper floor's edge (riser N) stays closed.
  bool open_risers = false;
  double stringer_inset = 0.1;
  double stringer_width = 0.05, stringer_depth = 0.25;
  // A mid-flight landing (domain randomization only): step mid_landing_step's tread
  // (1 < k < N - 1) is mid_landing_depth deep instead of run; 0 = none.
  int mid_landing_step = 0;
  double mid_landing_depth = 0.0;
};

struct MaterialSpec {
  MaterialKind kind = MaterialKind::kConcrete;
  cv::Vec3f color{0.6f, 0.6f, 0.6f};      // BGR albedo, 0..1
  cv::Vec3f secondary{0.4f, 0.4f, 0.4f};  // second colour (grain, grout, mottling)
  float scale = 0.3f;                     // pattern size in metres (plank width, tile side)
  std::uint32_t seed = 1;
  // Dirt and scuffs (0 = clean, 1 = filthy), and the chance that the depth sensor loses a
  // pixel of this surface (shiny metal, glossy paint); both 0 in the base sampler.
  float wear = 0.0f;
  float depth_dropout = 0.0f;
};

// The colour camera's processing after the optics; every default is "off".
struct CameraEffects {
  double exposure = 1.0;                      // gain on the rendered image
  cv::Vec3f white_balance{1.0f, 1.0f, 1.0f};  // BGR gains
  double vignetting = 0.0;                    // brightness in the image corners: 1 - vignetting
  double motion_blur_px = 0.0;                // length of the linear smear (0 = none)
  double motion_blur_angle_deg = 0.0;         // its direction in the image, 0 = horizontal
  int jpeg_quality = 0;                       // JPEG round trip at this quality (0 = none)
};

// D435-like depth artefacts beyond DepthSensorSettings' defaults; every default is "as the
// settings say".
struct DepthArtefacts {
  int max_shadow_px = -1;          // IR shadow width beside near edges (-1: the settings')
  double flying_pixels = 0.0;      // share of depth-edge pixels that read a depth in between
  double disparity_step_px = 0.0;  // disparity quantization (0 = millimetres only)
};

struct Appearance {
  MaterialSpec stair;
  MaterialSpec floor;
  MaterialSpec walls;
  MaterialSpec door;
  MaterialSpec box;
  // Domain randomization's extra surfaces: people (clothes, shoes), handrails, nosing strips / edge
  // trims (on the front `trim_depth` of each tread and the top `trim_height` of each riser; 0 =
  // none) and a ceiling of its own (else the walls' material: the sky outdoors).
  MaterialSpec person;
  MaterialSpec shoe;
  MaterialSpec rail;
  MaterialSpec trim;
  MaterialSpec ceiling;
  bool separate_ceiling = false;
  double trim_depth = 0.0;
  double trim_height = 0.0;
  LightingLevel lighting = LightingLevel::kAmbient;
  // Unit vector from the surfaces towards the main light, stair frame.
  Eigen::Vector3d light_direction{-0.3, 0.2, 0.93};
  double ambient = 0.45;
  double diffuse = 0.55;
  // Brightness falls off as 1 / (1 + falloff * z^2) with the distance from the camera.
  double light_falloff = 0.01;
  double rgb_noise_sigma = 2.0;  // 8-bit levels
  double blur_sigma = 0.6;       // pixels; 0 = no blur
  double depth_noise_k = 2.0;    // sigma_z = 0.001 * k * z^2 (metres)
  // Sunlight: the diffuse term is shadowed by the scene (a shadow map along light_direction).
  bool sun_shadows = false;
  CameraEffects camera_effects;
  DepthArtefacts depth_artefacts;
};

// The camera as a legged robot's head. The base is the point on the floor under the camera
// ("odom" of a robot standing there): x = heading, z up.
struct CameraPlacement {
  double height = 0.6;     // optical centre above the floor under it, m
  double pitch_deg = -20;  // positive looks up
  double yaw_deg = 0;      // heading minus the walking direction along the stair axis
  double roll_deg = 0;
  double distance = 2.0;  // horizontal distance along the stair axis to the first nosing
  double lateral = 0.0;   // stair-frame y of the camera
};

// A box standing on the floor (furniture, a rug, a leg), stair frame.
struct BoxSpec {
  Eigen::Vector3d bottom_center{0.0, 0.0, 0.0};
  Eigen::Vector3d size{0.4, 0.4, 0.4};
  double yaw_deg = 0.0;
};

// What a scene shows. kStair: a flight (one step: a curb or a single step). The others have no
// flight (StairShape::step_count 0, ground truth "no stair"): a bare floor (tiles, planks, a
// rug), a ramp, furniture (tables, beds, sofas, shelves, boxes, people's legs), a wall close
// ahead, a doorway.
enum class SceneKind { kStair, kFloor, kRamp, kFurniture, kWall, kDoorway };
const char* sceneKindName(SceneKind kind);

struct Distractors {
  bool door = false;
  double door_offset = 0.0;  // door centre along the far wall (stair-frame y)
  double door_width = 0.9;
  double door_height = 2.0;
  bool box = false;
  Eigen::Vector3d box_center{-1.0, 0.8, 0.0};  // centre of the box's bottom face, stair frame
  Eigen::Vector3d box_size{0.4, 0.4, 0.4};
  double box_yaw_deg = 0.0;
  // More boxes (non-stair scenes' furniture), and a ramp rising ahead at ramp_deg from x =
  // ramp_start over ramp_length, then level to the far wall (0: no ramp).
  std::vector<BoxSpec> furniture;
  double ramp_deg = 0.0;
  double ramp_start = 0.0;
  double ramp_length = 2.0;
};

// An oriented box (a leg, a shoe, a baluster, a handrail): centre, size along its own axes,
// turned by yaw about z, then pitched about its own y axis. Labelled background; it hides what
// is behind it, labels included.
enum class OccluderKind : std::uint8_t { kPerson, kShoe, kRail };
struct Occluder {
  OccluderKind kind = OccluderKind::kPerson;
  Eigen::Vector3d center{0.0, 0.0, 0.0};
  Eigen::Vector3d size{0.1, 0.1, 0.1};
  double yaw_deg = 0.0;
  double pitch_deg = 0.0;
};

struct SceneParameters {
  std::uint64_t seed = 0;  // the seed the parameters were drawn from (also seeds the noise)
  // Domain randomization's style ("" = the base sampler; written to the ground truth only when
  // set), its camera pose preset and whether the scene is outdoors.
  std::string style;
  std::string pose;
  bool outdoor = false;
  std::vector<Occluder> occluders;
  SceneKind kind = SceneKind::kStair;
  StairShape stair;
  StairDirection direction = StairDirection::kAscending;
  CameraPlacement camera;
  Appearance appearance;
  Distractors distractors;
  // Free floor beside the flight when it has open sides (side walls: 0), and the ceiling's
  // height above the upper landing.
  double side_clearance = 1.5;
  double ceiling_height = 2.6;
  PinholeIntrinsics intrinsics;
};

// The sampling ranges. The sampler never leaves them; the tests check that it
// does not.
struct SceneRanges {
  int min_steps = 2, max_steps = 12;
  double min_rise = 0.10, max_rise = 0.22;
  double min_run = 0.20, max_run = 0.40;
  double min_width = 0.8, max_width = 3.0;
  double max_nosing = 0.04;
  double min_camera_height = 0.3, max_camera_height = 1.2;
  double min_pitch_deg = -45.0, max_pitch_deg = 10.0;
  double max_yaw_deg = 35.0;
  double min_distance = 0.5, max_distance = 4.0;
  // Looking down a flight from further back than this shows only the landing's edge: the
  // steps below hide behind it, so descending views are sampled no further than this.
  double max_descending_distance = 1.8;
  double max_roll_deg = 3.0;
  double probability_descending = 0.35;
};

// D435i colour camera at 640x480 (fx = fy = 615, principal point at the centre), or the same
// field of view at another resolution.
PinholeIntrinsics d435iColorIntrinsics(cv::Size size = {640, 480});

}  // namespace synth
}  // namespace stairnet
