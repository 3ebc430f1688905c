// stairnet_detect: runs the core pipeline (no ROS) on one image, optionally with aligned depth,
// prints what it found and optionally writes an annotated image.
//
//   stairnet_detect --model M.onnx --image RGB.png [--depth D.png --fx F --fy F --cx C --cy C]
//                   [--device cpu] [--allow-fallback] [--out annotated.png] [--mask mask.png]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "stairnet/pipeline.hpp"

namespace {

using stairnet::ColorOrder;
using stairnet::Detection;
using stairnet::LineType;

constexpr int kUsageError = 2;

const char* const kUsage =
    "usage: stairnet_detect --model M.onnx --image RGB.png\n"
    "                       [--depth D.png --fx F --fy F --cx C --cy C]\n"
    "                       [--device cpu|cuda|cuda_fp16|openvino|vulkan] [--allow-fallback]\n"
    "                       [--out annotated.png] [--mask mask.png]\n"
    "  --depth  aligned depth image: 16-bit PNG in millimetres (0 = invalid) or a 32-bit float\n"
    "           image in metres, with the depth camera's intrinsics --fx --fy --cx --cy\n"
    "  --out    the image with risers tinted red, treads blue, convex lines blue and concave\n"
    "           lines red\n"
    "  --mask   the class mask at the image's size: 8-bit, 0 background, 1 riser, 2 tread\n";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct Arguments {
  std::string model;
  std::string image;
  std::string depth;
  std::string device = "cpu";
  std::string out;
  std::string mask;
  bool allow_fallback = false;
  std::optional<double> fx, fy, cx, cy;
};

double parseDouble(const std::string& flag, const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (text.empty() || *end != '\0') throw UsageError(flag + " needs a number, got '" + text + "'");
  return value;
}

Arguments parseArguments(int argc, char** argv) {
  Arguments args;
  std::map<std::string, std::string*> strings = {
      {"--model", &args.model},   {"--image", &args.image}, {"--depth", &args.depth},
      {"--device", &args.device}, {"--out", &args.out},     {"--mask", &args.mask}};
  std::map<std::string, std::optional<double>*> numbers = {
      {"--fx", &args.fx}, {"--fy", &args.fy}, {"--cx", &args.cx}, {"--cy", &args.cy}};
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      std::cout << kUsage;
      std::exit(0);
    }
    if (flag == "--allow-fallback") {
      args.allow_fallback = true;
      continue;
    }
    if (i + 1 >= argc) throw UsageError(flag + " needs a value");
    const std::string value = argv[++i];
    if (const auto s = strings.find(flag); s != strings.end()) {
      *s->second = value;
    } else if (const auto n = numbers.find(flag); n != numbers.end()) {
      *n->second = parseDouble(flag, value);
    } else {
      throw UsageError("unknown option " + flag);
    }
  }
  if (args.model.empty() || args.image.empty())
    throw UsageError("--model and --image are required");
  if (!args.depth.empty() && !(args.fx && args.fy && args.cx && args.cy)) {
    throw UsageError("--depth needs the depth camera's intrinsics --fx --fy --cx --cy");
  }
  return args;
}

void printDetection(const stairnet::ModelInfo& info, const Detection& detection) {
  std::printf("model     %s\n", info.path.c_str());
  std::printf("          device %s, input %dx%d, grid %dx%d", computeDeviceName(info.device),
              info.input_size, info.input_size, info.grid_rows, info.grid_cols);
  if (info.width > 0.0) std::printf(", width %g", info.width);
  std::printf("\n");
  const auto provenance = info.metadata.find("stairnet.training_data");
  if (provenance != info.metadata.end() && !provenance->second.empty()) {
    std::printf("          trained on: %s\n", provenance->second.c_str());
  }
  const stairnet::Letterbox& letterbox = detection.letterbox;
  std::printf("frame     %dx%d, letterbox padding (%d, %d), scale %.4f\n",
              letterbox.imageSize().width, letterbox.imageSize().height, letterbox.padding().x,
              letterbox.padding().y, letterbox.scale());

  int cells[stairnet::kLineTypeCount] = {0, 0};
  for (const auto& cell : detection.cells) ++cells[static_cast<int>(cell.type)];
  std::printf("cells     %d convex, %d concave above the reporting threshold\n", cells[0],
              cells[1]);
  std::printf("lines     %zu\n", detection.lines.size());
  for (const auto& line : detection.lines) {
    std::printf(
        "  %-7s (%7.1f, %6.1f) - (%7.1f, %6.1f)  length %6.1f px  confidence %.3f  "
        "cells %d\n",
        lineTypeName(line.type), line.start.x, line.start.y, line.end.x, line.end.y, line.length(),
        line.confidence, line.cell_count);
  }
  if (!detection.class_mask.empty()) {
    const double total = static_cast<double>(detection.class_mask.total());
    const int riser = cv::countNonZero(detection.class_mask == stairnet::kRiser);
    const int tread = cv::countNonZero(detection.class_mask == stairnet::kTread);
    std::printf("mask      riser %d px (%.1f %%), tread %d px (%.1f %%)\n", riser,
                100.0 * riser / total, tread, 100.0 * tread / total);
  }
  if (detection.has_depth) {
    std::printf("clouds    riser %zu points, tread %zu points\n", detection.clouds.riser.size(),
                detection.clouds.tread.size());
  }
  const stairnet::StageTimings& t = detection.timings;
  std::printf(
      "timings   preprocess %.2f ms, inference %.2f ms, decode+link %.2f ms, mask %.2f ms, "
      "clouds %.2f ms, total %.2f ms\n",
      t.preprocess_ms, t.inference_ms, t.decode_link_ms, t.mask_ms, t.cloud_ms, t.total_ms);
}

