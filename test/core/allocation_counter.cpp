#include "allocation_counter.hpp"

#include <cstdlib>
#include <new>

namespace {

thread_local std::size_t allocations_on_this_thread = 0;
thread_local int active_counters = 0;

}  // namespace

// Replacement global allocation functions: plain malloc/free plus a per-thread count, so that
// every other test behaves as with the default ones.
void* operator new(std::size_t size) {
  if (active_counters > 0) ++allocations_on_this_thread;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

void* operator new[](std::size_t size) { return ::operator new(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace stairnet {
namespace test {

AllocationCounter::AllocationCounter() : start_(allocations_on_this_thread) { ++active_counters; }
AllocationCounter::~AllocationCounter() { --active_counters; }
std::size_t AllocationCounter::count() const { return allocations_on_this_thread - start_; }

}  // namespace test
}  // namespace stairnet
