#pragma once

#include <ctime>

namespace stairnet {

// CPU milliseconds the whole process (all its threads) has used since construction or the last
// lap(). Unlike wall time, it does not grow when other processes share the cores, so it shows
// what a stage costs on a loaded machine; a stage that waits (I/O, locks) costs nothing here.
class ProcessCpuStopwatch {
 public:
  ProcessCpuStopwatch() : start_(now()) {}
  double lap() {
    const double current = now();
    const double ms = current - start_;
    start_ = current;
    return ms;
  }

 private:
  static double now() {
    timespec time{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &time);
    return static_cast<double>(time.tv_sec) * 1e3 + static_cast<double>(time.tv_nsec) * 1e-6;
  }
  double start_;
};

}  // namespace stairnet
