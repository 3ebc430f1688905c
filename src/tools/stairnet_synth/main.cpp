// stairnet_synth: synthetic RGB-D stair scenes with exact ground truth.
//   stairnet_synth dataset  --out DIR --count N --seed S [--size 512] [--start-index K]
//   stairnet_synth sequence --out DIR --frames N --rate 15 --seed S
//   stairnet_synth frame    --out DIR --seed S
// See docs/synthetic_data.md.
#include <cstdio>
#include <exception>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>

#include "stairnet/stopwatch.hpp"
#include "stairnet/synth/dataset_writer.hpp"
#include "stairnet/synth/domain_randomization.hpp"
#include "stairnet/synth/frame_generator.hpp"
#include "stairnet/synth/ground_truth_json.hpp"
#include "stairnet/synth/output_files.hpp"
#include "stairnet/synth/seeded_random.hpp"
#include "stairnet/synth/sequence_writer.hpp"

namespace {

using stairnet::synth::DirectionChoice;

const char* const kUsage =
    "usage:\n"
    "  stairnet_synth dataset  --out DIR --count N --seed S [--size 512] [--start-index K]\n"
    "                          [--width 640 --height 480] [--depth clean|sensor]\n"
    "                          [--jpeg-quality 95] [--style base|train|heldout]\n"
    "                          [--negatives-fraction F] [--single-step-fraction F]\n"
    "  stairnet_synth sequence --out DIR --frames N [--rate 15] --seed S [--imu-rate 200]\n"
    "                          [--direction random|ascending|descending] [--no-imu-noise]\n"
    "                          [--width 640 --height 480]\n"
    "  stairnet_synth frame    --out DIR --seed S [--direction random|ascending|descending]\n"
    "                          [--width 640 --height 480] [--style base|train|heldout]\n";

class Arguments {
 public:
  Arguments(int argc, char** argv, const std::set<std::string>& allowed,
            const std::set<std::string>& flags) {
    for (int i = 2; i < argc; ++i) {
      const std::string name = argv[i];
      if (name.rfind("--", 0) != 0 || (!allowed.count(name) && !flags.count(name))) {
        throw std::invalid_argument("unknown option " + name);
      }
      if (flags.count(name)) {
        values_[name] = "1";
        continue;
      }
      if (i + 1 >= argc) throw std::invalid_argument("option " + name + " needs a value");
      values_[name] = argv[++i];
    }
  }

  bool has(const std::string& name) const { return values_.count(name) > 0; }

  std::string text(const std::string& name, const std::string& fallback = {}) const {
    const auto it = values_.find(name);
    if (it != values_.end()) return it->second;
    if (fallback.empty()) throw std::invalid_argument("missing option " + name);
    return fallback;
  }

