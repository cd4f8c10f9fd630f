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

// Calls part(ThreadPart) once on each thread of a team of `threads`; with one thread, directly on the calling
// thread. A one-thread OpenMP region is not free: libgomp starts a team for it and, on a thread it did not
// create (each critical-angle repeat steps on its own std::thread), ends it with a futex system call — four
// per time step were 13 % of a 250-grain tilting bed's step (docs/PERFORMANCE.md, session 13). The part may
// hold orphaned `omp barrier`/`omp single` directives; they bind to the team, or to the calling thread alone.
template <class Part>
void on_each_thread(int threads, Part&& part) {
  if (threads <= 1) {
    part(ThreadPart{});
    return;
  }
#pragma omp parallel num_threads(threads)
  part(this_thread_part());
}

}  // namespace sheetflow
