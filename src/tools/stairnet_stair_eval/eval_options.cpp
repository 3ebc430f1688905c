#include "eval_options.hpp"

#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>

namespace stairnet {
namespace eval {

void usage() {
  std::cerr
      << "usage: stairnet_stair_eval [--scenes N] [--seed S] [--model FILE.onnx] [--device D]\n"
         "                           [--stride K] [--gt-lines] [--no-extension] [--no-relabel]\n"
         "                           [--surface-source fused|network|depth] [--non-stair N]\n"
         "                           [--single-steps N] [--top-edge N] [--json OUT]\n"
         "                           [--foothold-breakdown CSV] [--depth-only] [--verbose]\n"
         "  --scenes N   generated scenes (default 200)\n"
         "  --seed S     base seed; scene i uses deriveSeed(S, i) (default 1)\n"
         "  --model F    also evaluate the network's masks and lines (skipped if F is absent)\n"
         "  --stride K   cloud pixel stride (default 1)\n"
         "  --gt-lines   give the ground-truth nosing lines to the geometry in the mask run\n"
         "  --no-extension  without the flight extension (StairModelParams::extend_flight)\n"
         "  --no-relabel    without the depth-based class correction (relabel_by_depth)\n"
         "  --surface-source S  surfaces of the network table (b) (default network)\n"
         "  --non-stair N     scenes without a stair for the false stairs (make eval: 200)\n"
         "  --single-steps N  single steps and curbs, one-step stairs (make eval: 50)\n"
         "  --top-edge N      descending views from 2-4 m, drop-offs (make eval: 100)\n"
         "  --depth-only without --model: the depth source's table too (no network run)\n"
         "  --json OUT   write the rows as JSON\n"
         "  --foothold-breakdown CSV  one row per estimated step at 0.5-3 m: its foothold against\n"
         "               the true tread (slacks, edge errors and sigmas)\n";
}

Options parseOptions(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return argv[++i];
    };
    if (arg == "--scenes") {
      o.scenes = std::stoi(value());
    } else if (arg == "--seed") {
      o.seed = std::stoull(value());
    } else if (arg == "--model") {
      o.model = value();
    } else if (arg == "--device") {
      o.device = value();
    } else if (arg == "--json") {
      o.json = value();
    } else if (arg == "--foothold-breakdown") {
      o.foothold_csv = value();
    } else if (arg == "--stride") {
      o.stride = std::stoi(value());
    } else if (arg == "--gt-lines") {
      o.gt_lines = true;
    } else if (arg == "--no-extension") {
      o.extend_flight = false;
    } else if (arg == "--no-relabel") {
      o.relabel_by_depth = false;
    } else if (arg == "--surface-source") {
      const std::string name = value();
      if (!parseSurfaceSource(name, o.surface_source)) {
        throw std::invalid_argument("--surface-source must be fused, network or depth, not " +
                                    name);
      }
    } else if (arg == "--non-stair") {
      o.non_stair = std::stoi(value());
    } else if (arg == "--single-steps") {
      o.single_steps = std::stoi(value());
    } else if (arg == "--top-edge") {
      o.top_edge = std::stoi(value());
    } else if (arg == "--depth-only") {
      o.depth_only = true;
    } else if (arg == "--verbose") {
      o.verbose = true;
    } else if (arg == "--only") {
      o.only = std::stoi(value());
      o.verbose = true;
    } else if (arg == "--help" || arg == "-h") {
      usage();
      std::exit(0);
    } else {
      throw std::invalid_argument("unknown argument " + arg);
    }
  }
  if (o.scenes < 1) throw std::invalid_argument("--scenes must be at least 1");
  if (o.stride < 1) throw std::invalid_argument("--stride must be at least 1");
  return o;
}

}  // namespace eval
}  // namespace stairnet
