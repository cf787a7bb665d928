/* Differential replay harness for the generated monitor (tests/integration/codegen_replay_test.cc):
   reads samples as 12 little-endian doubles each (t, ram_position, motor_angle, phase currents
   a b c, bus voltage, bus current, winding temperature, load force, current command, current
   limited), runs emaphm_monitor_step on each, and writes per sample
     updated, theta[4], theta_sigma[4]
   and, when updated, checks, indicator[5], indicator_sigma[5], exceed[5], alarm[5],
   mode_active[4], confidence[4], severity[4], severity_sigma[4], mode_mask, isolated_mode,
   jam_active, jam_severity (0 while no jam),
   all as doubles (every NaN written as 0x7ff8000000000000). Usage: replay IN OUT. */
#include <stdio.h>
#include <string.h>

#include "monitor.h"

static void put(FILE* f, double v) {
  unsigned char b[8];
  if (v != v) {
    static const unsigned char nan_bytes[8] = {0, 0, 0, 0, 0, 0, 0xf8, 0x7f};
    memcpy(b, nan_bytes, 8);
  } else {
    memcpy(b, &v, 8);
  }
  fwrite(b, 1, 8, f);
}

static void put_n(FILE* f, const double* v, int n) {
  int i;
  for (i = 0; i < n; ++i) put(f, v[i]);
}

static void put_i(FILE* f, const int32_t* v, int n) {
  int i;
  for (i = 0; i < n; ++i) put(f, (double)v[i]);
}

int main(int argc, char** argv) {
  FILE *in, *out;
  double v[12];
  emaphm_monitor_state s;
  if (argc != 3) return 2;
  in = fopen(argv[1], "rb");
  out = fopen(argv[2], "wb");
  if (in == NULL || out == NULL) return 2;
  emaphm_monitor_init(&s);
  while (fread(v, sizeof v[0], 12, in) == 12) {
    emaphm_monitor_sample x;
    const emaphm_monitor_output* o;
    x.t = v[0];
    x.ram_position = v[1];
    x.motor_angle = v[2];
    x.phase_current[0] = v[3];
    x.phase_current[1] = v[4];
    x.phase_current[2] = v[5];
    x.bus_voltage = v[6];
    x.bus_current = v[7];
    x.winding_temperature = v[8];
    x.load_force = v[9];
    x.current_command = v[10];
    x.current_limited = v[11];
    o = emaphm_monitor_step(&s, &x);
    put(out, (double)o->updated);
    put_n(out, o->theta, 4);
    put_n(out, o->theta_sigma, 4);
    if (o->updated) {
      put(out, (double)o->checks);
      put_n(out, o->indicator, 5);
      put_n(out, o->indicator_sigma, 5);
      put_i(out, o->exceed, 5);
      put_i(out, o->alarm, 5);
      put_i(out, o->mode_active, 4);
      put_n(out, o->confidence, 4);
      put_n(out, o->severity, 4);
      put_n(out, o->severity_sigma, 4);
      put(out, (double)o->mode_mask);
      put(out, (double)o->isolated_mode);
      put(out, (double)o->jam_active);
      put(out, o->jam_active ? o->jam_severity : 0.0);
    }
  }
  fclose(in);
  return fclose(out) == 0 ? 0 : 1;
}
