#include "flight_sw/test_support/alloc_counter.hpp"

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <new>

// ASan and TSan interpose malloc themselves: defining malloc here as well would hand their free()
// memory they never allocated. With -fsanitize=address or thread the count comes from the sanitizer's
// allocation hook instead (__sanitizer_install_malloc_and_free_hooks: ASan runs it for every
// allocation, TSan for all but the aligned ones, which are wrapped below).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define FSVF_ALLOC_COUNTER_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define FSVF_ALLOC_COUNTER_SANITIZER 1
#endif
#endif
#if defined(__SANITIZE_THREAD__)
#define FSVF_ALLOC_COUNTER_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define FSVF_ALLOC_COUNTER_TSAN 1
#endif
#endif

namespace {
// Plain thread_local in the executable: static TLS, no allocation on first access.
thread_local bool t_counting = false;
std::atomic<std::uint64_t> g_counted{0};

void Count() {
  if (t_counting) g_counted.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

namespace fsvf::test {
void CountAllocationsOnThisThread(bool on) { t_counting = on; }
std::uint64_t CountedAllocations() { return g_counted.load(std::memory_order_relaxed); }
}  // namespace fsvf::test

// The C library's and the sanitizers' function names from here on.
// NOLINTBEGIN(readability-identifier-naming)
#ifdef FSVF_ALLOC_COUNTER_SANITIZER

extern "C" int __sanitizer_install_malloc_and_free_hooks(
    void (*malloc_hook)(const volatile void*, std::size_t), void (*free_hook)(const volatile void*));

namespace {
void OnMalloc(const volatile void* /*p*/, std::size_t /*n*/) { Count(); }
void OnFree(const volatile void* /*p*/) {}
[[maybe_unused]] const int g_hooks_installed = __sanitizer_install_malloc_and_free_hooks(OnMalloc, OnFree);
}  // namespace

#ifdef FSVF_ALLOC_COUNTER_TSAN
// TSan runs the hooks only for malloc, calloc, realloc and operator new, not for its aligned
// allocations and valloc: count those here and call through to TSan's interceptors.
extern "C" {
void* __interceptor_memalign(std::size_t alignment, std::size_t n);
void* __interceptor_aligned_alloc(std::size_t alignment, std::size_t n);
int __interceptor_posix_memalign(void** out, std::size_t alignment, std::size_t n);
void* __interceptor_valloc(std::size_t n);
void* __interceptor_pvalloc(std::size_t n);

void* memalign(std::size_t alignment, std::size_t n) noexcept {
  Count();
  return __interceptor_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) noexcept {
  Count();
  return __interceptor_aligned_alloc(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) noexcept {
  Count();
  return __interceptor_posix_memalign(out, alignment, n);
}
void* valloc(std::size_t n) noexcept {
  Count();
  return __interceptor_valloc(n);
}
void* pvalloc(std::size_t n) noexcept {
  Count();
  return __interceptor_pvalloc(n);
}
}  // extern "C"
#endif  // FSVF_ALLOC_COUNTER_TSAN

#else  // glibc: interpose the allocation functions and call through to glibc's implementations.

extern "C" {
void* __libc_malloc(std::size_t n);
void* __libc_calloc(std::size_t count, std::size_t n);
void* __libc_realloc(void* p, std::size_t n);
void* __libc_memalign(std::size_t alignment, std::size_t n);
void* __libc_valloc(std::size_t n);
void* __libc_pvalloc(std::size_t n);

// Same exception specification as glibc's declarations (__THROW is noexcept in C++).

void* malloc(std::size_t n) noexcept {
  Count();
  return __libc_malloc(n);
}
void* calloc(std::size_t count, std::size_t n) noexcept {
  Count();
  return __libc_calloc(count, n);
}
void* realloc(void* p, std::size_t n) noexcept {
  if (n != 0) Count();  // realloc(p, 0) frees
  return __libc_realloc(p, n);
}
void* memalign(std::size_t alignment, std::size_t n) noexcept {
  Count();
  return __libc_memalign(alignment, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) noexcept {
  Count();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) noexcept {
  if (alignment % sizeof(void*) != 0 || (alignment & (alignment - 1)) != 0) return EINVAL;
  Count();
  void* p = __libc_memalign(alignment, n);
  if (p == nullptr) return ENOMEM;
  *out = p;
  return 0;
}
void* valloc(std::size_t n) noexcept {
  Count();
  return __libc_valloc(n);
}
void* pvalloc(std::size_t n) noexcept {
  Count();
  return __libc_pvalloc(n);
}
}  // extern "C"

// operator new goes through malloc/aligned_alloc above (counted there, once).
namespace {
void* Allocate(std::size_t n) {
  void* p = std::malloc(n == 0 ? 1 : n);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

void* AllocateAligned(std::size_t n, std::align_val_t a) {
  const auto al = static_cast<std::size_t>(a);
  void* p = std::aligned_alloc(al, (n + al - 1) / al * al);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
}  // namespace

void* operator new(std::size_t n) { return Allocate(n); }
void* operator new[](std::size_t n) { return Allocate(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return Allocate(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return Allocate(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t n, std::align_val_t a) { return AllocateAligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return AllocateAligned(n, a); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

#endif  // FSVF_ALLOC_COUNTER_SANITIZER
// NOLINTEND(readability-identifier-naming)
