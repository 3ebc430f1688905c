#pragma once

#include <chrono>

namespace stairnet {

// Milliseconds since construction or the last lap().
class Stopwatch {
 public:
  Stopwatch() : start_(Clock::now()) {}
  double lap() {
    const auto now = Clock::now();
    const double ms = std::chrono::duration<double, std::milli>(now - start_).count();
    start_ = now;
    return ms;
  }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_;
};

}  // namespace stairnet
