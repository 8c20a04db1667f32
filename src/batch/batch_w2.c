// The batched step's kernel at lane width 2 (src/batch/batch_kernel.h): the baseline vector of
// every 64-bit target (SSE2 on x86-64, NEON on AArch64), no target set; the same vector maths
// as widths 4 and 8, so the same bits.
#define QW_W 2
#include "batch/batch_kernel.h"
