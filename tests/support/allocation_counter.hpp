// Counts heap allocations (and frees) made by the calling thread while a ScopedAllocationCount is alive. Link
// allocation_counter.cpp into a test executable to replace the global operator new/delete.
#pragma once

#include <cstddef>

namespace compliant::test {

std::size_t allocationsOnThisThread();
std::size_t deallocationsOnThisThread();
void setAllocationCounting(bool enabled);
// False in sanitizer builds (ASan, TSan): malloc/calloc/realloc (Eigen's allocations) are not counted there,
// only operator new.
bool allocationCountingCoversMalloc();

class ScopedAllocationCount {
 public:
  ScopedAllocationCount() : start_(allocationsOnThisThread()), freed_start_(deallocationsOnThisThread()) {
    setAllocationCounting(true);
  }
  ~ScopedAllocationCount() { setAllocationCounting(false); }
  std::size_t count() const { return allocationsOnThisThread() - start_; }
  std::size_t frees() const { return deallocationsOnThisThread() - freed_start_; }  // non-null frees

 private:
  std::size_t start_, freed_start_;
};

}  // namespace compliant::test
