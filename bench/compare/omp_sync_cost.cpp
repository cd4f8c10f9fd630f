// What an OpenMP region and a barrier cost on this machine (docs/PERFORMANCE.md, session 17): the fixed
// price of each parallel part of a step.
//
//   sheetflow_omp_sync_cost [THREADS [ROUNDS]]
//       Times ROUNDS (default 200 000) empty `omp parallel` regions and ROUNDS barriers inside one region, on
//       THREADS threads (default 2), and prints microseconds per region and per barrier. Run with
//       OMP_WAIT_POLICY=active, as `sheetflow --threads N` does.
#include <omp.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv) {
  const int threads = argc > 1 ? std::atoi(argv[1]) : 2;
  const int rounds = argc > 2 ? std::atoi(argv[2]) : 200000;
  volatile int sink = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (int i = 0; i < rounds; ++i) {
#pragma omp parallel num_threads(threads)
    {
      if (omp_get_thread_num() == 0) sink = sink + 1;
    }
  }
  const auto t1 = std::chrono::steady_clock::now();
#pragma omp parallel num_threads(threads)
  for (int i = 0; i < rounds; ++i) {
#pragma omp barrier
  }
  const auto t2 = std::chrono::steady_clock::now();
  const auto us = [&](auto a, auto b) { return std::chrono::duration<double, std::micro>(b - a).count() / rounds; };
  std::printf("threads=%d region_us=%.3f barrier_us=%.3f\n", threads, us(t0, t1), us(t1, t2));
  return 0;
}
