#include "scene_dump.hpp"

#include <algorithm>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stairnet/class_mask.hpp"

namespace stairnet {

// Every step of one scene, estimated (in the stair frame of the ground truth) and true.
void dumpScene(const synth::SyntheticFrame& frame, const Truth& truth, const StairEstimate& e,
               const StairModelEstimator& estimator) {
  const StairModelDebug& debug = estimator.debug();
  const synth::StairShape& shape = frame.geometry.shape;
  std::printf(
      "truth: %d steps rise %.4f run %.4f width %.3f nosing %.3f %s, camera h %.2f pitch "
      "%.1f yaw %.1f, visible %d\n",
      shape.step_count, shape.rise, shape.run, shape.width, shape.nosing,
      shape.side_walls ? "walls" : "open", frame.parameters.camera.height,
      frame.parameters.camera.pitch_deg, frame.parameters.camera.yaw_deg,
      static_cast<int>(truth.visible.size()));
  // Pixels with depth per true step and class (what the geometry had to work with).
  std::vector<int> tread_pixels(32, 0), riser_pixels(32, 0);
  for (int v = 0; v < frame.step_mask.rows; ++v) {
    for (int u = 0; u < frame.step_mask.cols; ++u) {
      const int step = std::min(31, static_cast<int>(frame.step_mask.at<std::uint8_t>(v, u)));
      if (step == 0 || frame.depth_mm.at<std::uint16_t>(v, u) == 0) continue;
      const auto surface = frame.class_mask.at<std::uint8_t>(v, u);
      if (surface == kTread) ++tread_pixels[static_cast<std::size_t>(step)];
      if (surface == kRiser) ++riser_pixels[static_cast<std::size_t>(step)];
    }
  }
  std::printf("true pixels (step: tread/riser):");
  for (int k = 1; k < 32; ++k) {
    if (tread_pixels[static_cast<std::size_t>(k)] + riser_pixels[static_cast<std::size_t>(k)] > 0) {
      std::printf(" %d:%d/%d", k, tread_pixels[static_cast<std::size_t>(k)],
                  riser_pixels[static_cast<std::size_t>(k)]);
    }
  }
  std::printf("\n");
  std::printf("fragments: %zu treads, %zu risers, %.2f + %.2f ms\n", debug.treads.size(),
              debug.risers.size(), debug.segment_ms, debug.model_ms);
  for (const auto* list : {&debug.treads, &debug.risers}) {
    for (const SurfaceFragment& f : *list) {
      const Eigen::Vector3d c = truth.stair_from_world * f.fit.centroid;
      std::printf("  %s %6d pts inliers %5.1f%% rms %.4f centroid(stair) %.3f %.3f %.3f steps",
                  f.surface == kTread ? "tread" : "riser", f.count, 100.0 * f.inlierRatio(),
                  f.fit.residual_rms, c.x(), c.y(), c.z());
      // Which true steps the fragment's pixels belong to.
      std::vector<int> histogram(32, 0);
      const int* indices = estimator.segmenter(f.surface).indicesOf(f);
      const SurfacePoints& points = estimator.points(f.surface);
      for (int i = 0; i < f.count; ++i) {
        const cv::Point& p = points.pixels[static_cast<std::size_t>(indices[i])];
        ++histogram[std::min(31, static_cast<int>(frame.step_mask.at<std::uint8_t>(p)))];
      }
      for (int k = 0; k < 32; ++k) {
        if (histogram[k] > 0) std::printf(" %d:%d", k, histogram[k]);
      }
      int v_min = 100000, v_max = -1;
      double z_min = 1e9, z_max = -1e9, rz_min = 1e9, rz_max = -1e9;
      const Plane plane = f.fit.plane;
      const Eigen::Vector3d centre = frame.world_from_camera.translation();
      for (int i = 0; i < f.count; ++i) {
        const auto index = static_cast<std::size_t>(indices[i]);
        const cv::Point& p = points.pixels[index];
        v_min = std::min(v_min, p.y);
        v_max = std::max(v_max, p.y);
        const double z = (truth.stair_from_world * points.points[index].cast<double>()).z();
        z_min = std::min(z_min, z);
        z_max = std::max(z_max, z);
        const Eigen::Vector3d ray = points.ray(index).cast<double>();
        const double t = plane.rayParameter(centre, ray);
        const double rz = (truth.stair_from_world * (centre + t * ray)).z();
        rz_min = std::min(rz_min, rz);
        rz_max = std::max(rz_max, rz);
      }
      const Eigen::Vector3d n = truth.stair_from_world.linear() * plane.normal;
      std::printf(" | v %d..%d z %.3f..%.3f reproj %.3f..%.3f n %.3f %.3f %.3f sd %.4f\n", v_min,
                  v_max, z_min, z_max, rz_min, rz_max, n.x(), n.y(), n.z(), f.fit.normal_stddev);
    }
  }
  // Measured surfaces, in the estimate's stair axes (origin: the world's).
  for (const SurfaceSummary& s : debug.surfaces) {
    std::printf("  %s %6d pos %.4f low %.4f%s high %.4f%s right %.3f%s left %.3f%s\n",
                s.surface == kTread ? "TREAD" : "RISER", s.points, s.position, s.low,
                s.low_at_border ? "*" : "", s.high, s.high_at_border ? "*" : "", s.right,
                s.right_at_border ? "*" : "", s.left, s.left_at_border ? "*" : "");
  }
  cv::imwrite("/tmp/stair_eval_classes.png", frame.class_mask * 100);
  cv::imwrite("/tmp/stair_eval_steps.png", frame.step_mask * 20);
  cv::imwrite("/tmp/stair_eval_image.png", frame.bgr);
  for (const StairStepEstimate& s : e.steps) {
    const Eigen::Vector3d a = truth.stair_from_world * s.nosing_start;
    const Eigen::Vector3d b = truth.stair_from_world * s.nosing_end;
    std::printf(
        "  step %d rise %.4f run %.4f width %.4f | nosing x %.4f z %.4f y %.3f..%.3f | "
        "tread %d riser %d line %d\n",
        s.index, s.rise, s.run, s.width, 0.5 * (a.x() + b.x()), 0.5 * (a.z() + b.z()), a.y(), b.y(),
        s.tread_point_count, s.riser_point_count, s.nosing_from_line);
  }
}

void dumpNetworkViews(const synth::SyntheticFrame& frame, const Detection& detection,
                      const SurfaceClouds& filtered_clouds) {
  cv::Mat overlay = frame.bgr.clone();
  overlay.setTo(cv::Scalar(0, 0, 255), detection.class_mask == kRiser);
  overlay.setTo(cv::Scalar(255, 0, 0), detection.class_mask == kTread);
  cv::addWeighted(frame.bgr, 0.5, overlay, 0.5, 0.0, overlay);
  for (const StairLine& line : detection.lines) {
    cv::line(overlay, line.start, line.end,
             line.type == LineType::kConvex ? cv::Scalar(255, 255, 0) : cv::Scalar(0, 255, 255), 2);
  }
  cv::imwrite("/tmp/stair_eval_network.png", overlay);
  cv::Mat depth_view;
  frame.depth_mm.convertTo(depth_view, CV_8U, 255.0 / 4000.0);
  cv::imwrite("/tmp/stair_eval_depth.png", depth_view);
  // Filtered points: tread blue, riser red; on a pixel of another class white / green.
  cv::Mat filtered_view(frame.bgr.size(), CV_8UC3, cv::Scalar(0, 0, 0));
  for (const cv::Point& p : filtered_clouds.tread_pixels) {
    const bool right = frame.class_mask.at<std::uint8_t>(p) == kTread;
    filtered_view.at<cv::Vec3b>(p) = right ? cv::Vec3b(255, 0, 0) : cv::Vec3b(255, 255, 255);
  }
  for (const cv::Point& p : filtered_clouds.riser_pixels) {
    const bool right = frame.class_mask.at<std::uint8_t>(p) == kRiser;
    filtered_view.at<cv::Vec3b>(p) = right ? cv::Vec3b(0, 0, 255) : cv::Vec3b(0, 255, 0);
  }
  cv::imwrite("/tmp/stair_eval_filtered.png", filtered_view);
}

}  // namespace stairnet
