// The engine's few vectorized loops (the contact law over a batch of contacts and its gather, the free turns of a
// batch of symmetric tops) each in two compiled forms: the build's own (AVX2 with the default x86-64-v3 target) and,
// with GCC on x86-64, an AVX-512 one, 8 doubles per instruction, chosen at run time where the processor has it.
// A loop's two forms run the same operations on each lane, so they give the same bits
// (tests/engine/wide_simd_test.cpp); docs/PERFORMANCE.md, session 22.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define SHEETFLOW_WIDE_SIMD 1
// On the AVX-512 form of a loop: compiled for AVX-512 with 512-bit vectors, every call inside inlined
// (flatten), so that nothing compiled for AVX-512 is reachable from elsewhere.
#define SHEETFLOW_AVX512_FORM \
  [[gnu::target("avx512f,avx512dq,avx512vl,avx512bw,avx512cd,prefer-vector-width=512"), gnu::flatten]]
#else
#define SHEETFLOW_WIDE_SIMD 0
#endif

namespace sheetflow {

// Lanes of the widest form: batches are padded to a multiple of it, so that every row goes through the
// vector body of a loop in either form and none through a scalar remainder, which could round otherwise.
inline constexpr unsigned kWideSimdLanes = 8;

// Whether the processor has AVX-512 F/DQ/VL/BW/CD and the system saves its registers.
bool wide_simd_supported();

// Whether the AVX-512 forms run: where supported, unless SHEETFLOW_NO_AVX512 is set in the environment or
// use_wide_simd(false) was called. Both forms give the same bits; the switch is for tests and measurements.
bool wide_simd_available();

// Turns the AVX-512 forms on (where supported) or off for the whole process, from the next step on.
void use_wide_simd(bool on);

}  // namespace sheetflow