// Risers tinted red and treads blue; convex lines blue, concave red (the paper's colours).
cv::Mat annotate(const cv::Mat& bgr, const Detection& detection) {
  cv::Mat annotated = bgr.clone();
  if (!detection.class_mask.empty()) {
    cv::Mat tint(bgr.size(), CV_8UC3, cv::Scalar::all(0));
    tint.setTo(cv::Scalar(0, 0, 255), detection.class_mask == stairnet::kRiser);
    tint.setTo(cv::Scalar(255, 0, 0), detection.class_mask == stairnet::kTread);
    cv::Mat blended;
    cv::addWeighted(bgr, 0.6, tint, 0.4, 0.0, blended);
    blended.copyTo(annotated, detection.class_mask != stairnet::kBackground);
  }
  for (const auto& line : detection.lines) {
    const cv::Scalar color =
        line.type == LineType::kConvex ? cv::Scalar(255, 0, 0) : cv::Scalar(0, 0, 255);
    cv::line(annotated, line.start, line.end, color, 2, cv::LINE_AA);
    cv::circle(annotated, line.start, 3, color, cv::FILLED, cv::LINE_AA);
    cv::circle(annotated, line.end, 3, color, cv::FILLED, cv::LINE_AA);
  }
  return annotated;
}

int run(const Arguments& args) {
  stairnet::PipelineConfig config;
  config.model.path = args.model;
  config.model.device = args.device;
  config.model.allow_fallback_to_cpu = args.allow_fallback;
  config.model.warn = [](const std::string& message) {
    std::fprintf(stderr, "warning: %s\n", message.c_str());
  };
  stairnet::Pipeline pipeline(config);

  stairnet::FrameInput frame;
  frame.image = cv::imread(args.image, cv::IMREAD_COLOR);
  if (frame.image.empty()) throw std::runtime_error("cannot read image '" + args.image + "'");
  frame.order = ColorOrder::kBGR;
  if (!args.depth.empty()) {
    frame.depth = cv::imread(args.depth, cv::IMREAD_ANYDEPTH);
    if (frame.depth.empty()) throw std::runtime_error("cannot read depth '" + args.depth + "'");
    if (frame.depth.type() != CV_16UC1 && frame.depth.type() != CV_32FC1) {
      throw std::runtime_error("depth '" + args.depth + "' is " +
                               cv::typeToString(frame.depth.type()) +
                               "; expected 16-bit millimetres or 32-bit float metres");
    }
    frame.depth_intrinsics.fx = *args.fx;
    frame.depth_intrinsics.fy = *args.fy;
    frame.depth_intrinsics.cx = *args.cx;
    frame.depth_intrinsics.cy = *args.cy;
    frame.depth_intrinsics.width = frame.depth.cols;
    frame.depth_intrinsics.height = frame.depth.rows;
  }

  Detection detection;
  pipeline.process(frame, detection);
  printDetection(pipeline.modelInfo(), detection);

  if (!args.out.empty()) {
    if (!cv::imwrite(args.out, annotate(frame.image, detection))) {
      throw std::runtime_error("cannot write '" + args.out + "'");
    }
    std::printf("wrote     %s\n", args.out.c_str());
  }
  if (!args.mask.empty()) {
    if (detection.class_mask.empty() || !cv::imwrite(args.mask, detection.class_mask)) {
      throw std::runtime_error("cannot write the class mask to '" + args.mask + "'");
    }
    std::printf("wrote     %s\n", args.mask.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parseArguments(argc, argv));
  } catch (const UsageError& error) {
    std::fprintf(stderr, "stairnet_detect: %s\n%s", error.what(), kUsage);
    return kUsageError;
  } catch (const std::exception& error) {
    std::fprintf(stderr, "stairnet_detect: %s\n", error.what());
    return 1;
  }
}
