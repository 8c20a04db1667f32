// The batched step's kernel at lane width 8 (src/batch/batch_kernel.h), for AVX-512F/DQ. The target
// is set here, not by the build, so that every build of the library (CMake, the Python
// package) has it; src/batch/batch.c calls it only where the processor has AVX-512F and DQ.
#if defined(__x86_64__) || defined(_M_X64)
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx512f,avx512dq"))), apply_to = function)
#elif defined(__GNUC__)
#pragma GCC target("avx512f,avx512dq")
#endif
#define QW_ISA_AVX512 1
#define QW_W 8
#include "batch/batch_kernel.h"
#if defined(__clang__)
#pragma clang attribute pop
#endif
#else
typedef int qb_no_w8;  // not x86-64: width 8 is not built
#endif
