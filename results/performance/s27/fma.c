#include <stdio.h>
#include <time.h>
#include <stdlib.h>
// Throughput-bound: 16 independent multiply-add chains (an SMT sibling halves it); latency-bound: one chain.
int main(int argc, char** argv) {
  const long n = atol(argv[1]); const int lat = argc > 2;
  double a[16]; for (int k = 0; k < 16; ++k) a[k] = 1.0 + k * 1e-9;
  const double m = 0.9999999, c = 1e-7;
  struct timespec t0, t1; clock_gettime(CLOCK_MONOTONIC, &t0);
  if (lat) { double x = a[0]; for (long i = 0; i < 16 * n; ++i) x = x * m + c; a[0] = x; }
  else for (long i = 0; i < n; ++i) {
#pragma GCC unroll 16
    for (int k = 0; k < 16; ++k) a[k] = a[k] * m + c;
  }
  clock_gettime(CLOCK_MONOTONIC, &t1);
  double s = 0; for (int k = 0; k < 16; ++k) s += a[k];
  printf("%s %.3f s (%g)\n", lat ? "latency" : "throughput", (t1.tv_sec - t0.tv_sec) + 1e-9 * (t1.tv_nsec - t0.tv_nsec), s);
}
