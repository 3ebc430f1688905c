#include "flight_chain.hpp"

#include <algorithm>
#include <cmath>

namespace stairnet {
namespace stair_passes {
namespace {

// An end step narrower than this share of the flight's median width is no step of it.
constexpr double kNarrowEndShare = 0.25;

// Points of a step's surfaces.
int support(const StepBuild& step, const MeasuredSurfaces& surfaces) {
  return (step.tread >= 0 ? surfaces.treads[static_cast<std::size_t>(step.tread)].point_count : 0) +
         (step.riser >= 0 ? surfaces.risers[static_cast<std::size_t>(step.riser)].point_count : 0);
}

bool linked(const StairModelParams& params, const StepBuild& a, const StepBuild& b) {
  const double rise = b.height - a.height;
  if (rise < params.min_rise - kLimitSlack || rise > params.max_rise + kLimitSlack) return false;
  const double run = b.nosing_x - a.nosing_x;
  if (a.nosing_valid && b.nosing_valid &&
      (run < params.min_run - kLimitSlack || run > params.max_run + kLimitSlack)) {
    return false;
  }
  if (run <= 0.0) return false;
  // The two must overlap sideways.
  return b.y_low < a.y_high && b.y_high > a.y_low;
}

// The best chain ending at each step: its length, previous step, distance to the camera (its
// nearest step's) and surface points.
struct Chains {
  std::vector<int> length, previous;
  std::vector<double> distance;
  std::vector<int> support;

  // Longer first, then nearer, then more points (a sliver must not stand in for a step).
  static bool better(int length, double distance, int support, int best_length,
                     double best_distance, int best_support) {
    if (length != best_length) return length > best_length;
    if (distance != best_distance) return distance < best_distance;
    return support > best_support;
  }
  bool better(std::size_t a, std::size_t b) const {
    return better(length[a], distance[a], support[a], length[b], distance[b], support[b]);
  }
};

// The longest chain in height order. A chain may pass over a surface that links to neither
// neighbour (a stray fragment at a height between two steps'), so that one stray does not cut
// the flight in two; leaving out a real step would make the chain shorter.
std::vector<StepBuild> longestChain(const StairModelParams& params,
                                    const std::vector<StepBuild>& steps,
                                    const MeasuredSurfaces& surfaces, double camera_x) {
  const std::size_t count = steps.size();
  Chains chains;
  chains.length.assign(count, 1);
  chains.previous.assign(count, -1);
  chains.distance.resize(count);
  chains.support.resize(count);
  std::size_t best_end = 0;
  for (std::size_t j = 0; j < count; ++j) {
    const double own_distance = std::abs(steps[j].nosing_x - camera_x);
    const int own_support = support(steps[j], surfaces);
    chains.distance[j] = own_distance;
    chains.support[j] = own_support;
    for (std::size_t i = 0; i < j; ++i) {
      if (!linked(params, steps[i], steps[j])) continue;
      const int length = chains.length[i] + 1;
      const double distance = std::min(chains.distance[i], own_distance);
      const int total = chains.support[i] + own_support;
      if (Chains::better(length, distance, total, chains.length[j], chains.distance[j],
                         chains.support[j])) {
        chains.length[j] = length;
        chains.previous[j] = static_cast<int>(i);
        chains.distance[j] = distance;
        chains.support[j] = total;
      }
    }
    if (chains.better(j, best_end)) best_end = j;
  }
  std::vector<StepBuild> flight;
  for (int i = static_cast<int>(best_end); i >= 0;
       i = chains.previous[static_cast<std::size_t>(i)]) {
    flight.push_back(steps[static_cast<std::size_t>(i)]);
  }
  std::reverse(flight.begin(), flight.end());
  return flight;
}

// An end step of the chain whose rise is far from the others' is a stray surface that happens
// to link (a box, a ledge), not a step of the flight: real flights have uniform rises.
// The same for runs: a floor patch before the flight links with one rise but its "nosing" is
// where its mask ends.
void trimFlight(std::vector<StepBuild>& flight) {
  const auto off = [](double value, double typical) {
    return std::abs(value - typical) > std::max(0.25 * typical, 0.03);
  };
  while (flight.size() >= 4) {
    std::vector<double> rises, runs;
    for (std::size_t i = 2; i + 1 < flight.size(); ++i) {
      rises.push_back(flight[i].height - flight[i - 1].height);
      runs.push_back(flight[i].nosing_x - flight[i - 1].nosing_x);
    }
    const double typical_rise = upperMedian(rises);
    const double typical_run = upperMedian(runs);
    const std::size_t n = flight.size();
    const bool first_off = off(flight[1].height - flight[0].height, typical_rise) ||
                           off(flight[1].nosing_x - flight[0].nosing_x, typical_run);
    const bool last_off = off(flight[n - 1].height - flight[n - 2].height, typical_rise) ||
                          off(flight[n - 1].nosing_x - flight[n - 2].nosing_x, typical_run);
    if (first_off) {
      flight.erase(flight.begin());
    } else if (last_off) {
      flight.pop_back();
    } else {
      break;
    }
  }
}

// An end step far narrower than the flight, where both its sides are in view, is a stray
// surface that links by height (the top of a side wall or a handrail's base), not a step:
// a flight's steps are about equally wide.
void dropNarrowEnds(std::vector<StepBuild>& flight) {
  const auto narrow = [&](std::size_t end) {
    const double width = flight[end].width;
    if (!std::isfinite(width)) return false;
    std::vector<double> others;
    for (std::size_t i = 0; i < flight.size(); ++i) {
      if (i != end && std::isfinite(flight[i].width)) others.push_back(flight[i].width);
    }
    return !others.empty() && width < kNarrowEndShare * upperMedian(others);
  };
  while (flight.size() >= 3) {
    if (narrow(flight.size() - 1)) {
      flight.pop_back();
    } else if (narrow(0)) {
      flight.erase(flight.begin());
    } else {
      break;
    }
  }
}

}  // namespace

std::vector<StepBuild> chainFlight(const StairModelParams& params,
                                   const std::vector<StepBuild>& steps,
                                   const MeasuredSurfaces& surfaces, double camera_x) {
  if (steps.empty()) return {};
  std::vector<StepBuild> flight = longestChain(params, steps, surfaces, camera_x);
  trimFlight(flight);
  dropNarrowEnds(flight);
  return flight;
}

}  // namespace stair_passes
}  // namespace stairnet
