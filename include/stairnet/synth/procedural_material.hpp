#pragma once

#include <cmath>
#include <cstdint>

#include <opencv2/core.hpp>

#include "stairnet/synth/scene_parameters.hpp"

namespace stairnet {
namespace synth {

// Procedural surface albedo from texture coordinates in metres. Inline: the shader calls it
// once per pixel.
namespace material_detail {

inline std::uint32_t hashCell(int x, int y, std::uint32_t seed) {
  std::uint32_t h = static_cast<std::uint32_t>(x) * 0x8DA6B343u ^
                    static_cast<std::uint32_t>(y) * 0xD8163841u ^ seed * 0xCB1AB31Fu;
  h ^= h >> 13;
  h *= 0x5BD1E995u;
  h ^= h >> 15;
  return h;
}

inline float hashUnit(int x, int y, std::uint32_t seed) {
  return static_cast<float>(hashCell(x, y, seed) >> 8) * (1.0f / 16777216.0f);
}

inline int floorToInt(float x) {
  const int i = static_cast<int>(x);
  return i - (x < static_cast<float>(i) ? 1 : 0);
}

// Smooth value noise in [0, 1) with one lattice cell per unit.
inline float valueNoise(float x, float y, std::uint32_t seed) {
  const int xi = floorToInt(x), yi = floorToInt(y);
  float fx = x - static_cast<float>(xi), fy = y - static_cast<float>(yi);
  fx = fx * fx * (3.0f - 2.0f * fx);
  fy = fy * fy * (3.0f - 2.0f * fy);
  const float a = hashUnit(xi, yi, seed), b = hashUnit(xi + 1, yi, seed);
  const float c = hashUnit(xi, yi + 1, seed), d = hashUnit(xi + 1, yi + 1, seed);
  return a + (b - a) * fx + (c - a) * fy + (a - b - c + d) * fx * fy;
}

inline float fraction(float x) { return x - static_cast<float>(floorToInt(x)); }

inline cv::Vec3f mix(const cv::Vec3f& a, const cv::Vec3f& b, float t) { return a + (b - a) * t; }

}  // namespace material_detail

// Chips of a few colours on a base (terrazzo, granite): in each lattice cell of `cell` metres a
// chip of random size at a random place; `dense` is the share of cells that hold one.
inline cv::Vec3f chips(const MaterialSpec& material, float s, float t, float cell, float dense,
                       std::uint32_t seed) {
  using namespace material_detail;
  const float cs = s / cell, ct = t / cell;
  const int ci = floorToInt(cs), cj = floorToInt(ct);
  const std::uint32_t h = hashCell(ci, cj, seed);
  if (static_cast<float>(h & 0xFF) * (1.0f / 256.0f) >= dense) return material.color;
  const float cx = 0.25f + 0.5f * static_cast<float>((h >> 8) & 0xFF) * (1.0f / 256.0f);
  const float cy = 0.25f + 0.5f * static_cast<float>((h >> 16) & 0xFF) * (1.0f / 256.0f);
  const float radius = 0.2f + 0.25f * static_cast<float>((h >> 24) & 0xF) * (1.0f / 16.0f);
  const float dx = cs - static_cast<float>(ci) - cx, dy = ct - static_cast<float>(cj) - cy;
  if (dx * dx + dy * dy > radius * radius) return material.color;
  // Chip colours: the secondary colour, near black, near white, or a warm tone.
  switch (h >> 30) {
    case 0:
      return material.secondary;
    case 1:
      return {0.1f, 0.1f, 0.12f};
    case 2:
      return {0.92f, 0.92f, 0.9f};
    default:
      return {0.3f, 0.38f, 0.62f};
  }
}

// Albedo of the base patterns (no wear).
inline cv::Vec3f patternAlbedo(const MaterialSpec& material, float s, float t) {
  using namespace material_detail;
  const std::uint32_t seed = material.seed;
  const float scale = material.scale > 0.0f ? material.scale : 0.3f;
  switch (material.kind) {
    case MaterialKind::kWood: {
      const float plank = t / scale;
      const int plank_index = floorToInt(plank);
      const float grain = valueNoise(s * 2.5f + 13.0f * plank_index, t * 45.0f, seed);
      const float tone = hashUnit(plank_index, 7, seed);
      cv::Vec3f color = mix(material.color, material.secondary, 0.55f * grain + 0.35f * tone);
      // Dark seams between planks.
      if (fraction(plank) < 0.04f) color *= 0.55f;
      return color;
    }
    case MaterialKind::kStone: {
      const float mottle = 0.65f * valueNoise(s * 4.0f, t * 4.0f, seed) +
                           0.35f * valueNoise(s * 19.0f, t * 19.0f, seed + 1);
      return mix(material.color, material.secondary, mottle);
    }
    case MaterialKind::kCarpet: {
      const float pile = hashUnit(floorToInt(s * 350.0f), floorToInt(t * 350.0f), seed);
      const float shade = valueNoise(s * 1.5f, t * 1.5f, seed + 2);
      return mix(material.color, material.secondary, 0.3f * shade + 0.45f * pile);
    }
    case MaterialKind::kConcrete: {
      const float cloud = valueNoise(s * 2.2f, t * 2.2f, seed);
      const float speckle = hashUnit(floorToInt(s * 250.0f), floorToInt(t * 250.0f), seed + 3);
      return mix(material.color, material.secondary, 0.6f * cloud + 0.3f * speckle);
    }
    case MaterialKind::kTiles: {
      const float ts = s / scale, tt = t / scale;
      // Grout about 6 mm wide: the straight dark lines that look like stair edges.
      const float grout = 0.006f / scale;
      if (fraction(ts) < grout || fraction(tt) < grout) return material.secondary;
      const float tone = hashUnit(floorToInt(ts), floorToInt(tt), seed);
      return material.color * (0.9f + 0.2f * tone);
    }
    case MaterialKind::kGranite: {
      // Fine three-tone grain over a faint mottle: "salt and pepper" at 2-4 mm.
      const float grain =
          hashUnit(floorToInt(s / (0.1f * scale)), floorToInt(t / (0.1f * scale)), seed);
      const float mottle = valueNoise(s * 6.0f, t * 6.0f, seed + 5);
      cv::Vec3f color = mix(material.color, material.secondary, 0.35f * mottle);
      if (grain < 0.22f) return color * 0.35f;
      if (grain > 0.86f) return mix(color, {0.95f, 0.95f, 0.95f}, 0.7f);
      return color;
    }
    case MaterialKind::kTerrazzo: {
      // Dense chips of 0.4-1.5 cm on a cement base, a faint cloud over all.
      const float cloud = valueNoise(s * 3.0f, t * 3.0f, seed + 6);
      const cv::Vec3f chip = chips(material, s, t, scale, 0.8f, seed);
      return chip * (0.9f + 0.2f * cloud);
    }
    case MaterialKind::kGrating: {
      // Bars `scale` apart, 25 % of the pitch wide, over dark holes.
      const float fs = fraction(s / scale), ft = fraction(t / (0.33f * scale));
      if (fs < 0.25f || ft < 0.25f) return material.color;
      return material.secondary;
    }
    case MaterialKind::kRubber: {
      // Ribs along the strip (s runs along the step).
      const float rib = fraction(t / scale);
      return rib < 0.5f ? material.color : material.color * 0.6f;
    }
    case MaterialKind::kGrass: {
      const float blade = hashUnit(floorToInt(s * 180.0f), floorToInt(t * 60.0f), seed);
      const float patch = valueNoise(s * 1.2f, t * 1.2f, seed + 7);
      return mix(material.color, material.secondary, 0.45f * blade + 0.45f * patch);
    }
    case MaterialKind::kStripes: {
      // Bands `scale` wide across s (zebra crossings, painted stripes): a straight, high
      // contrast edge every `scale` metres.
      const float band = fraction(s / (2.0f * scale));
      const float grit = hashUnit(floorToInt(s * 200.0f), floorToInt(t * 200.0f), seed);
      return (band < 0.5f ? material.color : material.secondary) * (0.92f + 0.16f * grit);
    }
    case MaterialKind::kMarble: {
      // Thin dark veins: where a warped sine crosses zero.
      const float warp = 4.0f * valueNoise(s * 2.0f, t * 2.0f, seed) +
                         2.0f * valueNoise(s * 5.0f, t * 5.0f, seed + 8);
      const float vein = std::fabs(std::sin((s + 0.6f * t) / scale + warp));
      const float cloud = valueNoise(s * 1.5f, t * 1.5f, seed + 9);
      const cv::Vec3f base = mix(material.color, material.color * 0.9f, cloud);
      return vein < 0.08f ? mix(base, material.secondary, 1.0f - vein / 0.08f) : base;
    }
    case MaterialKind::kBrick: {
      // Bricks `scale` long and scale/3 high, every other row shifted by half, 1 cm mortar.
      const float height = scale / 3.0f;
      const float row = t / height;
      const int row_index = floorToInt(row);
      const float along = s / scale + 0.5f * static_cast<float>(row_index & 1);
      const float mortar_s = 0.01f / scale, mortar_t = 0.01f / height;
      if (fraction(along) < mortar_s || fraction(row) < mortar_t) return material.secondary;
      const float tone = hashUnit(floorToInt(along), row_index, seed);
      return material.color * (0.8f + 0.35f * tone);
    }
    case MaterialKind::kPaint:
    default: {
      const float cloud = valueNoise(s * 1.2f, t * 1.2f, seed);
      return mix(material.color, material.secondary, 0.25f * cloud);
    }
  }
}

// Albedo (BGR, 0..1) of `material` at texture coordinates (s, t). s runs along the face's
// first edge (along the steps for risers and treads, so wood planks run across the flight).
inline cv::Vec3f materialAlbedo(const MaterialSpec& material, float s, float t) {
  using namespace material_detail;
  const cv::Vec3f color = patternAlbedo(material, s, t);
  if (material.wear <= 0.0f) return color;
  // Dirt: darker blotches at 10-50 cm, and scuffs (dark specks) of 4 mm.
  const float blotch = valueNoise(s * 3.0f, t * 3.0f, material.seed + 11);
  const float scuff = hashUnit(floorToInt(s * 250.0f), floorToInt(t * 250.0f), material.seed + 12);
  float dim = 1.0f - 0.45f * material.wear * blotch * blotch;
  if (scuff < 0.03f * material.wear) dim *= 0.6f;
  return color * dim;
}

}  // namespace synth
}  // namespace stairnet
