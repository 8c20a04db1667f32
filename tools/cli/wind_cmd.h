// `quadwind wind`: the wind alone (shear, gusts, turbulence), at a fixed point or along
// a path, for feeding another simulator (docs/wind.md, "Wind export").
#ifndef QUADWIND_CLI_WIND_CMD_H
#define QUADWIND_CLI_WIND_CMD_H

// run the command; argv[1] is "wind"; returns the process exit code (0, or 2 on bad input)
int qwc_cmd_wind(int argc, char** argv);

#endif
