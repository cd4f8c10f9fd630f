#include "sheetflow/parallel/wide_simd.hpp"

#include <atomic>
#include <cstdlib>

namespace sheetflow {

bool wide_simd_supported() {
#if SHEETFLOW_WIDE_SIMD
  // libgcc's feature bits count AVX-512 only where the system saves its registers (XCR0).
  static const bool supported = [] {
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
           __builtin_cpu_supports("avx512vl") && __builtin_cpu_supports("avx512bw") &&
           __builtin_cpu_supports("avx512cd");
  }();
  return supported;
#else
  return false;
#endif
}

namespace {

std::atomic<bool>& wide_simd_choice() {
  static std::atomic<bool> choice{wide_simd_supported() && std::getenv("SHEETFLOW_NO_AVX512") == nullptr};
  return choice;
}

}  // namespace

bool wide_simd_available() { return wide_simd_choice().load(std::memory_order_relaxed); }

void use_wide_simd(bool on) { wide_simd_choice().store(on && wide_simd_supported(), std::memory_order_relaxed); }

}  // namespace sheetflow
