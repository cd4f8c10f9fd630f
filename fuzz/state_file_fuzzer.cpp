// Fuzzes the state file reader (read_state_file, final_state.csv) and what a case does with the state it
// reads (build_world's restore, then make_simulation): any bytes give a state or a std::runtime_error
// naming the file and line, and a state that reads gives a Simulation or a std::invalid_argument.
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "fuzz_input.hpp"
#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/io/state_file.hpp"
#include "sheetflow/scene/scene_builder.hpp"

namespace {

// The box of the seeds (fuzz/corpus/state_file): a case that starts from the fuzzed state.
std::string restart_case(const std::string& path) {
  return "title = \"state fuzz\"\n"
         "[domain]\nlength_x_m = 0.008\nlength_y_m = 0.008\nheight_m = 0.04\n"
         "[initial_state]\nfile = '" +
         path + "'\n";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sheetflow;
  static const fuzz::ScratchFile file("final_state.csv");
  static const std::string text = restart_case(file.path());
  file.write(fuzz::text_of(data, size));
  try {
    read_state_file(file.path());
  } catch (const std::runtime_error&) {
    return 0;
  }
  const CaseSpec spec = read_case_text(text, "state_fuzz.toml", ".");
  try {
    make_simulation(spec, build_world(spec));
  } catch (const std::invalid_argument&) {
    return 0;
  }
  return 0;
}
