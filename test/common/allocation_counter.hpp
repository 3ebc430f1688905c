#pragma once

#include <cstddef>

namespace stairnet {
namespace test {

// Counts calls of the global operator new made on this thread while an AllocationCounter is
// alive (the replacement operator new lives in test/core/allocation_counter.cpp, so only the
// core test binary can use this). For "no allocation once warm" checks.
class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;

  std::size_t count() const;

 private:
  std::size_t start_;
};

}  // namespace test
}  // namespace stairnet
