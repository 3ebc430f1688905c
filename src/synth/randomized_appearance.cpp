#include "stairnet/synth/randomized_appearance.hpp"

#include <algorithm>
#include <cmath>

#include "stairnet/synth/scene_sampler.hpp"

namespace stairnet {
namespace synth {

namespace {

constexpr double kDegrees = 180.0 / M_PI;

cv::Vec3f grey(double level) { return cv::Vec3f::all(static_cast<float>(level)); }

cv::Vec3f times(const cv::Vec3f& color, double factor) {
  cv::Vec3f out;
  for (int c = 0; c < 3; ++c) out[c] = static_cast<float>(std::clamp(color[c] * factor, 0.0, 1.0));
  return out;
}

// A saturated colour of random hue (BGR), for paint, trims and clothes.
cv::Vec3f hue(SeededRandom& random, double saturation, double value) {
  const double h = random.uniform(0.0, 6.0);
  const double c = value * saturation, x = c * (1.0 - std::fabs(std::fmod(h, 2.0) - 1.0));
  const double m = value - c;
  double r = 0, g = 0, b = 0;
  switch (static_cast<int>(h)) {
    case 0:
      r = c, g = x;
      break;
    case 1:
      r = x, g = c;
      break;
    case 2:
      g = c, b = x;
      break;
    case 3:
      g = x, b = c;
      break;
    case 4:
      r = x, b = c;
      break;
    default:
      r = c, b = x;
      break;
  }
  return {static_cast<float>(b + m), static_cast<float>(g + m), static_cast<float>(r + m)};
}

template <std::size_t N>
MaterialKind pick(SeededRandom& random, const MaterialKind (&kinds)[N]) {
  return kinds[random.integer(0, static_cast<int>(N) - 1)];
}

// Coloured paint as well as the base sampler's whites and greys.
MaterialSpec paint(SeededRandom& random, double max_shiny) {
  MaterialSpec material = sampleMaterial(random, MaterialKind::kPaint);
  if (random.chance(0.5)) {
    material.color = hue(random, random.uniform(0.2, 0.8), random.uniform(0.3, 0.9));
    material.secondary = times(material.color, random.uniform(0.85, 1.0));
  }
  if (random.chance(0.3))
    material.depth_dropout = static_cast<float>(random.uniform(0.0, 0.5 * max_shiny));
  return material;
}

MaterialSpec surface(SeededRandom& random, MaterialKind kind, const DomainRandomization& style) {
  if (kind == MaterialKind::kPaint) return paint(random, style.max_shiny_dropout);
  MaterialSpec material = sampleMaterial(random, kind);
  if (kind == MaterialKind::kGrating) {
    material.depth_dropout = static_cast<float>(random.uniform(0.3, 1.0) * style.max_shiny_dropout);
  }
  return material;
}

void sampleMaterials(SeededRandom& random, const DomainRandomization& style, bool outdoor,
                     Appearance& look) {
  // Training: the kinds real stairs failed on (terrazzo, carpet, granite, grating) weigh most.
  static const MaterialKind kTrainStairs[] = {
      MaterialKind::kCarpet,   MaterialKind::kCarpet,   MaterialKind::kTerrazzo,
      MaterialKind::kTerrazzo, MaterialKind::kGranite,  MaterialKind::kGranite,
      MaterialKind::kWood,     MaterialKind::kWood,     MaterialKind::kStone,
      MaterialKind::kConcrete, MaterialKind::kConcrete, MaterialKind::kTiles,
      MaterialKind::kPaint,    MaterialKind::kGrating};
  static const MaterialKind kTrainFloors[] = {
      MaterialKind::kTiles,   MaterialKind::kTiles,   MaterialKind::kConcrete,
      MaterialKind::kWood,    MaterialKind::kCarpet,  MaterialKind::kTerrazzo,
      MaterialKind::kGranite, MaterialKind::kStripes, MaterialKind::kPaint};
  static const MaterialKind kOutdoorFloors[] = {MaterialKind::kGrass,    MaterialKind::kGrass,
                                                MaterialKind::kConcrete, MaterialKind::kGranite,
                                                MaterialKind::kStripes,  MaterialKind::kStone};
  static const MaterialKind kHeldout[] = {MaterialKind::kMarble, MaterialKind::kBrick};
  const bool heldout = style.materials == StyleSet::kHeldout;
  look.stair =
      surface(random, heldout ? pick(random, kHeldout) : pick(random, kTrainStairs), style);
  look.floor = surface(random,
                       heldout   ? pick(random, kHeldout)
                       : outdoor ? pick(random, kOutdoorFloors)
                                 : pick(random, kTrainFloors),
                       style);
  look.walls =
      outdoor ? surface(random, random.chance(0.5) ? MaterialKind::kGrass : MaterialKind::kConcrete,
                        style)
              : paint(random, style.max_shiny_dropout);
  look.door =
      surface(random, random.chance(0.6) ? MaterialKind::kWood : MaterialKind::kPaint, style);
  look.box =
      surface(random, random.chance(0.5) ? MaterialKind::kWood : MaterialKind::kPaint, style);
  // Clothes (jeans, dark, khaki or any colour), shoes darker; rails of metal, wood or paint.
  look.person = sampleMaterial(random, MaterialKind::kCarpet);
  look.person.color =
      random.chance(0.5)
          ? cv::Vec3f(0.45f, 0.3f, 0.18f) * static_cast<float>(random.uniform(0.5, 1.2))
          : hue(random, random.uniform(0.0, 0.6), random.uniform(0.1, 0.8));
  look.person.secondary = times(look.person.color, 0.8);
  look.shoe =
      sampleMaterial(random, random.chance(0.5) ? MaterialKind::kRubber : MaterialKind::kPaint);
  look.shoe.color = times(look.shoe.color, random.uniform(0.2, 1.0));
  look.rail = random.chance(0.4) ? sampleMaterial(random, MaterialKind::kWood)
                                 : paint(random, style.max_shiny_dropout);
  if (random.chance(0.4)) {
    look.rail.color = look.rail.secondary = grey(random.uniform(0.5, 0.85));  // steel
    look.rail.depth_dropout =
        static_cast<float>(random.uniform(0.2, 1.0) * style.max_shiny_dropout);
  }
  look.separate_ceiling = outdoor;
  if (outdoor) {
    // Sky: bright, bluish, nearly flat.
    look.ceiling = sampleMaterial(random, MaterialKind::kPaint);
    look.ceiling.color = {static_cast<float>(random.uniform(0.8, 1.0)),
                          static_cast<float>(random.uniform(0.7, 0.9)),
                          static_cast<float>(random.uniform(0.5, 0.85))};
    look.ceiling.secondary = look.ceiling.color;
  }
  // Nosing strips (rubber, dark or coloured) or edge trims (paint, metal) on treads and risers.
  const double trim = random.uniform01();
  if (trim < style.nosing_strip) {
    look.trim = sampleMaterial(random, MaterialKind::kRubber);
    look.trim_depth = random.uniform(0.03, 0.07);
    look.trim_height = random.chance(0.5) ? random.uniform(0.01, 0.04) : 0.0;
  } else if (trim < style.nosing_strip + style.edge_trim) {
    look.trim = paint(random, style.max_shiny_dropout);
    look.trim.color = random.chance(0.5)
                          ? cv::Vec3f(0.1f, 0.8f, 0.9f)  // safety yellow
                          : hue(random, random.uniform(0.0, 1.0), random.uniform(0.1, 1.0));
    look.trim.secondary = look.trim.color;
    look.trim_depth = random.uniform(0.015, 0.06);
    look.trim_height = random.chance(0.6) ? random.uniform(0.01, 0.04) : 0.0;
  }
  if (random.chance(style.worn)) {
    look.stair.wear = static_cast<float>(random.uniform(0.3, 1.0));
    look.floor.wear = static_cast<float>(random.uniform(0.0, 1.0));
  }
}

void sampleLight(SeededRandom& random, const DomainRandomization& style, bool outdoor,
                 Appearance& look) {
  CameraEffects& camera = look.camera_effects;
  const double azimuth = random.uniform(-M_PI, M_PI);
  double elevation = random.uniform(30.0, 80.0) / kDegrees;
  if (style.lighting == StyleSet::kHeldout) {
    if (random.chance(0.6)) {
      // Night, the only light a lamp at the camera.
      look.lighting = LightingLevel::kHeadlamp;
      look.ambient = random.uniform(0.01, 0.05);
      look.diffuse = random.uniform(0.8, 1.4);
      look.light_falloff = random.uniform(0.05, 0.3);
      look.rgb_noise_sigma = random.uniform(3.0, style.max_rgb_noise);
    } else {
      // Sodium-orange or cold blue-green light: white balance far beyond training's.
      look.lighting = LightingLevel::kDim;
      look.ambient = random.uniform(0.25, 0.5);
      look.diffuse = random.uniform(0.25, 0.5);
      look.light_falloff = random.uniform(0.0, 0.03);
      look.rgb_noise_sigma = random.uniform(2.0, 6.0);
      const bool sodium = random.chance(0.5);
      camera.white_balance = sodium ? cv::Vec3f(static_cast<float>(random.uniform(0.3, 0.5)),
                                                static_cast<float>(random.uniform(0.7, 0.85)),
                                                static_cast<float>(random.uniform(1.2, 1.4)))
                                    : cv::Vec3f(static_cast<float>(random.uniform(1.25, 1.45)),
                                                static_cast<float>(random.uniform(1.0, 1.15)),
                                                static_cast<float>(random.uniform(0.5, 0.7)));
    }
  } else {
    const double level = random.uniform01();
    const double sun = outdoor ? std::max(style.sun, 0.6) : style.sun;
    if (level < sun) {
      look.lighting = LightingLevel::kSun;
      look.sun_shadows = true;
      look.ambient = random.uniform(0.15, 0.35);
      look.diffuse = random.uniform(0.7, 1.1);
      look.light_falloff = 0.0;
      look.rgb_noise_sigma = random.uniform(1.0, 3.0);
      elevation = random.uniform(20.0, 65.0) / kDegrees;
    } else if (level < sun + 0.45 * (1.0 - sun)) {
      look.lighting = LightingLevel::kAmbient;
      look.ambient = random.uniform(0.4, 0.6);
      look.diffuse = random.uniform(0.35, 0.6);
      look.light_falloff = random.uniform(0.0, 0.01);
      look.rgb_noise_sigma = random.uniform(1.0, 3.0);
    } else if (level < sun + 0.75 * (1.0 - sun)) {
      look.lighting = LightingLevel::kDim;
      look.ambient = random.uniform(0.15, 0.32);
      look.diffuse = random.uniform(0.15, 0.35);
      look.light_falloff = random.uniform(0.01, 0.04);
      look.rgb_noise_sigma = random.uniform(2.0, 6.0);
    } else {
      look.lighting = LightingLevel::kDark;
      look.ambient = random.uniform(0.04, 0.13);
      look.diffuse = random.uniform(0.05, 0.16);
      look.light_falloff = random.uniform(0.03, 0.1);
      look.rgb_noise_sigma = random.uniform(3.0, style.max_rgb_noise);
    }
    const double wb = style.max_white_balance;
    camera.white_balance = {static_cast<float>(random.uniform(1.0 - wb, 1.0 + wb)), 1.0f,
                            static_cast<float>(random.uniform(1.0 - wb, 1.0 + wb))};
  }
  look.light_direction = {std::cos(elevation) * std::cos(azimuth),
                          std::cos(elevation) * std::sin(azimuth), std::sin(elevation)};
  look.blur_sigma = random.uniform(0.3, 1.2);
  camera.exposure =
      std::pow(2.0, random.uniform(-style.max_exposure_stops, style.max_exposure_stops));
  if (random.chance(style.vignetting))
    camera.vignetting = random.uniform(0.1, style.max_vignetting);
  if (random.chance(style.motion_blur)) {
    camera.motion_blur_px = random.uniform(2.0, style.max_motion_blur_px);
    camera.motion_blur_angle_deg = random.uniform(0.0, 180.0);
  }
  if (random.chance(style.jpeg)) {
    camera.jpeg_quality = random.integer(style.min_jpeg_quality, style.max_jpeg_quality);
  }
}

}  // namespace

void sampleRandomizedMaterial(SeededRandom& random, MaterialSpec& material) {
  switch (material.kind) {
    case MaterialKind::kGranite: {
      static const cv::Vec3f kBases[] = {
          {0.5f, 0.5f, 0.52f}, {0.45f, 0.47f, 0.6f}, {0.22f, 0.22f, 0.24f}, {0.62f, 0.62f, 0.6f}};
      material.color = times(kBases[random.integer(0, 3)], random.uniform(0.8, 1.2));
      material.secondary = times(material.color, random.uniform(0.6, 1.3));
      material.scale = static_cast<float>(random.uniform(0.02, 0.045));
      break;
    }
    case MaterialKind::kTerrazzo: {
      material.color = times({0.7f, 0.72f, 0.74f}, random.uniform(0.7, 1.25));
      material.secondary = hue(random, random.uniform(0.0, 0.5), random.uniform(0.3, 0.8));
      material.scale = static_cast<float>(random.uniform(0.006, 0.02));
      break;
    }
    case MaterialKind::kGrating:
      material.color = grey(random.uniform(0.45, 0.75));
      material.secondary = grey(random.uniform(0.03, 0.15));
      material.scale = static_cast<float>(random.uniform(0.03, 0.06));
      break;
    case MaterialKind::kRubber:
      material.color = random.chance(0.7) ? grey(random.uniform(0.04, 0.14))
                                          : hue(random, 0.7, random.uniform(0.4, 0.9));
      material.secondary = material.color;
      material.scale = static_cast<float>(random.uniform(0.005, 0.012));
      break;
    case MaterialKind::kGrass:
      material.color = times({0.12f, 0.42f, 0.25f}, random.uniform(0.6, 1.3));
      material.secondary = times({0.08f, 0.28f, 0.24f}, random.uniform(0.6, 1.3));
      break;
    case MaterialKind::kStripes: {
      // Zebra markings (white on asphalt, bands ~0.5 m) or painted stripes (any colour).
      const bool zebra = random.chance(0.6);
      material.color =
          zebra ? grey(random.uniform(0.75, 0.95)) : hue(random, 0.8, random.uniform(0.5, 0.95));
      material.secondary = grey(random.uniform(0.12, 0.3));
      material.scale =
          static_cast<float>(zebra ? random.uniform(0.4, 0.6) : random.uniform(0.05, 0.2));
      break;
    }
    case MaterialKind::kMarble:
      material.color = times({0.88f, 0.9f, 0.92f}, random.uniform(0.8, 1.08));
      material.secondary = grey(random.uniform(0.3, 0.6));
      material.scale = static_cast<float>(random.uniform(0.05, 0.2));
      material.depth_dropout = static_cast<float>(random.uniform(0.0, 0.2));
      break;
    case MaterialKind::kBrick:
    default:
      material.color = times({0.22f, 0.3f, 0.6f}, random.uniform(0.6, 1.2));
      material.secondary = grey(random.uniform(0.55, 0.8));
      material.scale = static_cast<float>(random.uniform(0.2, 0.26));
      break;
  }
}

void sampleRandomizedAppearance(SeededRandom& random, const DomainRandomization& style,
                                bool outdoor, Appearance& look) {
  sampleMaterials(random, style, outdoor, look);
  sampleLight(random, style, outdoor, look);
}

void sampleDepthArtefacts(SeededRandom& random, const DomainRandomization& style,
                          Appearance& look) {
  look.depth_noise_k = random.uniform(1.5, style.max_depth_noise_k);
  if (!random.chance(style.depth_artefacts)) return;
  DepthArtefacts& depth = look.depth_artefacts;
  depth.max_shadow_px = random.integer(0, style.max_shadow_px);
  depth.flying_pixels = random.uniform(0.0, style.max_flying_pixels);
  depth.disparity_step_px =
      random.uniform(style.min_disparity_step_px, style.max_disparity_step_px);
}

}  // namespace synth
}  // namespace stairnet
