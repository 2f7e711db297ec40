// Counts every heap allocation of the calling thread: operator new (C++ containers, KDL) and, outside
// sanitizer builds, malloc/calloc/realloc/aligned allocations too (Eigen allocates with malloc). The C
// functions forward to glibc's __libc_* entry points, so the executable's definitions interpose for every
// shared library as well. Under AddressSanitizer and ThreadSanitizer malloc and free belong to the sanitizer
// (replacing them would hide every allocation from it, and TSan would see memory it never handed out):
// there only operator new/delete are counted, and allocationCountingCoversMalloc() says so.
#include "support/allocation_counter.hpp"

#include <cstdlib>
#include <new>

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define COMPLIANT_SANITIZER_MALLOC 1
#elif defined(__has_feature)  // Clang
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define COMPLIANT_SANITIZER_MALLOC 1
#endif
#endif

namespace {
thread_local bool counting = false;  // constant-initialised: safe to read inside malloc
thread_local std::size_t allocations = 0, deallocations = 0;
inline void note() {
  if (counting) ++allocations;
}
inline void noteFree(void* p) {
  if (counting && p != nullptr) ++deallocations;
}
}  // namespace

namespace compliant::test {
std::size_t allocationsOnThisThread() { return allocations; }
std::size_t deallocationsOnThisThread() { return deallocations; }
void setAllocationCounting(bool enabled) { counting = enabled; }
bool allocationCountingCoversMalloc() {
#if defined(COMPLIANT_SANITIZER_MALLOC)
  return false;
#else
  return true;
#endif
}
}  // namespace compliant::test

#if !defined(COMPLIANT_SANITIZER_MALLOC)
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);

void* malloc(std::size_t size) {
  note();
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  note();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  note();
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  note();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) {
  note();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  note();
  *out = __libc_memalign(alignment, size);
  return *out ? 0 : 12;  // ENOMEM
}
void free(void* p) {
  noteFree(p);
  __libc_free(p);
}
}
// operator new goes through malloc above, so it is counted once.
void* operator new(std::size_t size) {
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
#else
void* operator new(std::size_t size) {
  note();
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
#endif
void* operator new[](std::size_t size) { return operator new(size); }
#if defined(COMPLIANT_SANITIZER_MALLOC)
#define COMPLIANT_NOTE_FREE(p) noteFree(p)  // malloc/free are the sanitizer's: count at delete
#else
#define COMPLIANT_NOTE_FREE(p) (void)(p)  // counted in free() above
#endif
void operator delete(void* p) noexcept {
  COMPLIANT_NOTE_FREE(p);
  std::free(p);
}
void operator delete[](void* p) noexcept {
  COMPLIANT_NOTE_FREE(p);
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  COMPLIANT_NOTE_FREE(p);
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  COMPLIANT_NOTE_FREE(p);
  std::free(p);
}
