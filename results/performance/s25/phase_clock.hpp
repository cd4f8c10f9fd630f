// TEMPORARY instrumentation (not for commit): per-thread time between marks, by rdtsc.
#pragma once
#ifdef SHEETFLOW_PHASE_CLOCK
#include <x86intrin.h>
#include <omp.h>
#include <cstdio>
#include <cstdint>
namespace sheetflow::phase_clock {
inline constexpr int kMarks = 24;
inline const char* const kNames[kMarks] = {"start(outside)", "kick_drift", "skin", "conc", "barrier1", "rebuild",
  "sumc_gravity", "zero_span", "pairs", "walls", "barrier2", "gather", "fluid_pass1", "barrier3", "single_column",
  "fluid_pass2", "kick2", "end_join", "", "", "", "", "", ""};
struct alignas(64) PerThread { std::uint64_t last = 0; std::uint64_t acc[kMarks] = {}; std::uint64_t n[kMarks] = {}; };
struct Clock {
  PerThread t[2];
  ~Clock() {
    for (int k = 0; k < 2; ++k) {
      std::uint64_t tot = 0;
      for (int m = 0; m < kMarks; ++m) tot += t[k].acc[m];
      if (!tot) continue;
      std::fprintf(stderr, "phase clock thread %d (cycles total %.3g)\n", k, double(tot));
      for (int m = 0; m < kMarks; ++m)
        if (t[k].n[m]) std::fprintf(stderr, "  %-16s %6.2f %%  %8.0f cycles/call  calls %llu\n", kNames[m],
                                   100.0 * t[k].acc[m] / tot, double(t[k].acc[m]) / t[k].n[m], (unsigned long long)t[k].n[m]);
    }
  }
};
inline Clock clock;
inline void mark(int id) {
  const int me = omp_get_thread_num();
  if (me > 1) return;
  const std::uint64_t now = __rdtsc();
  PerThread& p = clock.t[me];
  if (p.last) { p.acc[id] += now - p.last; ++p.n[id]; }
  p.last = now;
}
}  // namespace sheetflow::phase_clock
#define SHEETFLOW_MARK(id) ::sheetflow::phase_clock::mark(id)
#else
#define SHEETFLOW_MARK(id) ((void)0)
#endif
