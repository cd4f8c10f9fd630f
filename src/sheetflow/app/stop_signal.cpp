// Signal handlers that only set a flag (the step loop polls it at output times).
#include "sheetflow/app/stop_signal.hpp"

#include <csignal>

namespace sheetflow::app {

namespace {
volatile std::sig_atomic_t g_signal = 0;
extern "C" void note_signal(int s) { g_signal = s; }
using Handler = void (*)(int);
Handler g_previous_int = SIG_DFL, g_previous_term = SIG_DFL;
}  // namespace

StopOnSignal::StopOnSignal() {
  g_signal = 0;
  g_previous_int = std::signal(SIGINT, note_signal);
  g_previous_term = std::signal(SIGTERM, note_signal);
}

StopOnSignal::~StopOnSignal() {
  std::signal(SIGINT, g_previous_int == SIG_ERR ? SIG_DFL : g_previous_int);
  std::signal(SIGTERM, g_previous_term == SIG_ERR ? SIG_DFL : g_previous_term);
}

bool StopOnSignal::requested() { return g_signal != 0; }
int StopOnSignal::signal_number() { return g_signal; }

}  // namespace sheetflow::app
