// PNG checks for the figure tests: structure, CRCs, size, and pixels.
#ifndef QWP_PNG_CHECK_H
#define QWP_PNG_CHECK_H

#include <stddef.h>

typedef struct qwp_png_info {
  int width, height;
  int color_type, bit_depth;
  long colourful;  // pixels with a saturated colour (data curves; axes and text are grey)
  long pixels;
} qwp_png_info;

// check the file at path: signature, every chunk's CRC, IHDR first, IDAT, IEND
// last; decode the 8-bit RGB/RGBA image and count its colourful pixels.
// 0 if valid, else -1 with the reason in why
int qwp_png_check(const char* path, qwp_png_info* info, char* why, size_t why_sz);

#endif
