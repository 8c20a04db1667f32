// quadwind io: a model written back as a scenario file (libconfig syntax),
// every parameter nested by its dotted key, each value the shortest text that
// reads back to the same stored value.
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "quadwind/io.h"

static void write_value(FILE* f, const qw_model* m, const qw_param* p, int j) {
  double v = qw_param_get_number(m, p, j);
  if (p->type == QW_P_ENUM)
    fprintf(f, "\"%s\"", p->names[(int)v]);
  else if (p->type == QW_P_INT)
    fprintf(f, "%d", (int)v);
  else if (p->type == QW_P_BOOL)
    fprintf(f, "%s", v != 0.0 ? "true" : "false");
  else {
    // the shortest text that reads back to the same stored value
    char buf[64];
    qw_model probe = *m;
    const double* stored = (const double*)((const char*)m + p->offset) + j;
    for (int prec = 15; prec <= 17; prec++) {
      snprintf(buf, sizeof buf, "%.*g", prec, v);
      char e[64];
      if (qw_param_set_number(&probe, p, j, strtod(buf, NULL), e, sizeof e) == 0 &&
          ((const double*)((const char*)&probe + p->offset))[j] == *stored)
        break;
    }
    fprintf(f, "%s", buf);
    if (!strpbrk(buf, ".eEn")) fputs(".0", f);
  }
}

// split a dotted key into its parts; returns their count
static int key_parts(const char* key, char parts[8][48]) {
  int np = 0;
  const char* s = key;
  while (*s && np < 8) {
    const char* dot = strchr(s, '.');
    size_t l = dot ? (size_t)(dot - s) : strlen(s);
    if (l >= sizeof parts[0]) l = sizeof parts[0] - 1;
    memcpy(parts[np], s, l);
    parts[np][l] = '\0';
    np++;
    s = dot ? dot + 1 : s + l;
  }
  return np;
}

// the field's file (the alias wind.field.file), after wind.field.enabled: its real path in
// quotes, \ and " escaped as libconfig reads them
static void write_field_file(FILE* f, const qw_model* m, int depth) {
  const char* path = m->wind.field.data ? qwio_field_path(m->wind.field.data) : NULL;
  if (!path) return;
  fprintf(f, "%*sfile = \"", 2 * depth, "");
  for (const char* c = path; *c; c++) {
    if (*c == '"' || *c == '\\') fputc('\\', f);
    fputc(*c, f);
  }
  fprintf(f, "\";  # the gridded field's file\n");
}

int qwio_write_scenario(FILE* f, const qw_model* m) {
  int n;
  const qw_param* tab = qw_params(&n);
  char open[8][48];
  int depth = 0;
  fprintf(f, "# quadwind %s: the full parameter set of this run\n", QW_VERSION_STRING);
  for (int i = 0; i < n; i++) {
    const qw_param* p = &tab[i];
    if (p->type == QW_P_FLAGS) continue;  // an alias: the fields it sets are written
    char parts[8][48];
    int np = key_parts(p->key, parts);
    // close the groups this key leaves, open the ones it enters
    int common = 0;
    while (common < depth && common < np - 1 && strcmp(open[common], parts[common]) == 0) common++;
    while (depth > common) {
      depth--;
      fprintf(f, "%*s};\n", 2 * depth, "");
    }
    while (depth < np - 1) {
      fprintf(f, "%*s%s = {\n", 2 * depth, "", parts[depth]);
      snprintf(open[depth], sizeof open[depth], "%s", parts[depth]);
      depth++;
    }
    fprintf(f, "%*s%s = ", 2 * depth, "", parts[np - 1]);
    if (p->count > 1) fputc('[', f);
    for (int j = 0; j < p->count; j++) {
      if (j) fputs(", ", f);
      write_value(f, m, p, j);
    }
    if (p->count > 1) fputc(']', f);
    fprintf(f, ";  # %s%s%s%s\n", p->help, p->unit[0] ? " (" : "", p->unit, p->unit[0] ? ")" : "");
    if (strcmp(p->key, "wind.field.enabled") == 0) write_field_file(f, m, depth);
  }
  while (depth > 0) {
    depth--;
    fprintf(f, "%*s};\n", 2 * depth, "");
  }
  return ferror(f) ? -1 : 0;
}
