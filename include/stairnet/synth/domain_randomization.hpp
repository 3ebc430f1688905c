#pragma once

#include <cstdint>
#include <string>

#include "stairnet/synth/scene_parameters.hpp"
#include "stairnet/synth/seeded_random.hpp"

namespace stairnet {
namespace synth {

// Which material and lighting sets a style draws from. The held-out sets share nothing with
// the training sets: stairs and floors of marble or brick; a headlamp at night or strongly
// coloured light (white balance far outside training's).
enum class StyleSet { kTrain, kHeldout };

// Camera pose presets. kBase keeps the base sampler's ranges (SceneRanges).
enum class PosePreset { kBase, kLeggedRobot, kPerson, kTopDown, kTopLanding };
const char* posePresetName(PosePreset preset);

// A pose preset's ranges: camera height above the floor it stands on, pitch (negative looks
// down) and horizontal distance to the first nosing it meets.
struct PoseRange {
  double min_height, max_height;
  double min_pitch_deg, max_pitch_deg;
  double min_distance, max_distance;
};

// Domain randomization on top of the base sampler (sampleScene). Probabilities are per scene;
// the defaults are the training style (`stairnet_synth dataset --style train`).
struct DomainRandomization {
  std::string name = "train";  // written to each frame's ground truth ("scene" -> "style")
  StyleSet materials = StyleSet::kTrain;
  StyleSet lighting = StyleSet::kTrain;

  // Camera poses: preset weights, then each preset's ranges.
  double weight_base = 0.10;
  double weight_legged_robot = 0.35;
  double weight_person = 0.20;
  double weight_top_down = 0.15;
  double weight_top_landing = 0.20;
  PoseRange legged_robot{0.25, 0.70, -70.0, -10.0, 0.3, 3.0};  // ascending or descending
  PoseRange person{1.0, 1.7, -55.0, -10.0, 0.5, 4.0};          // ascending or descending
  PoseRange top_down{0.35, 1.1, -88.0, -65.0, 0.05, 0.45};     // onto the first tread
  PoseRange top_landing{0.25, 1.7, -70.0, -20.0, 0.05, 1.0};   // descending, at the top

  // Structure: wide outdoor flights (no ceiling, far sides, often sunlit), narrow flights.
  double wide_outdoor = 0.15;
  double min_outdoor_width = 3.0, max_outdoor_width = 6.0;
  int min_outdoor_steps = 10, max_outdoor_steps = 18;
  double narrow = 0.10;
  double min_narrow_width = 0.8, max_narrow_width = 0.9;
  double handrail = 0.35;  // a handrail on one or both sides
  double balusters = 0.6;  // of handrails over open sides: balusters on the treads
  double people = 0.25;    // a person on the flight, one foot on a tread
  double own_feet = 0.5;   // person and top-down poses: the camera holder's feet in view
  // Flight variants (StairShape), from a random stream of their own so that the other draws
  // stay as they were: open risers (tread boards on stringers, seen through) and a mid-flight
  // landing after 2..N-2 steps in flights of at least 4 steps.
  double open_risers = 0.15;
  double min_tread_thickness = 0.03, max_tread_thickness = 0.06;
  double mid_landing = 0.15;
  double min_mid_landing_depth = 0.9, max_mid_landing_depth = 1.5;

  // Materials.
  double nosing_strip = 0.20;      // rubber strips along the nosings
  double edge_trim = 0.15;         // contrasting painted or metal edge trims
  double worn = 0.35;              // dirt and scuffs on stairs and floor
  double max_shiny_dropout = 0.6;  // depth lost on grating and glossy paint, at most

  // Light and the colour camera.
  double sun = 0.25;  // hard shadows (0.6 outdoors)
  double max_exposure_stops = 1.0;
  double max_white_balance = 0.15;  // B and R gains within 1 +- this
  double vignetting = 0.5, max_vignetting = 0.5;
  double motion_blur = 0.25, max_motion_blur_px = 8.0;
  double jpeg = 0.4;
  int min_jpeg_quality = 25, max_jpeg_quality = 85;
  double max_rgb_noise = 10.0;  // 8-bit levels, in the darkest scenes

  // Depth artefacts (with probability depth_artefacts): IR shadow up to max_shadow_px,
  // flying pixels at depth edges, disparity quantization, z^2 noise up to max_depth_noise_k.
  double depth_artefacts = 0.8;
  int max_shadow_px = 8;
  double max_flying_pixels = 0.5;
  double min_disparity_step_px = 0.05, max_disparity_step_px = 0.15;
  double max_depth_noise_k = 6.0;
};

// "train" (the defaults) or "heldout" (the held-out material and lighting sets, everything
// else as train); anything else throws std::invalid_argument naming the style.
DomainRandomization styleNamed(const std::string& name);

// A stair scene with domain randomization: pose preset and flight (wide, narrow, base) by the
// weights, sampleScene with those ranges (`base` for the rest), then the flight variants
// (open risers, a mid-flight landing), the randomized look, people and handrails.
// Deterministic per seed.
SceneParameters sampleRandomizedScene(std::uint64_t seed, const PinholeIntrinsics& intrinsics,
                                      const DomainRandomization& style,
                                      const SceneRanges& base = {});

// The style's flight variants on a sampled flight: open risers (no overhang, boards of
// min..max_tread_thickness, stringers) and a mid-flight landing, each with its probability.
void sampleFlightVariants(SeededRandom& random, const DomainRandomization& style,
                          StairShape& stair);

// A pose preset drawn with the style's weights.
PosePreset drawPosePreset(SeededRandom& random, const DomainRandomization& style);

// The pose preset ranges applied to `base` (descending only for kTopLanding, never for
// kTopDown).
SceneRanges poseRanges(PosePreset preset, const DomainRandomization& style,
                       const SceneRanges& base = {});

// The randomized look on any scene (also without a stair): materials, light, camera effects,
// depth artefacts, the camera holder's feet. Used on negatives and single steps.
void randomizeLook(SeededRandom& random, const DomainRandomization& style, PosePreset preset,
                   SceneParameters& scene);

}  // namespace synth
}  // namespace stairnet
