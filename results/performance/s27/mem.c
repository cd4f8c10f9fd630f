#include <stdio.h>
#include <stdlib.h>
#include <time.h>
// Random dependent loads over a buffer of the given size (KB): the latency of the level that holds it.
int main(int argc, char** argv) {
  const size_t kb = atol(argv[1]), n = kb * 1024 / sizeof(size_t); const long steps = atol(argv[2]);
  size_t* next = malloc(n * sizeof(size_t));
  for (size_t i = 0; i < n; ++i) next[i] = i;
  srand(1); for (size_t i = n - 1; i > 0; --i) { size_t j = (size_t)rand() % i; size_t t = next[i]; next[i] = next[j]; next[j] = t; }
  struct timespec t0, t1; size_t p = 0;
  for (long s = 0; s < n; ++s) p = next[p];
  clock_gettime(CLOCK_MONOTONIC, &t0);
  for (long s = 0; s < steps; ++s) p = next[p];
  clock_gettime(CLOCK_MONOTONIC, &t1);
  printf("%zu KB: %.2f ns per load (%zu)\n", kb, ((t1.tv_sec - t0.tv_sec) * 1e9 + (t1.tv_nsec - t0.tv_nsec)) / steps, p);
}
