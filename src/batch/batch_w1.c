// The batched step's kernel at lane width 1 (src/batch/batch_kernel.h).
#define QW_W 1
#include "batch/batch_kernel.h"
