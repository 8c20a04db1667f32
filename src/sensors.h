// Sensors: what the controller sees (src/sensors.c; docs/controllers.md, "Sensors").
#ifndef QUADWIND_SENSORS_H
#define QUADWIND_SENSORS_H

#include "internal.h"

// reset with the run's seed; d->sensed from the state at d->time; the true-state path alone
void qw_sensors_reset(const qw_model* m, qw_data* d, uint64_t seed);
void qw_sensors_update(const qw_model* m, qw_data* d);
void qw_sensors_truth(const qw_model* m, qw_data* d);

#endif
