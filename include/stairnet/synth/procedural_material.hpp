#pragma once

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

// Albedo (BGR, 0..1) of `material` at texture coordinates (s, t). s runs along the face's
// first edge (along the steps for risers and treads, so wood planks run across the flight).
inline cv::Vec3f materialAlbedo(const MaterialSpec& material, float s, float t) {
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
    case MaterialKind::kPaint:
    default: {
      const float cloud = valueNoise(s * 1.2f, t * 1.2f, seed);
      return mix(material.color, material.secondary, 0.25f * cloud);
    }
  }
}

}  // namespace synth
}  // namespace stairnet
