#pragma once
#include <x86intrin.h>
#include <omp.h>
#include <cstdio>
#include <cstdint>
namespace sheetflow::probe {
struct Acc {
  std::uint64_t last[2][32] = {};
  std::uint64_t prev[2] = {};
  double sum[2][32] = {};
  std::uint64_t count[2][32] = {};
  ~Acc() {
    std::fprintf(stderr, "probe point: thread0 thread1 (Mcycles total, count)\n");
    for (int p = 0; p < 32; ++p)
      if (count[0][p] || count[1][p])
        std::fprintf(stderr, "P%02d %10.1f %10.1f   %llu %llu\n", p, sum[0][p] * 1e-6, sum[1][p] * 1e-6,
                     (unsigned long long)count[0][p], (unsigned long long)count[1][p]);
  }
};
inline Acc g;
inline void at(int point) {
  const int t = omp_get_thread_num() & 1;
  const std::uint64_t now = __rdtsc();
  if (point != 0) { g.sum[t][point] += double(now - g.prev[t]); ++g.count[t][point]; }
  g.prev[t] = now;
}
}  // namespace sheetflow::probe
