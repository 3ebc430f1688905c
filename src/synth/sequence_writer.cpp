#include "stairnet/synth/sequence_writer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "stairnet/synth/camera_view.hpp"
#include "stairnet/synth/dataset_writer.hpp"
#include "stairnet/synth/frame_generator.hpp"
#include "stairnet/synth/ground_truth_json.hpp"
#include "stairnet/synth/json_writer.hpp"
#include "stairnet/synth/output_files.hpp"
#include "stairnet/synth/scene_sampler.hpp"
#include "stairnet/synth/seeded_random.hpp"
#include "stairnet/synth/stair_geometry.hpp"

namespace stairnet {
namespace synth {

namespace {

constexpr double kRadians = M_PI / 180.0;

void writeTransform(JsonWriter& json, const std::string& parent, const std::string& child,
                    const Eigen::Isometry3d& parent_from_child) {
  json.beginObject();
  json.key("parent").value(parent);
  json.key("child").value(child);
  json.key("transform");
  writePose(json, parent_from_child);
  json.endObject();
}

void writeVector(JsonWriter& json, const Eigen::Vector3d& v) {
  const double values[3] = {v.x(), v.y(), v.z()};
  json.numbers(values, 3);
}

}  // namespace

SequencePlan planSequence(const SequenceOptions& options) {
  SceneRanges ranges;
  if (options.direction == DirectionChoice::kAscending) ranges.probability_descending = 0.0;
  if (options.direction == DirectionChoice::kDescending) ranges.probability_descending = 1.0;
  SequencePlan plan;
  plan.scene =
      sampleScene(deriveSeed(options.seed, 0, 11), d435iColorIntrinsics(options.size), ranges);
  plan.scene.seed = options.seed;
  SeededRandom random(deriveSeed(options.seed, 0, 12));
  GaitParameters& gait = plan.gait;
  gait.speed = random.uniform(0.25, 0.5);
  gait.acceleration_time = random.uniform(0.6, 1.4);
  gait.body_height = random.uniform(0.38, 0.55);
  gait.gait_frequency = random.uniform(1.4, 2.2);
  gait.bob_amplitude = random.uniform(0.01, 0.025);
  gait.roll_amplitude_deg = random.uniform(1.0, 2.5);
  gait.pitch_amplitude_deg = random.uniform(0.5, 1.5);
  gait.yaw_amplitude_deg = random.uniform(0.5, 1.5);
  gait.lateral_sway = random.uniform(0.005, 0.015);
  gait.start_distance = random.uniform(1.5, 3.0);
  StairShape& stair = plan.scene.stair;
  const double half_width = 0.5 * stair.width;
  const double lateral_limit = std::max(0.0, half_width - 0.3);
  gait.lateral_offset =
      std::clamp(random.uniform(-0.25, 0.25) * stair.width, -lateral_limit, lateral_limit);
  gait.heading_offset_deg = random.uniform(-5.0, 5.0);

  // The room must hold the whole walk: open behind the start, a landing (or lower floor) to
  // walk out onto.
  if (plan.scene.direction == StairDirection::kAscending) {
    stair.lower_floor_depth = gait.start_distance + 2.0;
    stair.landing_depth = std::max(stair.landing_depth, 1.5);
  } else {
    stair.landing_depth = gait.start_distance + 2.0;
    stair.lower_floor_depth = std::max(stair.lower_floor_depth, 2.5);
  }
  Distractors& extra = plan.scene.distractors;
  const double box_radius = 0.5 * std::hypot(extra.box_size.x(), extra.box_size.y());
  if (extra.box && std::fabs(extra.box_center.y() - gait.lateral_offset) < box_radius + 0.45) {
    extra.box = false;  // it would stand in the robot's way
  }

  const double mount_pitch = random.uniform(15.0, 30.0);  // downwards
  plan.rig.base_from_link = Eigen::Translation3d(0.28, 0.0, 0.05) *
                            Eigen::AngleAxisd(mount_pitch * kRadians, Eigen::Vector3d::UnitY());
  plan.rig.link_from_color = linkFromOptical();
  plan.rig.link_from_imu = Eigen::Translation3d(-0.01, -0.006, 0.005) * linkFromOptical();

  // The scene's camera placement describes the start pose (informational for sequences).
  CameraPlacement& camera = plan.scene.camera;
  camera.height = gait.body_height + 0.05;
  camera.pitch_deg = -mount_pitch;
  camera.yaw_deg = gait.heading_offset_deg;
  camera.roll_deg = 0.0;
  camera.distance = gait.start_distance - 0.28;
  camera.lateral = gait.lateral_offset;
  return plan;
}

void writeSequence(const SequenceOptions& options, const std::function<void(int)>& progress) {
  if (options.out_dir.empty()) throw std::invalid_argument("writeSequence: no output folder");
  if (options.frames <= 0) throw std::invalid_argument("writeSequence: frames must be positive");
  if (!(options.rate > 0.0) || !(options.imu_rate > 0.0)) {
    throw std::invalid_argument("writeSequence: rate and imu_rate must be positive");
  }
  const std::string& root = options.out_dir;
  for (const char* folder : {"rgb", "depth", "gt_masks", "gt_depth", "ground_truth"}) {
    makeFolder(root + "/" + folder);
  }
  const SequencePlan plan = planSequence(options);
  const LeggedTrajectory trajectory(plan.scene.stair, plan.scene.direction, plan.gait);
  const Eigen::Isometry3d odom_from_stair = trajectory.stairFromOdom().inverse();
  const Eigen::Isometry3d base_from_color = plan.rig.base_from_link * plan.rig.link_from_color;

  FrameGenerator generator;
  SyntheticFrame frame;
  std::vector<double> stamps;
  std::vector<Eigen::Isometry3d> odom_from_base;
  for (int i = 0; i < options.frames; ++i) {
    const double stamp = i / options.rate;
    const Eigen::Isometry3d stair_from_base = trajectory.stairFromBase(stamp);
    generator.render(plan.scene, stair_from_base * base_from_color, odom_from_stair,
                     deriveSeed(options.seed, static_cast<std::uint64_t>(i), 13), frame);
    const std::string name = DatasetWriter::sampleName(i);
    writeImage(root + "/rgb/" + name + ".png", frame.bgr);
    writeImage(root + "/depth/" + name + ".png", frame.depth_mm);
    writeImage(root + "/gt_masks/" + name + ".png", frame.class_mask);
    writeDepthMillimetres(root + "/gt_depth/" + name + ".png", frame.clean_depth);
    FrameRecord record;
    record.index = i;
    record.has_stamp = true;
    record.stamp = stamp;
    record.poses = {{"odom_from_base_link", trajectory.odomFromBase(stamp)}};
    record.files = {{"rgb", "rgb/" + name + ".png"},
                    {"depth", "depth/" + name + ".png"},
                    {"class_mask", "gt_masks/" + name + ".png"},
                    {"clean_depth_mm", "gt_depth/" + name + ".png"}};
    writeText(root + "/ground_truth/" + name + ".json", frameGroundTruthJson(frame, record));
    stamps.push_back(stamp);
    odom_from_base.push_back(trajectory.odomFromBase(stamp));
    if (progress) progress(i + 1);
  }

  JsonWriter json;
  json.beginObject();
  json.key("format").value("stairnet_synth sequence v1");
  json.key("seed").value(static_cast<unsigned long long>(options.seed));
  json.key("rate").value(options.rate);
  json.key("frame_count").value(options.frames);
  json.key("depth_scale").value(0.001);
  json.key("color_frame_id").value("camera_color_optical_frame");
  json.key("intrinsics");
  writeIntrinsics(json, frame.view.intrinsics);
  json.key("frames").beginArray();
  for (int i = 0; i < options.frames; ++i) {
    const std::string name = DatasetWriter::sampleName(i);
    json.beginObject();
    json.key("index").value(i);
    json.key("stamp").value(stamps[static_cast<std::size_t>(i)]);
    json.key("rgb").value("rgb/" + name + ".png");
    json.key("depth").value("depth/" + name + ".png");
    json.key("ground_truth").value("ground_truth/" + name + ".json");
    json.key("odom_from_base_link");
    writePose(json, odom_from_base[static_cast<std::size_t>(i)]);
    json.endObject();
  }
  json.endArray();
  json.key("static_transforms").beginArray();
  writeTransform(json, "base_link", "camera_link", plan.rig.base_from_link);
  writeTransform(json, "camera_link", "camera_color_optical_frame", plan.rig.link_from_color);
  writeTransform(json, "camera_link", "camera_imu_optical_frame", plan.rig.link_from_imu);
  json.endArray();

  const Eigen::Isometry3d base_from_imu = plan.rig.base_from_link * plan.rig.link_from_imu;
  SeededRandom imu_noise(deriveSeed(options.seed, 0, 14));
  const double accel_sigma = options.imu_noise ? 0.02 : 0.0;
  const double gyro_sigma = options.imu_noise ? 0.002 : 0.0;
  const double last_stamp = stamps.back();
  const int imu_count = static_cast<int>(std::floor(last_stamp * options.imu_rate + 1e-9)) + 1;
  json.key("imu").beginObject();
  json.key("frame_id").value("camera_imu_optical_frame");
  json.key("rate").value(options.imu_rate);
  json.key("accel_noise_sigma").value(accel_sigma);
  json.key("gyro_noise_sigma").value(gyro_sigma);
  json.key("samples").beginArray();
  for (int j = 0; j < imu_count; ++j) {
    ImuSample sample = trajectory.imu(j / options.imu_rate, base_from_imu);
    for (int axis = 0; axis < 3; ++axis) {
      sample.angular_velocity[axis] += imu_noise.normal(0.0, gyro_sigma);
      sample.linear_acceleration[axis] += imu_noise.normal(0.0, accel_sigma);
    }
    json.beginObject();
    json.key("stamp").value(sample.time);
    json.key("angular_velocity");
    writeVector(json, sample.angular_velocity);
    json.key("linear_acceleration");
    writeVector(json, sample.linear_acceleration);
    json.endObject();
  }
  json.endArray();
  json.endObject();
  json.key("gait").beginObject();
  json.key("speed").value(plan.gait.speed);
  json.key("body_height").value(plan.gait.body_height);
  json.key("gait_frequency").value(plan.gait.gait_frequency);
  json.key("bob_amplitude").value(plan.gait.bob_amplitude);
  json.key("start_distance").value(plan.gait.start_distance);
  json.endObject();
  json.key("stair");
  writeStairGeometry(json, frame.geometry);
  json.endObject();
  writeText(root + "/sequence.json", json.str() + "\n");
}

}  // namespace synth
}  // namespace stairnet
