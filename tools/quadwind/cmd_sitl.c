// `quadwind sitl px4|ardupilot`: an autopilot in the loop, through its simulator protocol
// (sitl: qws_px4_run, qws_ardupilot_run; docs/sitl.md).
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cmd.h"
#include "quadwind/sitl.h"

static const char* const usage_sitl =
    "usage: quadwind sitl px4|ardupilot [FILE] [--set KEY=VALUE]... [--seed N] [--out DIR]\n"
    "                    [--preset hover|track] [--case none|flapping|drag|both]\n"
    "                    [--address ADDR] [--port N] [--max-output SIZE] [--force]\n"
    "\n"
    "Flies the scenario with PX4 or ArduPilot as the vehicle's autopilot (software in the\n"
    "loop) and writes DIR as quadwind run does (timeseries.csv, summary.json, ...) with\n"
    "DIR/sitl.json (the bridge's counts). px4: PX4's simulator protocol, MAVLink over TCP\n"
    "(PX4 connects to port 4560), in lockstep; ardupilot: ArduPilot's JSON backend over UDP\n"
    "(ArduPilot sends to port 9002). The keys sitl.* (a group sitl = { ... } in FILE, or\n"
    "--set sitl.KEY=VALUE) set the home, the rates, the sensors and the motor map.\n"
    "  FILE              scenario file; without it the paper's defaults\n"
    "  --address ADDR    the address to listen on (default 127.0.0.1: this machine only;\n"
    "                    0.0.0.0 or :: for every interface)\n"
    "  --port N          the port (default 4560 for px4, 9002 for ardupilot)\n"
    "  --set, --seed, --out (default results/sitl), --preset, --case, --max-output,\n"
    "  --force: as run\n"
    "Exit codes: 0 scenario.duration flown, 2 bad input, 3 diverged, 4 the peer went away\n"
    "(closed, silent for sitl.timeout, or none within sitl.wait), 130/143 interrupted; the\n"
    "files are written in every case but 2. docs/sitl.md has the procedures for PX4 and\n"
    "ArduPilot.\n";

static volatile sig_atomic_t interrupted;
static void on_int(int sig) {
  interrupted = sig;
  qws_stop = 1;
}

// the model and the sitl keys: defaults, --preset, FILE, --case, --set (in that order)
static int build(const qwt_args* a, qw_model* m, qws_config* c) {
  char err[1024] = "";
  qwio_origin* o = calloc(1, sizeof *o);
  if (!o) return -1;
  qwt_args b = *a;
  b.file = NULL;
  b.aero_case = NULL;
  b.n_sets = 0;
  int rc = qwt_model_begin(&b, "sitl", m, o);
  *c = qws_config_default();
  if (rc == 0 && a->file && qws_load_file(a->file, m, o, c, err, sizeof err)) rc = -1;
  else if (rc == 0 && a->aero_case && qw_aero_set_case(&m->aero, a->aero_case)) {
    snprintf(err, sizeof err, "--case '%s': expected none, flapping, drag or both", a->aero_case);
    rc = -1;
  }
  for (int i = 0; rc == 0 && i < a->n_sets; i++) {
    int s = qws_apply_set(a->sets[i], c, err, sizeof err);
    if (s == 1) s = qwio_apply_set(a->sets[i], m, o, err, sizeof err);
    if (s) rc = -1;
  }
  if (rc == 0 && (qwio_compile(m, o, err, sizeof err) || qws_config_check(c, m, err, sizeof err)))
    rc = -1;
  free(o);
  if (rc && err[0]) fprintf(stderr, "quadwind sitl: %s\n", err);
  return rc;
}

static int parse_port(const char* s) {
  char* end = NULL;
  long v = s ? strtol(s, &end, 10) : 0;
  return s && end != s && !*end && v >= 1 && v <= 65535 ? (int)v : -1;
}

