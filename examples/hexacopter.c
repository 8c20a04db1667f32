// Fly the hexacopter preset through the library API: the paper's hover in the default
// wind (shear, gust, Dryden turbulence) with six rotors from vehicle.layout = hex.
// The vehicle's numbers are those of vehicles/hexacopter.cfg, set here by key.
#include <stdio.h>

#include <quadwind/quadwind.h>

int main(void) {
  static const char* const sets[] = {
      "vehicle.layout=hex",       "vehicle.mass=2.02",
      "vehicle.arm=0.243",        "vehicle.inertia=0.011,0.015,0.021",
      "vehicle.l_flap=0.091",     "vehicle.c_thrust=8.54858e-6",
      "vehicle.c_torque=5.129e-7", "vehicle.area=0.1005,0.1005,0.4489",
      "vehicle.omega_max=1500",   "vehicle.motor_tau=0.0125",
      // the rate loop retuned for the larger moment-to-inertia ratio (vehicles/hexacopter.cfg)
      "controller.rate_roll.kp=0.1", "controller.rate_roll.ki=0.3", "controller.rate_roll.kd=0.006",
      "controller.rate_pitch.kp=0.1", "controller.rate_pitch.ki=0.3",
      "controller.rate_pitch.kd=0.006", "controller.rate_yaw.kp=2.5", "controller.rate_yaw.ki=2",
      "controller.rate_yaw.kd=0.05", NULL};
  qw_model m = qw_model_default();
  char key[96], err[256];
  for (int i = 0; sets[i]; i++)
    if (qw_param_apply(&m, sets[i], err, sizeof err)) {
      fprintf(stderr, "hexacopter: %s\n", err);
      return 1;
    }
  if (qw_model_compile(&m, key, sizeof key, err, sizeof err)) {
    fprintf(stderr, "hexacopter: %s\n", err);
    return 1;
  }
  printf("%d rotors, hover %.1f rad/s each, largest thrust %.1f N (weight %.1f N)\n",
         m.derived.n_rotor, m.derived.omega_hover[0], m.derived.par.thrust_max, m.vehicle.mass * m.env.gravity);

  qw_data d;
  qw_stats st;
  qw_reset(&m, &d, 1);
  qw_stats_init(&st);
  uint64_t n = (uint64_t)(m.scenario.duration / m.scenario.dt + 0.5);
  int rc = QW_OK;
  for (uint64_t i = 0; i < n && rc == QW_OK; i++) {
    rc = qw_step(&m, &d);
    qw_stats_add(&m, &d, &st);
  }
  if (rc) {
    printf("diverged at t = %.3f s: %s\n", d.time, qw_divergence_name(rc));
    return 1;
  }
  printf("rotor speeds at the end:");
  for (int i = 0; i < m.derived.n_rotor; i++) printf(" %.1f", d.omega[i]);
  printf(" rad/s\n");
  double sx = qw_stat_std(&st.pos_err[0]), sy = qw_stat_std(&st.pos_err[1]);
  printf("60 s hover: ok, position std x %.4f y %.4f z %.5f m\n", sx, sy,
         qw_stat_std(&st.pos_err[2]));
  // the paper's vehicle holds about 0.025 m in this wind; ten times that is a failure
  return sx < 0.25 && sy < 0.25 ? 0 : 1;
}
