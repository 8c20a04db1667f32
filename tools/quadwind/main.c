// quadwind: the command-line tool. This file only dispatches: each command is
// its own file (cmd_*.c, declared in cmd.h).
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cmd.h"
#include "qwio_util.h"

static const char* const usage_main =
    "quadwind %s: quadcopter flight in wind shear, gusts and turbulence\n"
    "\n"
    "usage: quadwind COMMAND [options]\n"
    "\n"
    "commands:\n"
    "  run [FILE]     fly one scenario (FILE, or the paper's hover by default)\n"
    "  paper          the paper's study: hover and tracking in four aero cases\n"
    "  plot DIR       figures and a report of a run, study or campaign folder\n"
    "  check [FILE]   validate what run would fly with the same options, fly nothing\n"
    "  sweep FILE     a campaign: Monte Carlo seeds and parameter sweeps, all cores\n"
    "  wind [FILE]    export the wind alone, at a point or along a path\n"
    "  params [FILE]  list every parameter key with its unit and value\n"
    "  sitl px4|ardupilot [FILE]  fly PX4 or ArduPilot as the autopilot (software in the loop)\n"
    "  help [COMMAND] this text, or what COMMAND takes\n"
    "  version        print the version\n"
    "\n"
    "'quadwind help COMMAND' (or 'quadwind COMMAND --help') describes each command;\n"
    "every option also as --opt=value; docs/cli.md has them all. Exit codes: 0\n"
    "success, 2 bad input or usage, 3 the simulation diverged.\n";

static const struct {
  const char* name;
  int (*run)(int argc, char** argv);
} k_commands[] = {
    {"run", qwt_cmd_run},     {"paper", qwt_cmd_paper}, {"check", qwt_cmd_check},
    {"plot", qwt_cmd_plot},   {"sweep", qwt_cmd_sweep}, {"wind", qwt_cmd_wind},
    {"params", qwt_cmd_params}, {"sitl", qwt_cmd_sitl},
};

// a closed standard stream gets /dev/null opened read-only in its place: no
// output file can land on it, and writing to it still fails (EBADF)
static void hold_std_fds(void) {
  for (int fd = 0; fd <= 2; fd++) {
    if (fcntl(fd, F_GETFD) != -1 || errno != EBADF) continue;
    int n = open("/dev/null", O_RDONLY);
    if (n >= 0 && n != fd) close(n);  // fd was taken meanwhile: leave it
  }
}

static int run_command(const char* c, int argc, char** argv) {
  for (size_t i = 0; i < sizeof k_commands / sizeof k_commands[0]; i++)
    if (!strcmp(c, k_commands[i].name)) return k_commands[i].run(argc, argv);
  return -1;
}

// an unknown command: the likely one
static int unknown_command(const char* c) {
  const char* names[sizeof k_commands / sizeof k_commands[0] + 2];
  int n = 0;
  for (size_t i = 0; i < sizeof k_commands / sizeof k_commands[0]; i++) names[n++] = k_commands[i].name;
  names[n++] = "help";
  names[n++] = "version";
  char dym[96];
  fprintf(stderr, "quadwind: unknown command '%s'%s (see quadwind help)\n", c,
          qwio_did_you_mean(dym, sizeof dym, qwio_suggest(c, names, n)));
  return 2;
}

static int dispatch(int argc, char** argv) {
  if (argc < 2 || qwt_is_help(argv[1])) {
    printf(usage_main, QW_VERSION_STRING);
    return argc < 2 ? 2 : 0;
  }
  const char* c = argv[1];
  if (!strcmp(c, "help")) {
    if (argc == 2) return printf(usage_main, QW_VERSION_STRING), 0;
    if (argc > 3) {
      fprintf(stderr, "quadwind help: one COMMAND at most (see quadwind help)\n");
      return 2;
    }
    if (!strcmp(argv[2], "help")) return printf(usage_main, QW_VERSION_STRING), 0;
    if (!strcmp(argv[2], "version")) return printf("usage: quadwind version\n"), 0;
    // quadwind help CMD is quadwind CMD --help
    char help[] = "--help";
    char* av[4] = {argv[0], argv[2], help, NULL};
    int rc = run_command(argv[2], 3, av);
    return rc >= 0 ? rc : unknown_command(argv[2]);
  }
  int rc = run_command(c, argc, argv);
  if (rc >= 0) return rc;
  if (!strcmp(c, "version") || !strcmp(c, "--version")) {
    printf("quadwind %s\n", QW_VERSION_STRING);
    return 0;
  }
  return unknown_command(c);
}

int main(int argc, char** argv) {
  hold_std_fds();
  int rc = dispatch(argc, argv);
  // what was printed must have been written (a full disk, a closed stdout)
  errno = 0;
  if ((fflush(stdout) != 0 || ferror(stdout)) && rc == 0) {
    fprintf(stderr, "quadwind: cannot write to standard output: %s\n",
            strerror(errno ? errno : EIO));
    rc = 2;
  }
  return rc;
}
