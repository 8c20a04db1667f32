// quadwind: the command-line tool. This file only dispatches: each command is
// its own file (cmd_*.c, declared in cmd.h).
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cmd.h"

static const char* const usage_main =
    "quadwind %s: quadcopter flight in wind shear, gusts and turbulence\n"
    "\n"
    "usage: quadwind COMMAND [options]\n"
    "\n"
    "commands:\n"
    "  run [FILE]     fly one scenario (FILE, or the paper's hover by default)\n"
    "  paper          the paper's study: hover and tracking in four aero cases\n"
    "  plot DIR       figures and a report of a run or study folder\n"
    "  check FILE     validate a scenario file and its overrides, fly nothing\n"
    "  sweep FILE     a campaign: Monte Carlo seeds and parameter sweeps, all cores\n"
    "  wind [FILE]    export the wind alone, at a point or along a path\n"
    "  params         list every parameter key with its unit and default\n"
    "  version        print the version\n"
    "\n"
    "'quadwind COMMAND --help' describes each command. Exit codes: 0 success,\n"
    "2 bad input or usage, 3 the simulation diverged.\n";

static const struct {
  const char* name;
  int (*run)(int argc, char** argv);
} k_commands[] = {
    {"run", qwc_cmd_run},     {"paper", qwc_cmd_paper}, {"check", qwc_cmd_check},
    {"plot", qwc_cmd_plot},   {"sweep", qwc_cmd_sweep}, {"wind", qwc_cmd_wind},
    {"params", qwc_cmd_params},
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

static int dispatch(int argc, char** argv) {
  if (argc < 2 || qwc_is_help(argv[1])) {
    printf(usage_main, QW_VERSION_STRING);
    return argc < 2 ? 2 : 0;
  }
  const char* c = argv[1];
  for (size_t i = 0; i < sizeof k_commands / sizeof k_commands[0]; i++)
    if (!strcmp(c, k_commands[i].name)) return k_commands[i].run(argc, argv);
  if (!strcmp(c, "version") || !strcmp(c, "--version")) {
    printf("quadwind %s\n", QW_VERSION_STRING);
    return 0;
  }
  fprintf(stderr, "quadwind: unknown command '%s' (see quadwind --help)\n", c);
  return 2;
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
