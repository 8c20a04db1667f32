// The batched step's kernel at lane width 4 (src/batch_kernel.h); compiled for AVX2.
#define QW_W 4
#include "batch_kernel.h"
