// Counts heap allocations made by the calling thread while a ScopedAllocationCount is alive. Link
// allocation_counter.cpp into a test executable to replace the global operator new/delete.
#pragma once

#include <cstddef>

namespace compliant::test {

std::size_t allocationsOnThisThread();
void setAllocationCounting(bool enabled);

class ScopedAllocationCount {
 public:
  ScopedAllocationCount() : start_(allocationsOnThisThread()) { setAllocationCounting(true); }
  ~ScopedAllocationCount() { setAllocationCounting(false); }
  std::size_t count() const { return allocationsOnThisThread() - start_; }

 private:
  std::size_t start_;
};

}  // namespace compliant::test
