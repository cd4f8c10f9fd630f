// Writes the valid seeds of fuzz/corpus/checkpoint (scripts/fuzz.sh --seeds): checkpoints of the fuzzer's
// two scenes after some steps, each whole (mode byte 0 or 2) and as a bare payload (1 or 3).
#include <cstdio>
#include <fstream>
#include <string>

#include "checkpoint_scene.hpp"
#include "sheetflow/io/checkpoint.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: checkpoint_seeds FOLDER\n");
    return 2;
  }
  const std::string folder = argv[1];
  for (const bool with_fluid : {true, false}) {
    auto sim = sheetflow::fuzz::checkpoint_scene(with_fluid);
    sim->run_steps(200);  // contacts and springs in the pair list, a moving fluid
    const std::string bytes = sheetflow::checkpoint_bytes(*sim, "protocol state");
    const char scene = with_fluid ? 0 : 2;
    const std::string name = with_fluid ? "wet" : "dry";
    std::ofstream(folder + "/valid_" + name + ".bin", std::ios::binary) << scene << bytes;
    std::ofstream(folder + "/valid_" + name + "_payload.bin", std::ios::binary)
        << static_cast<char>(scene + 1) << sheetflow::fuzz::checkpoint_payload(bytes);
  }
  return 0;
}
