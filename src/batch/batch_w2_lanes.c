// The batched step's kernel at lane width 2, each lane its own values (src/batch/batch_kernel.h).
#define QS_PAR_LANES 1
#include "batch/batch_w2.c"  // NOLINT(bugprone-suspicious-include): the kernel again
