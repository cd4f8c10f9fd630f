// The --threads option: how many OpenMP threads step one simulation.
#include "sheetflow/app/threads_option.hpp"

#include <thread>

namespace sheetflow::app {

void add_threads_option(CLI::App* sub, int& threads) {
  sub->add_option("--threads", threads,
                  "OpenMP threads of the step (default 1; 0: every core). A run repeats bit for bit with the same "
                  "count; other counts differ by round-off. Use more than 1 only on otherwise idle cores, or set "
                  "OMP_WAIT_POLICY=passive")
      ->check(CLI::Range(0, 1024));
}

int resolve_threads(int requested) {
  if (requested > 0) return requested;
  const unsigned cores = std::thread::hardware_concurrency();
  return cores > 0 ? static_cast<int>(cores) : 1;
}

}  // namespace sheetflow::app
