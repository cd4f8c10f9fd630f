// Fuzzes checkpoint restore (restore_checkpoint_bytes): any bytes restore the scene or are refused with a
// std::runtime_error, and a restored scene takes a step (as a resumed run does next) that may refuse an
// absurd state with the engine's own errors (a NaN source into the fluid: std::invalid_argument) but
// never reads out of bounds. The first byte chooses how the rest is used: bit 0 set, as a payload wrapped in a
// valid header (so that mutations get past the CRC and reach the payload reader); bit 1 set, restored
// into the dry scene (no fluid) instead of the wet one.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "checkpoint_scene.hpp"
#include "fuzz_input.hpp"
#include "sheetflow/io/checkpoint.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // The wrapping must match what io/checkpoint.cpp writes, or the payload mode would test nothing.
  const auto sim = sheetflow::fuzz::checkpoint_scene(true);
  const std::string bytes = sheetflow::checkpoint_bytes(*sim, "protocol");
  const std::string payload = sheetflow::fuzz::checkpoint_payload(bytes);
  if (sheetflow::fuzz::checkpoint_header(payload) + payload != bytes)
    sheetflow::fuzz::broken("fuzz/checkpoint_scene.hpp's header no longer matches io/checkpoint.cpp's");
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sheetflow;
  if (size == 0) return 0;
  const bool wrap = (data[0] & 1) != 0, with_fluid = (data[0] & 2) == 0;
  const std::string rest = fuzz::text_of(data + 1, size - 1);
  const auto sim = fuzz::checkpoint_scene(with_fluid);
  try {
    restore_checkpoint_bytes(wrap ? fuzz::checkpoint_header(rest) + rest : rest, "fuzz checkpoint", *sim);
  } catch (const std::runtime_error&) {
    return 0;
  }
  try {
    sim->step();
  } catch (const std::invalid_argument&) {
  } catch (const std::runtime_error&) {
  }
  return 0;
}