  long long integer(const std::string& name, long long fallback, bool required,
                    long long min) const {
    if (!has(name)) {
      if (required) throw std::invalid_argument("missing option " + name);
      return fallback;
    }
    const std::string& raw = values_.at(name);
    std::size_t used = 0;
    long long value = 0;
    try {
      value = std::stoll(raw, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != raw.size() || raw.empty()) {
      throw std::invalid_argument("option " + name + ": '" + raw + "' is not an integer");
    }
    if (value < min) {
      throw std::invalid_argument("option " + name + ": " + raw + " is below " +
                                  std::to_string(min));
    }
    return value;
  }

  // A share in [0, 1].
  double fraction(const std::string& name) const {
    if (!has(name)) return 0.0;
    const std::string& raw = values_.at(name);
    std::size_t used = 0;
    double value = -1.0;
    try {
      value = std::stod(raw, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != raw.size() || raw.empty() || !(value >= 0.0 && value <= 1.0)) {
      throw std::invalid_argument("option " + name + ": '" + raw + "' is not a number in [0, 1]");
    }
    return value;
  }

  double real(const std::string& name, double fallback) const {
    if (!has(name)) return fallback;
    const std::string& raw = values_.at(name);
    std::size_t used = 0;
    double value = 0.0;
    try {
      value = std::stod(raw, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != raw.size() || raw.empty() || !(value > 0.0)) {
      throw std::invalid_argument("option " + name + ": '" + raw + "' is not a positive number");
    }
    return value;
  }

 private:
  std::map<std::string, std::string> values_;
};

cv::Size cameraSize(const Arguments& args) {
  return {static_cast<int>(args.integer("--width", 640, false, 16)),
          static_cast<int>(args.integer("--height", 480, false, 16))};
}

DirectionChoice direction(const Arguments& args) {
  const std::string value = args.text("--direction", "random");
  if (value == "random") return DirectionChoice::kRandom;
  if (value == "ascending") return DirectionChoice::kAscending;
  if (value == "descending") return DirectionChoice::kDescending;
  throw std::invalid_argument("option --direction: '" + value +
                              "' is not random, ascending or descending");
}

// --style: base (none, the default) or a domain randomization style.
std::optional<stairnet::synth::DomainRandomization> style(const Arguments& args) {
  const std::string name = args.text("--style", "base");
  if (name == "base") return std::nullopt;
  try {
    return stairnet::synth::styleNamed(name);
  } catch (const std::invalid_argument& error) {
    throw std::invalid_argument("option --style: '" + name + "' is not base, train or heldout");
  }
}

int runDataset(int argc, char** argv) {
  const Arguments args(
      argc, argv,
      {"--out", "--count", "--seed", "--size", "--start-index", "--width", "--height", "--depth",
       "--jpeg-quality", "--style", "--negatives-fraction", "--single-step-fraction"},
      {});
  stairnet::synth::DatasetOptions options;
  options.out_dir = args.text("--out");
  options.count = args.integer("--count", 0, true, 1);
  options.seed = static_cast<std::uint64_t>(args.integer("--seed", 0, true, 0));
  options.input_size = static_cast<int>(args.integer("--size", 512, false, 16));
  options.start_index = args.integer("--start-index", 0, false, 0);
  options.camera_size = cameraSize(args);
  options.jpeg_quality = static_cast<int>(args.integer("--jpeg-quality", 95, false, 1));
  const std::string depth = args.text("--depth", "clean");
  if (depth != "clean" && depth != "sensor") {
    throw std::invalid_argument("option --depth: '" + depth + "' is not clean or sensor");
  }
  options.sensor_depth = depth == "sensor";
  options.randomization = style(args);
  options.negatives_fraction = args.fraction("--negatives-fraction");
  options.single_step_fraction = args.fraction("--single-step-fraction");
  if (options.negatives_fraction + options.single_step_fraction > 1.0) {
    throw std::invalid_argument("--negatives-fraction and --single-step-fraction add up to over 1");
  }
  stairnet::Stopwatch watch;
  stairnet::synth::generateDataset(options, [&](long long done) {
    if (done % 100 == 0 || done == options.count) {
      std::fprintf(stderr, "stairnet_synth: %lld / %lld samples\n", done, options.count);
    }
  });
  std::printf("wrote %lld samples (%06lld..%06lld) to %s in %.1f s\n", options.count,
              options.start_index, options.start_index + options.count - 1, options.out_dir.c_str(),
              watch.lap() / 1000.0);
  return 0;
}

int runSequence(int argc, char** argv) {
  const Arguments args(
      argc, argv,
      {"--out", "--frames", "--rate", "--seed", "--imu-rate", "--direction", "--width", "--height"},
      {"--no-imu-noise"});
  stairnet::synth::SequenceOptions options;
  options.out_dir = args.text("--out");
  options.frames = static_cast<int>(args.integer("--frames", 0, true, 1));
  options.rate = args.real("--rate", 15.0);
  options.seed = static_cast<std::uint64_t>(args.integer("--seed", 0, true, 0));
  options.imu_rate = args.real("--imu-rate", 200.0);
  options.direction = direction(args);
  options.imu_noise = !args.has("--no-imu-noise");
  options.size = cameraSize(args);
  stairnet::Stopwatch watch;
  stairnet::synth::writeSequence(options);
  std::printf("wrote %d frames at %.1f Hz to %s in %.1f s\n", options.frames, options.rate,
              options.out_dir.c_str(), watch.lap() / 1000.0);
  return 0;
}

int runFrame(int argc, char** argv) {
  using namespace stairnet::synth;
  const Arguments args(argc, argv,
                       {"--out", "--seed", "--direction", "--width", "--height", "--style"}, {});
  const std::string out = args.text("--out");
  const auto seed = static_cast<std::uint64_t>(args.integer("--seed", 0, true, 0));
  SceneRanges ranges;
  const DirectionChoice choice = direction(args);
  if (choice == DirectionChoice::kAscending) ranges.probability_descending = 0.0;
  if (choice == DirectionChoice::kDescending) ranges.probability_descending = 1.0;
  FrameGenerator generator;
  SyntheticFrame frame;
  const stairnet::PinholeIntrinsics intrinsics = d435iColorIntrinsics(cameraSize(args));
  if (const auto randomization = style(args)) {
    generator.generate(sampleRandomizedScene(seed, intrinsics, *randomization, ranges),
                       deriveSeed(seed, 0, 2), frame);
  } else {
    generator.generate(seed, intrinsics, frame, ranges);
  }
  makeFolder(out);
  writeImage(out + "/rgb.png", frame.bgr);
  writeImage(out + "/depth.png", frame.depth_mm);
  writeImage(out + "/class_mask.png", frame.class_mask);
  writeImage(out + "/step_mask.png", frame.step_mask);
  writeDepthMillimetres(out + "/depth_clean.png", frame.clean_depth);
  FrameRecord record;
  record.files = {{"rgb", "rgb.png"},
                  {"depth", "depth.png"},
                  {"class_mask", "class_mask.png"},
                  {"step_mask", "step_mask.png"},
                  {"clean_depth_mm", "depth_clean.png"}};
  writeText(out + "/ground_truth.json", frameGroundTruthJson(frame, record));
  std::printf("wrote a %dx%d %s frame with %zu stair lines to %s\n", frame.bgr.cols, frame.bgr.rows,
              directionName(frame.parameters.direction), frame.lines.size(), out.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::fputs(kUsage, argc < 2 ? stderr : stdout);
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  try {
    if (command == "dataset") return runDataset(argc, argv);
    if (command == "sequence") return runSequence(argc, argv);
    if (command == "frame") return runFrame(argc, argv);
    std::fprintf(stderr, "stairnet_synth: unknown command '%s'\n%s", command.c_str(), kUsage);
    return 2;
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "stairnet_synth %s: %s\n%s", command.c_str(), e.what(), kUsage);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stairnet_synth %s: %s\n", command.c_str(), e.what());
    return 1;
  }
}
