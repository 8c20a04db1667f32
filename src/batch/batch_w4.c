// The batched step's kernel at lane width 4 (src/batch/batch_kernel.h), for AVX2. The target is set
// here, not by the build, so that every build of the library (CMake, the Python package) has
// it; src/batch/batch.c calls it only where the processor has AVX2.
#if defined(__x86_64__) || defined(_M_X64)
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#elif defined(__GNUC__)
#pragma GCC target("avx2")
#endif
#define QW_ISA_AVX 1
#define QW_W 4
#include "batch/batch_kernel.h"
#if defined(__clang__)
#pragma clang attribute pop
#endif
#else
typedef int qb_no_w4;  // not x86-64: width 4 is not built
#endif
