// Fuzzes the sizes file reader (read_sizes_csv): any bytes give positive finite diameters or a
// std::runtime_error naming the file and line.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

#include "fuzz_input.hpp"
#include "sheetflow/io/sizes_csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const sheetflow::fuzz::ScratchFile file("sizes.csv");
  std::vector<double> d;
  try {
    d = sheetflow::read_sizes_csv(file.write(sheetflow::fuzz::text_of(data, size)));
  } catch (const std::runtime_error&) {
    return 0;
  }
  if (d.empty()) sheetflow::fuzz::broken("read_sizes_csv returned no diameters");
  for (const double v : d)
    if (!(std::isfinite(v) && v > 0.0))
      sheetflow::fuzz::broken("read_sizes_csv returned a diameter that is not positive");
  return 0;
}
