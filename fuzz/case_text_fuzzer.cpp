// Fuzzes the case reader (read_case_text): any text gives a CaseSpec or a CaseError, and a case that reads
// writes back (write_case_toml) to a resolved case that reads again and is a fixed point.
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "sheetflow/io/case_reader.hpp"

namespace {

// Relative sizes, series and initial-state files of a fuzzed case resolve here: a few valid ones.
const std::string kHelperFolder = SHEETFLOW_SOURCE_DIR "/fuzz/case_files";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sheetflow;
  CaseSpec spec;
  try {
    spec = read_case_text(fuzz::text_of(data, size), "fuzz.toml", kHelperFolder);
  } catch (const CaseError&) {
    return 0;
  }
  // The resolved case reads back as the same case (case_reader.hpp); any error here is a bug.
  const std::string resolved = write_case_toml(spec);
  const std::string again = write_case_toml(read_case_text(resolved, "resolved.toml", kHelperFolder));
  if (again != resolved) fuzz::broken("the resolved case is not a fixed point:\n" + resolved + "\n---\n" + again);
  return 0;
}
