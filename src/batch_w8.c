// The batched step's kernel at lane width 8 (src/batch_kernel.h); compiled for AVX-512F/DQ.
#define QW_W 8
#include "batch_kernel.h"
