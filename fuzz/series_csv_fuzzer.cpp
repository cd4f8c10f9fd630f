// Fuzzes the free-stream series file (read_csv_columns for time_s, velocity_m_per_s, read through the case
// reader that checks its rows): any bytes give a case or a CaseError, and a series that reads makes a
// FreeStream whose velocity is finite and acceleration a number before, inside and after it, whenever its
// time span and velocity range are themselves finite. (Rows 1e308 apart overflow the interpolation, and
// rows 1e-300 s apart the slope: absurd data, not a reader's mistake, left to the run-time guard.)
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "fuzz_input.hpp"
#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/scene/scene_builder.hpp"

namespace {

// A fluid-only case whose forcing is the fuzzed series.
std::string series_case(const std::string& path) {
  return "title = \"series fuzz\"\n"
         "[fluid]\nslabs = 4\ntop = \"free_stream\"\n"
         "[fluid.free_stream]\nkind = \"series\"\nfile = '" +
         path + "'\n";
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace sheetflow;
  static const fuzz::ScratchFile file("series.csv");
  static const std::string text = series_case(file.path());
  file.write(fuzz::text_of(data, size));
  CaseSpec spec;
  try {
    spec = read_case_text(text, "series_fuzz.toml", ".");
  } catch (const CaseError&) {
    return 0;
  }
  // The reader accepted the series: FreeStream::series must take it.
  const FreeStreamSpec& f = spec.fluid->free_stream;
  const FreeStream stream = make_free_stream(f);
  const double t0 = f.series_time_s.front(), t1 = f.series_time_s.back();
  const auto [u_lo, u_hi] = std::minmax_element(f.series_velocity_m_per_s.begin(), f.series_velocity_m_per_s.end());
  if (!std::isfinite(t1 - t0) || !std::isfinite(*u_hi - *u_lo)) return 0;
  for (const double t : {t0 - 1.0, t0, 0.5 * t0 + 0.5 * t1, std::nextafter(t1, t0), t1, t1 + 1.0}) {
    if (!std::isfinite(stream.velocity_m_per_s(t)) || std::isnan(stream.acceleration_m_per_s2(t)))
      fuzz::broken("free stream of an accepted series is not finite at t = " + std::to_string(t));
  }
  return 0;
}
