// The --threads option: how many OpenMP threads step one simulation.
#include "sheetflow/app/threads_option.hpp"

#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <string>
#include <thread>

#include "sheetflow/io/run_record.hpp"

namespace sheetflow::app {

void add_threads_option(CLI::App* sub, int& threads) {
  sub->add_option("--threads", threads,
                  "OpenMP threads of the step (default 1; 0: every core). A run repeats bit for bit with the same "
                  "count; other counts differ by round-off. With more than 1 the threads spin while they wait "
                  "(OMP_WAIT_POLICY=active unless set): use it on otherwise idle cores, or set OMP_WAIT_POLICY=passive")
      ->check(CLI::Range(0, 1024));
}

int resolve_threads(int requested) {
  if (requested > 0) return requested;
  const unsigned cores = std::thread::hardware_concurrency();
  return cores > 0 ? static_cast<int>(cores) : 1;
}

void spin_waiting_threads_when_asked(int argc, char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr) return;  // the user's choice (the tests set passive)
  int threads = 1;
  for (int k = 1; k < argc; ++k) {
    const std::string a = argv[k];
    if (a == "--threads" && k + 1 < argc) threads = std::atoi(argv[k + 1]);
    else if (a.rfind("--threads=", 0) == 0) threads = std::atoi(a.c_str() + std::strlen("--threads="));
  }
  const bool threads_given = std::any_of(argv + 1, argv + argc, [](const char* a) {
    return std::string(a).rfind("--threads", 0) == 0;
  });
  if (argc > 2 && std::string(argv[1]) == "resume" && !threads_given) {  // the threads its run was started with
    try {
      threads = read_run_record(argv[2]).threads;
    } catch (const std::exception&) {
      return;  // not a run folder: the command itself says so
    }
  }
  if (resolve_threads(threads) <= 1) return;
  if (::setenv("OMP_WAIT_POLICY", "active", 1) != 0) return;
  ::execv("/proc/self/exe", argv);  // returns only on failure: then run on with libgomp's default
}

std::string threads_text(int threads) {
  if (threads <= 1) return "1 thread";
  const char* policy = std::getenv("OMP_WAIT_POLICY");
  return std::to_string(threads) + " threads (OMP_WAIT_POLICY=" + (policy ? policy : "unset") + ")";
}

}  // namespace sheetflow::app
