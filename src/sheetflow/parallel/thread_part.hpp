// The calling OpenMP thread's share of a loop cut into one contiguous part per thread (the same cut
// everywhere in the step, so that each thread keeps working on the same bodies in its own core's cache).
#pragma once

#include <cstddef>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace sheetflow {

struct ThreadPart {
  std::size_t index = 0, count = 1;  // this thread, of how many in the team
  // [begin, end) of n items.
  std::size_t begin(std::size_t n) const { return n * index / count; }
  std::size_t end(std::size_t n) const { return n * (index + 1) / count; }
};

// Inside a parallel region: this thread's part; outside (or without OpenMP): the whole.
inline ThreadPart this_thread_part() {
#ifdef _OPENMP
  return {static_cast<std::size_t>(omp_get_thread_num()), static_cast<std::size_t>(omp_get_num_threads())};
#else
  return {};
#endif
}

}  // namespace sheetflow
