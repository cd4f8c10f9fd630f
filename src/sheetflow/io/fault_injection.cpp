// SHEETFLOW_KILL_AT: read once; counts the visits of the named point.
#include "sheetflow/io/fault_injection.hpp"

#include <csignal>
#include <cstdlib>
#include <cstring>
#include <string>

namespace sheetflow {

void kill_point(const char* point) {
  static const std::string target = [] {
    const char* v = std::getenv("SHEETFLOW_KILL_AT");
    return std::string(v ? v : "");
  }();
  if (target.empty()) return;
  const auto colon = target.rfind(':');
  if (colon == std::string::npos || target.compare(0, colon, point) != 0) return;
  static long visits = 0;
  if (++visits == std::atol(target.c_str() + colon + 1)) std::raise(SIGKILL);
}

}  // namespace sheetflow
