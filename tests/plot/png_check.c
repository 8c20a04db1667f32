// PNG checks: chunks and CRCs, IHDR, and a decode of 8-bit RGB(A) non-interlaced
// images (what pngcairo writes) to count colourful pixels.
#include "png_check.h"

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

static uint32_t be32(const unsigned char* p) {
  return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

static int paeth(int a, int b, int c) {
  int p = a + b - c, pa = abs(p - a), pb = abs(p - b), pc = abs(p - c);
  return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

int qwp_png_check(const char* path, qwp_png_info* info, char* why, size_t why_sz) {
  memset(info, 0, sizeof *info);
  FILE* f = fopen(path, "rb");
  if (!f) {
    snprintf(why, why_sz, "cannot open %s", path);
    return -1;
  }
  fseek(f, 0, SEEK_END);
  long size = ftell(f);
  fseek(f, 0, SEEK_SET);
  unsigned char* buf = size > 0 ? malloc((size_t)size) : NULL;
  int ok = buf && fread(buf, 1, (size_t)size, f) == (size_t)size;
  fclose(f);
  if (!ok) {
    free(buf);
    snprintf(why, why_sz, "%s is empty or unreadable", path);
    return -1;
  }
  static const unsigned char sig[8] = {137, 'P', 'N', 'G', '\r', '\n', 26, '\n'};
  int rc = -1;
  unsigned char* idat = NULL;
  size_t idat_n = 0;
  if (size < 8 + 25 || memcmp(buf, sig, 8) != 0) {
    snprintf(why, why_sz, "%s: not a PNG signature", path);
    goto done;
  }
  long pos = 8;
  int first = 1, seen_end = 0;
  while (pos + 12 <= size && !seen_end) {
    uint32_t len = be32(buf + pos);
    const unsigned char* type = buf + pos + 4;
    if (len > (uint32_t)(size - pos - 12)) {
      snprintf(why, why_sz, "%s: chunk past the end of the file", path);
      goto done;
    }
    uint32_t crc = (uint32_t)crc32(0L, type, len + 4);
    if (crc != be32(buf + pos + 8 + len)) {
      snprintf(why, why_sz, "%s: bad CRC in chunk %.4s", path, (const char*)type);
      goto done;
    }
    if (first && (memcmp(type, "IHDR", 4) != 0 || len != 13)) {
      snprintf(why, why_sz, "%s: first chunk is not IHDR", path);
      goto done;
    }
    if (first) {
      info->width = (int)be32(type + 4);
      info->height = (int)be32(type + 8);
      info->bit_depth = type[12];
      info->color_type = type[13];
      if (type[16] != 0) {
        snprintf(why, why_sz, "%s: interlaced (not what pngcairo writes)", path);
        goto done;
      }
    }
    if (memcmp(type, "IDAT", 4) == 0) {
      unsigned char* nb = realloc(idat, idat_n + len + 1);
      if (!nb) goto done;
      idat = nb;
      memcpy(idat + idat_n, type + 4, len);
      idat_n += len;
    }
    if (memcmp(type, "IEND", 4) == 0) seen_end = 1;
    first = 0;
    pos += 12 + (long)len;
  }
  if (!seen_end || idat_n == 0) {
    snprintf(why, why_sz, "%s: %s", path, idat_n == 0 ? "no IDAT" : "no IEND");
    goto done;
  }
  if (info->width <= 0 || info->height <= 0) {
    snprintf(why, why_sz, "%s: empty image %dx%d", path, info->width, info->height);
    goto done;
  }
  // decode and count colourful pixels
  int bpp = info->color_type == 2 ? 3 : info->color_type == 6 ? 4 : 0;
  if (info->bit_depth != 8 || bpp == 0) {  // valid PNG, but no pixel count
    rc = 0;
    goto done;
  }
  size_t stride = (size_t)info->width * (size_t)bpp;
  uLongf raw_n = (uLongf)((stride + 1) * (size_t)info->height);
  unsigned char* raw = malloc(raw_n);
  if (!raw || uncompress(raw, &raw_n, idat, (uLong)idat_n) != Z_OK ||
      raw_n != (stride + 1) * (size_t)info->height) {
    free(raw);
    snprintf(why, why_sz, "%s: image data does not inflate to %dx%d", path, info->width,
             info->height);
    goto done;
  }
  unsigned char* prev = NULL;
  for (int y = 0; y < info->height; y++) {
    unsigned char* row = raw + (size_t)y * (stride + 1);
    int filter = row[0];
    unsigned char* px = row + 1;
    for (size_t i = 0; i < stride; i++) {
      int a = i >= (size_t)bpp ? px[i - (size_t)bpp] : 0;
      int b = prev ? prev[i] : 0;
      int c = prev && i >= (size_t)bpp ? prev[i - (size_t)bpp] : 0;
      int v = px[i];
      switch (filter) {
        case 0: break;
        case 1: v += a; break;
        case 2: v += b; break;
        case 3: v += (a + b) / 2; break;
        case 4: v += paeth(a, b, c); break;
        default:
          free(raw);
          snprintf(why, why_sz, "%s: bad filter %d on row %d", path, filter, y);
          goto done;
      }
      px[i] = (unsigned char)v;
    }
    for (int x = 0; x < info->width; x++) {
      const unsigned char* p = px + (size_t)x * (size_t)bpp;
      int hi = p[0] > p[1] ? p[0] : p[1], lo = p[0] < p[1] ? p[0] : p[1];
      if (p[2] > hi) hi = p[2];
      if (p[2] < lo) lo = p[2];
      if (hi - lo > 60) info->colourful++;
    }
    prev = px;
  }
  info->pixels = (long)info->width * info->height;
  free(raw);
  rc = 0;
done:
  free(idat);
  free(buf);
  return rc;
}
