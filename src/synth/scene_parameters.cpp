#include "stairnet/synth/scene_parameters.hpp"

namespace stairnet {
namespace synth {

const char* directionName(StairDirection direction) {
  return direction == StairDirection::kAscending ? "ascending" : "descending";
}

const char* materialName(MaterialKind kind) {
  switch (kind) {
    case MaterialKind::kWood:
      return "wood";
    case MaterialKind::kStone:
      return "stone";
    case MaterialKind::kCarpet:
      return "carpet";
    case MaterialKind::kConcrete:
      return "concrete";
    case MaterialKind::kTiles:
      return "tiles";
    case MaterialKind::kPaint:
      return "paint";
    case MaterialKind::kGranite:
      return "granite";
    case MaterialKind::kTerrazzo:
      return "terrazzo";
    case MaterialKind::kGrating:
      return "grating";
    case MaterialKind::kRubber:
      return "rubber";
    case MaterialKind::kGrass:
      return "grass";
    case MaterialKind::kStripes:
      return "stripes";
    case MaterialKind::kMarble:
      return "marble";
    case MaterialKind::kBrick:
      return "brick";
  }
  return "unknown";
}

const char* lightingName(LightingLevel level) {
  switch (level) {
    case LightingLevel::kAmbient:
      return "ambient";
    case LightingLevel::kDim:
      return "dim";
    case LightingLevel::kDark:
      return "dark";
    case LightingLevel::kSun:
      return "sun";
    case LightingLevel::kHeadlamp:
      return "headlamp";
  }
  return "unknown";
}

const char* sceneKindName(SceneKind kind) {
  switch (kind) {
    case SceneKind::kStair:
      return "stair";
    case SceneKind::kFloor:
      return "floor";
    case SceneKind::kRamp:
      return "ramp";
    case SceneKind::kFurniture:
      return "furniture";
    case SceneKind::kWall:
      return "wall";
    case SceneKind::kDoorway:
      return "doorway";
  }
  return "unknown";
}

PinholeIntrinsics d435iColorIntrinsics(cv::Size size) {
  PinholeIntrinsics k;
  k.fx = 615.0;
  k.fy = 615.0;
  k.cx = 320.0;
  k.cy = 240.0;
  k.width = 640;
  k.height = 480;
  if (size == k.size()) return k;
  return k.scaledTo(size);
}

}  // namespace synth
}  // namespace stairnet