// the bridge's counts of bad input, when there was any
static void say_counts(const char* proto, const qws_counts* n) {
  const struct { uint64_t v; const char *one, *many; } k[] = {
      {n->garbage, "byte of garbage", "bytes of garbage"},
      {n->bad_crc, "frame with a wrong checksum", "frames with a wrong checksum"},
      {n->truncated, "frame cut short", "frames cut short"},
      {n->unknown, "frame of an unknown message", "frames of an unknown message"},
      {n->bad_flags, "frame with unknown flags", "frames with unknown flags"},
      {n->bad_packets, "packet of a wrong magic or length", "packets of a wrong magic or length"},
      {n->bad_values, "command value out of range or not finite",
       "command values out of range or not finite"},
      {n->extra, "command beyond one a frame", "commands beyond one a frame"},
      {n->resent, "reply sent again", "replies sent again"},
      {n->lost, "frame lost", "frames lost"},
      {n->resets, "firmware restart", "firmware restarts"},
      {n->refused, "second peer refused", "second peers refused"}};
  char line[1024];
  size_t w = 0;
  for (size_t i = 0; i < sizeof k / sizeof k[0] && w < sizeof line; i++)
    if (k[i].v)
      w += (size_t)snprintf(line + w, sizeof line - w, "%s%llu %s", w ? ", " : "",
                            (unsigned long long)k[i].v, k[i].v == 1 ? k[i].one : k[i].many);
  if (w) fprintf(stderr, "quadwind sitl %s: %s (DIR/sitl.json)\n", proto, line);
}

static int report(const char* proto, const qw_model* m, const qws_result* r, const char* out) {
  say_counts(proto, &r->n);
  const qwio_result* q = &r->run;
  if (interrupted) {
    fprintf(stderr, "quadwind sitl %s: interrupted at t = %.3f s; the files up to then are in "
            "%s/\n", proto, q->t_end, out);
    return 128 + interrupted;
  }
  if (r->end == QWS_END_DIVERGED) {
    fprintf(stderr, "quadwind sitl %s: diverged at t = %.4f s: %s; %s\n", proto, q->t_end,
            qw_divergence_name(q->diverged), q->state);
    return 3;
  }
  if (r->end != QWS_END_DURATION) {
    fprintf(stderr, "quadwind sitl %s: %s; the files up to then are in %s/\n", proto, r->why, out);
    return 4;
  }
  printf("sitl %s, peer %s: %.0f s in %.3f s (%.1fx real time), %llu frames; position std x "
         "%.4f y %.4f z %.5f m\nresults in %s/\n", proto, r->peer, m->scenario.duration,
         q->wall_s, q->wall_s > 0 ? q->t_end / q->wall_s : 0.0,
         (unsigned long long)r->n.frames_out, qw_stat_std(&q->stats.pos_err[0]),
         qw_stat_std(&q->stats.pos_err[1]), qw_stat_std(&q->stats.pos_err[2]), out);
  return 0;
}

int qwt_cmd_sitl(int argc, char** argv) {
  const char* proto = argc > 2 ? argv[2] : NULL;
  if (!proto || qwt_is_help(proto)) {
    fputs(usage_sitl, proto ? stdout : stderr);
    return proto ? 0 : 2;
  }
  if (strcmp(proto, "px4") && strcmp(proto, "ardupilot")) {
    fprintf(stderr, "quadwind sitl: '%s': expected px4 or ardupilot (see quadwind help sitl)\n",
            proto);
    return 2;
  }
  qwt_args a;
  int rc = qwt_args_get(argc - 1, argv + 1, "sitl",
                        QWT_RUN_OPTS " --address --port", usage_sitl, "results/sitl", &a);
  if (rc >= 0) return rc;
  qws_options o = qws_options_default();
  if (a.address) o.address = a.address;
  if (a.port && (o.port = parse_port(a.port)) < 0) {
    fprintf(stderr, "quadwind sitl: --port '%s': expected a port number from 1 to 65535\n", a.port);
    return 2;
  }
  o.out_dir = a.out;
  o.seed = a.seed;
  qw_model m;
  qws_config c;
  if (build(&a, &m, &c) || qwt_output_check(&m, "sitl", 1) ||
      qwt_folder_check(a.out, QWT_FOLDER_RUN, a.force, "sitl", 1))
    return 2;
  signal(SIGINT, on_int);
  signal(SIGTERM, on_int);
  signal(SIGPIPE, SIG_IGN);
  qws_result r;
  char err[1024];
  rc = !strcmp(proto, "px4") ? qws_px4_run(&m, &c, &o, &r, err, sizeof err)
                             : qws_ardupilot_run(&m, &c, &o, &r, err, sizeof err);
  if (rc) {
    fprintf(stderr, "quadwind sitl %s: %s\n", proto, err);
    return 2;
  }
  return report(proto, &m, &r, a.out);
}
