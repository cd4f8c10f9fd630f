// SIGINT and SIGTERM during a long run: the run stops at its next output time with a checkpoint, instead of
// dying mid-step. Installed for the lifetime of one object; the previous handlers come back after it.
#pragma once

namespace sheetflow::app {

class StopOnSignal {
 public:
  StopOnSignal();
  ~StopOnSignal();
  StopOnSignal(const StopOnSignal&) = delete;
  StopOnSignal& operator=(const StopOnSignal&) = delete;
  static bool requested();
  static int signal_number();  // 0 if none arrived
};

}  // namespace sheetflow::app
