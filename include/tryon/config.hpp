// Host/device portability: the one macro that marks code for both compilers.
#pragma once

#include <cstdint>

#if defined(__CUDACC__)
#define TRYON_HD __host__ __device__
#define TRYON_DEVICE_CODE_POSSIBLE 1
#else
#define TRYON_HD
#define TRYON_DEVICE_CODE_POSSIBLE 0
#endif

#define TRYON_INLINE TRYON_HD inline

// Before a TRYON_HD template that calls its executor (tryon/cloth/frame.hpp):
// instantiated with a host executor it launches kernels, with a device one it
// runs in a kernel, and nvcc must not check the other side.
#if defined(__CUDACC__)
#define TRYON_EXEC_TEMPLATE _Pragma("nv_exec_check_disable")
#else
#define TRYON_EXEC_TEMPLATE
#endif

// For the per-element operator() of hot functions: the CPU backend's loops
// call them through a template, and inlining lets iterations overlap.
#if defined(__CUDA_ARCH__)
#define TRYON_HOT __forceinline__
#elif defined(__GNUC__)
#define TRYON_HOT __attribute__((always_inline))
#else
#define TRYON_HOT
#endif

namespace tryon {

// Atomics used by per-element functions. On the host they are GCC builtins,
// because the CPU backend runs the same functions from OpenMP threads.
TRYON_INLINE int atomic_add(int* address, int value) {
#if defined(__CUDA_ARCH__)
  return atomicAdd(address, value);
#else
  return __atomic_fetch_add(address, value, __ATOMIC_ACQ_REL);
#endif
}

// fetch_add with acquire-release order at device scope: the writes before it
// are seen by the thread whose fetch_add comes after, and that thread sees
// them (one instruction on the GPU instead of two fences around the add).
TRYON_INLINE unsigned atomic_add_acq_rel(unsigned* address, unsigned value) {
#if defined(__CUDA_ARCH__)
  unsigned old;
  asm volatile("atom.acq_rel.gpu.global.add.u32 %0, [%1], %2;" : "=r"(old) : "l"(address), "r"(value) : "memory");
  return old;
#else
  return __atomic_fetch_add(address, value, __ATOMIC_ACQ_REL);
#endif
}

// The same at block scope, for a counter in a GPU block's shared memory
// (any address on the CPU): cheaper, and ordered only among the block's
// threads.
TRYON_INLINE unsigned atomic_add_acq_rel_block(unsigned* address, unsigned value) {
#if defined(__CUDA_ARCH__)
  unsigned old;
  asm volatile("atom.acq_rel.cta.add.u32 %0, [%1], %2;" : "=r"(old) : "l"(address), "r"(value) : "memory");
  return old;
#else
  return __atomic_fetch_add(address, value, __ATOMIC_ACQ_REL);
#endif
}

TRYON_INLINE unsigned atomic_add(unsigned* address, unsigned value) {
#if defined(__CUDA_ARCH__)
  return atomicAdd(address, value);
#else
  return __atomic_fetch_add(address, value, __ATOMIC_ACQ_REL);
#endif
}

TRYON_INLINE int atomic_max(int* address, int value) {
#if defined(__CUDA_ARCH__)
  return atomicMax(address, value);
#else
  int old = __atomic_load_n(address, __ATOMIC_RELAXED);
  while (old < value &&
         !__atomic_compare_exchange_n(address, &old, value, true, __ATOMIC_ACQ_REL,
                                      __ATOMIC_RELAXED)) {
  }
  return old;
#endif
}

// dst[i] = value: the per-element function of a fill.
template <class T>
struct Fill {
  T* dst;
  T value;
  TRYON_HD void operator()(int i) const { dst[i] = value; }
};

TRYON_INLINE int count_leading_zeros(std::uint32_t x) {
#if defined(__CUDA_ARCH__)
  return __clz(static_cast<int>(x));
#else
  return x == 0 ? 32 : __builtin_clz(x);
#endif
}

TRYON_INLINE int count_leading_zeros(std::uint64_t x) {
#if defined(__CUDA_ARCH__)
  return __clzll(static_cast<long long>(x));
#else
  return x == 0 ? 64 : __builtin_clzll(x);
#endif
}

}  // namespace tryon
