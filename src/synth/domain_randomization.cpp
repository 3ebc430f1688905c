#include "stairnet/synth/domain_randomization.hpp"

#include <algorithm>
#include <stdexcept>

#include "stairnet/synth/randomized_appearance.hpp"
#include "stairnet/synth/scene_occluders.hpp"
#include "stairnet/synth/scene_sampler.hpp"

namespace stairnet {
namespace synth {

namespace {

// Keeps the camera this far from every occluder (its lens would be inside or against it).
constexpr double kCameraClearance = 0.12;

const PoseRange* rangeOf(PosePreset preset, const DomainRandomization& style) {
  switch (preset) {
    case PosePreset::kLeggedRobot:
      return &style.legged_robot;
    case PosePreset::kPerson:
      return &style.person;
    case PosePreset::kTopDown:
      return &style.top_down;
    case PosePreset::kTopLanding:
      return &style.top_landing;
    case PosePreset::kBase:
      break;
  }
  return nullptr;
}

void makeOutdoor(SeededRandom& random, SceneParameters& scene) {
  scene.outdoor = true;
  scene.stair.side_walls = false;
  scene.side_clearance = random.uniform(2.0, 6.0);
  scene.ceiling_height = random.uniform(15.0, 30.0);
}

}  // namespace

const char* posePresetName(PosePreset preset) {
  switch (preset) {
    case PosePreset::kBase:
      return "base";
    case PosePreset::kLeggedRobot:
      return "legged_robot";
    case PosePreset::kPerson:
      return "person";
    case PosePreset::kTopDown:
      return "top_down";
    case PosePreset::kTopLanding:
      return "top_landing";
  }
  return "unknown";
}

DomainRandomization styleNamed(const std::string& name) {
  DomainRandomization style;
  if (name == "train") return style;
  if (name == "heldout") {
    style.name = name;
    style.materials = StyleSet::kHeldout;
    style.lighting = StyleSet::kHeldout;
    return style;
  }
  throw std::invalid_argument("style '" + name + "' is not train or heldout");
}

void sampleFlightVariants(SeededRandom& random, const DomainRandomization& style,
                          StairShape& stair) {
  // Every draw happens whatever is chosen, so each variant's choice is independent of the other.
  const bool open = random.chance(style.open_risers);
  const double thickness = random.uniform(style.min_tread_thickness, style.max_tread_thickness);
  const double inset = random.uniform(0.0, std::min(0.25, 0.2 * stair.width));
  const double stringer_width = random.uniform(0.04, 0.1);
  const double stringer_depth = random.uniform(0.15, 0.3);
  const bool landing = random.chance(style.mid_landing);
  const double landing_depth =
      random.uniform(style.min_mid_landing_depth, style.max_mid_landing_depth);
  const double after = random.uniform01();
  if (open && stair.step_count >= 2) {
    stair.open_risers = true;
    stair.nosing = 0.0;
    stair.nosing_thickness = thickness;
    stair.stringer_inset = inset;
    stair.stringer_width = stringer_width;
    stair.stringer_depth = stringer_depth;
  }
  if (landing && stair.step_count >= 4) {
    // Step 2..N-2: at least one step below it, and one above it before the upper landing.
    const int choices = stair.step_count - 3;
    stair.mid_landing_step = 2 + std::min(choices - 1, static_cast<int>(after * choices));
    stair.mid_landing_depth = landing_depth;
  }
}

PosePreset drawPosePreset(SeededRandom& random, const DomainRandomization& style) {
  const double weights[] = {style.weight_base, style.weight_legged_robot, style.weight_person,
                            style.weight_top_down, style.weight_top_landing};
  double total = 0.0;
  for (const double weight : weights) total += weight;
  double pick = random.uniform(0.0, total);
  for (int i = 0; i < 5; ++i) {
    if (pick < weights[i]) return static_cast<PosePreset>(i);
    pick -= weights[i];
  }
  return PosePreset::kBase;
}

SceneRanges poseRanges(PosePreset preset, const DomainRandomization& style,
                       const SceneRanges& base) {
  SceneRanges ranges = base;
  const PoseRange* pose = rangeOf(preset, style);
  if (pose == nullptr) return ranges;
  ranges.min_camera_height = pose->min_height;
  ranges.max_camera_height = pose->max_height;
  ranges.min_pitch_deg = pose->min_pitch_deg;
  ranges.max_pitch_deg = pose->max_pitch_deg;
  ranges.min_distance = pose->min_distance;
  ranges.max_distance = pose->max_distance;
  if (preset == PosePreset::kTopLanding) {
    ranges.probability_descending = 1.0;
    ranges.max_descending_distance = pose->max_distance;
  } else if (preset == PosePreset::kTopDown) {
    ranges.probability_descending = 0.0;
    ranges.max_yaw_deg = 20.0;
  } else {
    ranges.max_descending_distance = std::min(base.max_descending_distance, pose->max_distance);
  }
  return ranges;
}

SceneParameters sampleRandomizedScene(std::uint64_t seed, const PinholeIntrinsics& intrinsics,
                                      const DomainRandomization& style, const SceneRanges& base) {
  SeededRandom random(deriveSeed(seed, 0, 31));
  const PosePreset preset = drawPosePreset(random, style);
  SceneRanges ranges = poseRanges(preset, style, base);
  const double structure = random.uniform01();
  bool outdoor = false;
  if (base.max_steps > 1 && structure < style.wide_outdoor) {
    outdoor = true;
    ranges.min_width = style.min_outdoor_width;
    ranges.max_width = style.max_outdoor_width;
    ranges.min_steps = style.min_outdoor_steps;
    ranges.max_steps = style.max_outdoor_steps;
    ranges.max_rise = 0.17;
    ranges.min_run = 0.30;
  } else if (base.max_steps > 1 && structure < style.wide_outdoor + style.narrow) {
    ranges.min_width = style.min_narrow_width;
    ranges.max_width = style.max_narrow_width;
  } else if (base.max_steps <= 1) {
    outdoor = structure < 0.5;  // curbs: often outdoors, beside grass or paving
  }
  SceneParameters scene = sampleScene(seed, intrinsics, ranges);
  // The base sampler aims at the flight and clamps to the range, which piles pitches up at the
  // range's ends: half the presets' frames take any pitch in the range instead.
  if (preset != PosePreset::kBase && random.chance(0.5)) {
    scene.camera.pitch_deg = random.uniform(ranges.min_pitch_deg, ranges.max_pitch_deg);
  }
  scene.style = style.name;
  scene.pose = posePresetName(preset);
  if (outdoor) makeOutdoor(random, scene);
  SeededRandom variants(deriveSeed(seed, 0, 33));
  sampleFlightVariants(variants, style, scene.stair);
  sampleRandomizedAppearance(random, style, outdoor, scene.appearance);
  sampleDepthArtefacts(random, style, scene.appearance);
  if (random.chance(style.handrail)) addHandrails(random, style, scene);
  if (random.chance(style.people)) addPersonOnFlight(random, scene);
  if ((preset == PosePreset::kPerson || preset == PosePreset::kTopDown) &&
      random.chance(style.own_feet)) {
    addOwnFeet(random, scene);
  }
  keepCameraClear(scene, kCameraClearance);
  return scene;
}

void randomizeLook(SeededRandom& random, const DomainRandomization& style, PosePreset preset,
                   SceneParameters& scene) {
  scene.style = style.name;
  scene.pose = posePresetName(preset);
  if (const PoseRange* pose = rangeOf(preset, style)) {
    scene.camera.height = random.uniform(pose->min_height, pose->max_height);
    scene.camera.pitch_deg = random.uniform(pose->min_pitch_deg, pose->max_pitch_deg);
  }
  const bool outdoor = random.chance(style.wide_outdoor);
  if (outdoor) {
    scene.outdoor = true;
    scene.ceiling_height = random.uniform(15.0, 30.0);
  }
  sampleRandomizedAppearance(random, style, outdoor, scene.appearance);
  sampleDepthArtefacts(random, style, scene.appearance);
  if ((preset == PosePreset::kPerson || preset == PosePreset::kTopDown) &&
      random.chance(style.own_feet)) {
    addOwnFeet(random, scene);
  }
  keepCameraClear(scene, kCameraClearance);
}

}  // namespace synth
}  // namespace stairnet
