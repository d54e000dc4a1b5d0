#pragma once

// Counts every malloc/calloc/realloc of the test binary that includes this header (once:
// it defines the C allocation functions, forwarding to glibc's). Tests read
// g_allocations before and after the code that must not allocate.
#include <atomic>
#include <cstddef>

#if defined(__SANITIZE_ADDRESS__)
#define CEMRL_ALLOCATION_COUNTER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CEMRL_ALLOCATION_COUNTER_ASAN 1
#endif
#endif

#ifdef CEMRL_ALLOCATION_COUNTER_ASAN
// Under AddressSanitizer the C allocation functions are ASan's and must stay so
// (replacing them crashes its start-up and hides its checks): count through its
// allocation hook instead, which sees malloc, calloc, realloc and operator new alike.
// (<sanitizer/allocator_interface.h> declares it; GCC's packages lack that header.)
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace {
std::atomic<long> g_allocations{0};
void countAllocation(const volatile void*, std::size_t) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
}
void ignoreFree(const volatile void*) {}
const int g_allocation_hook =
    __sanitizer_install_malloc_and_free_hooks(countAllocation, ignoreFree);
}  // namespace
#else
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
}

namespace {
std::atomic<long> g_allocations{0};
}

extern "C" void* malloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t s) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, s);
}
extern "C" void* realloc(void* p, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
#endif
