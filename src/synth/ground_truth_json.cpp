#include "stairnet/synth/ground_truth_json.hpp"

#include <cmath>

namespace stairnet {
namespace synth {

namespace {

void writeVector(JsonWriter& json, const Eigen::Vector3d& v) {
  const double values[3] = {v.x(), v.y(), v.z()};
  json.numbers(values, 3);
}

void writePlane(JsonWriter& json, const Plane& plane) {
  const double values[4] = {plane.normal.x(), plane.normal.y(), plane.normal.z(), plane.offset};
  json.numbers(values, 4);
}

void writeSegment(JsonWriter& json, const Segment3& segment) {
  json.beginArray();
  writeVector(json, segment.start);
  writeVector(json, segment.end);
  json.endArray();
}

Segment3 transformSegment(const Segment3& segment, const Eigen::Isometry3d& b_from_a) {
  return {b_from_a * segment.start, b_from_a * segment.end};
}

void writeMaterial(JsonWriter& json, const MaterialSpec& material) {
  const double color[3] = {material.color[0], material.color[1], material.color[2]};
  const double secondary[3] = {material.secondary[0], material.secondary[1], material.secondary[2]};
  json.beginObject();
  json.key("kind").value(materialName(material.kind));
  json.key("color_bgr").numbers(color, 3);
  json.key("secondary_bgr").numbers(secondary, 3);
  json.key("scale").value(static_cast<double>(material.scale));
  json.key("seed").value(static_cast<unsigned long long>(material.seed));
  json.endObject();
}

void writePoint(JsonWriter& json, const cv::Point2f& point) {
  const double values[2] = {point.x, point.y};
  json.numbers(values, 2);
}

}  // namespace

void writePose(JsonWriter& json, const Eigen::Isometry3d& parent_from_child) {
  Eigen::Quaterniond q(parent_from_child.linear());
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();  // one sign for one rotation: w >= 0
  const double rotation[4] = {q.x(), q.y(), q.z(), q.w()};
  json.beginObject();
  json.key("translation");
  writeVector(json, parent_from_child.translation());
  json.key("rotation").numbers(rotation, 4);
  json.endObject();
}

void writeIntrinsics(JsonWriter& json, const PinholeIntrinsics& k) {
  json.beginObject();
  json.key("width").value(k.width);
  json.key("height").value(k.height);
  json.key("fx").value(k.fx);
  json.key("fy").value(k.fy);
  json.key("cx").value(k.cx);
  json.key("cy").value(k.cy);
  json.key("distortion_model").value("plumb_bob");
  json.key("distortion").numbers(std::vector<double>(5, 0.0));
  json.endObject();
}

void writeStairGeometry(JsonWriter& json, const StairGeometry& geometry) {
  const StairShape& shape = geometry.shape;
  json.beginObject();
  json.key("direction").value(directionName(geometry.direction));
  json.key("step_count").value(shape.step_count);
  json.key("rise").value(shape.rise);
  json.key("run").value(shape.run);
  json.key("width").value(shape.width);
  json.key("nosing").value(shape.nosing);
  json.key("nosing_thickness").value(shape.nosing > 0.0 ? shape.nosing_thickness : 0.0);
  json.key("landing_depth").value(shape.landing_depth);
  json.key("lower_floor_depth").value(shape.lower_floor_depth);
  json.key("side_walls").value(shape.side_walls);
  json.key("slope_deg").value(std::atan2(shape.rise, shape.run) * 180.0 / M_PI);
  // Domain randomization's flight variants, only when drawn (the base sampler's files stay).
  if (shape.open_risers) {
    json.key("open_risers").value(true);
    json.key("tread_thickness").value(shape.nosing_thickness);
    json.key("stringer_inset").value(shape.stringer_inset);
    json.key("stringer_size")
        .numbers(std::vector<double>{shape.stringer_width, shape.stringer_depth});
  }
  if (shape.mid_landing_step > 0) {
    json.key("mid_landing_step").value(shape.mid_landing_step);
    json.key("mid_landing_depth").value(shape.mid_landing_depth);
  }
  json.key("world_from_stair");
  writePose(json, geometry.world_from_stair);
  json.key("steps").beginArray();
  for (const StepGeometry& step : geometry.steps) {
    json.beginObject();
    json.key("index").value(step.index);
    json.key("is_landing").value(step.index == shape.step_count);
    if (step.index == shape.mid_landing_step) json.key("is_mid_landing").value(true);
    if (step.open_riser) json.key("open_riser").value(true);
    json.key("tread_depth").value(step.tread_depth);
    const double riser_range[2] = {step.riser_bottom, step.riser_top};
    json.key("riser_z_range_stair").numbers(riser_range, 2);
    json.key("riser_plane_stair");
    writePlane(json, step.riser);
    json.key("tread_plane_stair");
    writePlane(json, step.tread);
    json.key("nosing_stair");
    writeSegment(json, step.nosing);
    if (!step.open_riser) {
      json.key("concave_stair");
      writeSegment(json, step.concave);
    }
    json.key("riser_plane_world");
    writePlane(json, transformPlane(step.riser, geometry.world_from_stair));
    json.key("tread_plane_world");
    writePlane(json, transformPlane(step.tread, geometry.world_from_stair));
    json.key("nosing_world");
    writeSegment(json, transformSegment(step.nosing, geometry.world_from_stair));
    if (!step.open_riser) {
      json.key("concave_world");
      writeSegment(json, transformSegment(step.concave, geometry.world_from_stair));
    }
    if (shape.nosing > 0.0) {
      json.key("nosing_face_plane_stair");
      writePlane(json, step.nosing_face);
    }
    json.endObject();
  }
  json.endArray();
  json.endObject();
}

// Domain randomization's parameters (only in randomized scenes, so the base sampler's files
// stay as they were).
void writeRandomization(JsonWriter& json, const SceneParameters& p) {
  const Appearance& look = p.appearance;
  json.key("style").value(p.style);
  json.key("pose").value(p.pose);
  json.key("outdoor").value(p.outdoor);
  json.key("sun_shadows").value(look.sun_shadows);
  json.key("extra_materials").beginObject();
  json.key("person");
  writeMaterial(json, look.person);
  json.key("shoe");
  writeMaterial(json, look.shoe);
  json.key("rail");
  writeMaterial(json, look.rail);
  json.key("trim");
  writeMaterial(json, look.trim);
  json.key("ceiling");
  writeMaterial(json, look.separate_ceiling ? look.ceiling : look.walls);
  json.endObject();
  json.key("stair_wear").value(static_cast<double>(look.stair.wear));
  json.key("trim_depth").value(look.trim_depth);
  json.key("trim_height").value(look.trim_height);
  const CameraEffects& camera = look.camera_effects;
  json.key("camera_effects").beginObject();
  json.key("exposure").value(camera.exposure);
  json.key("white_balance_bgr")
      .numbers(std::vector<double>{camera.white_balance[0], camera.white_balance[1],
                                   camera.white_balance[2]});
  json.key("vignetting").value(camera.vignetting);
  json.key("motion_blur_px").value(camera.motion_blur_px);
  json.key("motion_blur_angle_deg").value(camera.motion_blur_angle_deg);
  json.key("jpeg_quality").value(camera.jpeg_quality);
  json.endObject();
  const DepthArtefacts& depth = look.depth_artefacts;
  json.key("depth_artefacts").beginObject();
  json.key("max_shadow_px").value(depth.max_shadow_px);
  json.key("flying_pixels").value(depth.flying_pixels);
  json.key("disparity_step_px").value(depth.disparity_step_px);
  json.endObject();
  static const char* const kOccluderNames[] = {"person", "shoe", "rail"};
  json.key("occluders").beginArray();
  for (const Occluder& box : p.occluders) {
    json.beginObject();
    json.key("kind").value(kOccluderNames[static_cast<int>(box.kind)]);
    json.key("center_stair");
    writeVector(json, box.center);
    json.key("size");
    writeVector(json, box.size);
    json.key("yaw_deg").value(box.yaw_deg);
    json.key("pitch_deg").value(box.pitch_deg);
    json.endObject();
  }
  json.endArray();
}

void writeSceneParameters(JsonWriter& json, const SceneParameters& p) {
  const Appearance& look = p.appearance;
  json.beginObject();
  json.key("seed").value(static_cast<unsigned long long>(p.seed));
  json.key("camera").beginObject();
  json.key("height").value(p.camera.height);
  json.key("pitch_deg").value(p.camera.pitch_deg);
  json.key("yaw_deg").value(p.camera.yaw_deg);
  json.key("roll_deg").value(p.camera.roll_deg);
  json.key("distance").value(p.camera.distance);
  json.key("lateral").value(p.camera.lateral);
  json.endObject();
  json.key("side_clearance").value(p.side_clearance);
  json.key("ceiling_height").value(p.ceiling_height);
  json.key("lighting").value(lightingName(look.lighting));
  json.key("ambient").value(look.ambient);
  json.key("diffuse").value(look.diffuse);
  json.key("light_falloff").value(look.light_falloff);
  json.key("light_direction_stair");
  writeVector(json, look.light_direction);
  json.key("rgb_noise_sigma").value(look.rgb_noise_sigma);
  json.key("blur_sigma").value(look.blur_sigma);
  json.key("depth_noise_k").value(look.depth_noise_k);
  json.key("materials").beginObject();
  json.key("stair");
  writeMaterial(json, look.stair);
  json.key("floor");
  writeMaterial(json, look.floor);
  json.key("walls");
  writeMaterial(json, look.walls);
  json.key("door");
  writeMaterial(json, look.door);
  json.key("box");
  writeMaterial(json, look.box);
  json.endObject();
  const Distractors& extra = p.distractors;
  json.key("distractors").beginObject();
  json.key("door").value(extra.door);
  if (extra.door) {
    json.key("door_offset").value(extra.door_offset);
    json.key("door_width").value(extra.door_width);
    json.key("door_height").value(extra.door_height);
  }
  json.key("box").value(extra.box);
  if (extra.box) {
    json.key("box_center_stair");
    writeVector(json, extra.box_center);
    json.key("box_size");
    writeVector(json, extra.box_size);
    json.key("box_yaw_deg").value(extra.box_yaw_deg);
  }
  json.key("tiled_floor").value(look.floor.kind == MaterialKind::kTiles);
  json.endObject();
  if (p.kind != SceneKind::kStair) json.key("kind").value(sceneKindName(p.kind));
  if (!p.style.empty()) writeRandomization(json, p);
  json.endObject();
}

void writeLines(JsonWriter& json, const std::vector<GroundTruthLine>& lines) {
  json.beginArray();
  for (const GroundTruthLine& line : lines) {
    json.beginObject();
    json.key("type").value(lineTypeName(line.line.type));
    json.key("class").value(static_cast<int>(line.line.type));
    json.key("step").value(line.step);
    json.key("start");
    writePoint(json, line.line.start);
    json.key("end");
    writePoint(json, line.line.end);
    json.endObject();
  }
  json.endArray();
}

std::string frameGroundTruthJson(const SyntheticFrame& frame, const FrameRecord& record) {
  JsonWriter json;
  json.beginObject();
  json.key("format").value("stairnet_synth ground truth v1");
  json.key("index").value(record.index);
  if (record.has_stamp) json.key("stamp").value(record.stamp);
  for (const auto& [name, pose] : record.poses) {
    json.key(name);
    writePose(json, pose);
  }
  json.key("files").beginObject();
  for (const auto& [role, path] : record.files) json.key(role).value(path);
  json.endObject();
  json.key("conventions").beginObject();
  json.key("pixels").value(
      "lines: continuous pixel coordinates (pixel i spans [i, i+1)); intrinsics: pixel centres at "
      "integer indices, ray = K^-1 [u v 1]");
  json.key("classes").value("0 background, 1 riser, 2 tread (the upper landing is the last tread)");
  json.key("stair_frame")
      .value("origin at the centre of step 1's nosing, x horizontal up the flight, y left, z up");
  json.key("world_frame").value("odom: z up; poses are parent_from_child");
  json.endObject();
  json.key("intrinsics");
  writeIntrinsics(json, frame.view.intrinsics);
  json.key("camera").beginObject();
  json.key("frame_id").value("camera_color_optical_frame");
  json.key("world_from_camera");
  writePose(json, frame.world_from_camera);
  json.key("stair_from_camera");
  writePose(json, frame.view.stair_from_camera);
  json.endObject();
  json.key("stair");
  writeStairGeometry(json, frame.geometry);
  json.key("lines");
  writeLines(json, frame.lines);
  if (record.letterbox != nullptr) {
    const Letterbox& box = *record.letterbox;
    json.key("letterbox").beginObject();
    json.key("input_size").value(box.inputSize());
    json.key("scale").value(box.scale());
    json.key("padding").numbers(std::vector<double>{static_cast<double>(box.padding().x),
                                                    static_cast<double>(box.padding().y)});
    json.endObject();
  }
  json.key("scene");
  writeSceneParameters(json, frame.parameters);
  json.endObject();
  return json.str() + "\n";
}

}  // namespace synth
}  // namespace stairnet
