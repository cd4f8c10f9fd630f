// The fluid kernel alone: one implicit step of the 40-slab King column (SPEC §4), with a packed bed in the
// lower slabs and the grains' implicit inertia and drag terms, as the coupled step calls it.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "sheetflow/fluid/fluid_column.hpp"

namespace {

void BM_FluidStep(benchmark::State& state) {
  sheetflow::FluidColumnSettings s;
  s.slabs = static_cast<std::size_t>(state.range(0));
  s.slab_thickness_m = 0.04 / static_cast<double>(s.slabs);  // the King column: 40 mm
  sheetflow::FluidColumn column(s);
  const std::size_t n = column.slabs();
  std::vector<double> source(n, 0.0), inertia(n, 0.0), drag(n, 0.0);
  for (std::size_t k = 0; k < n; ++k) {
    const double z = column.slab_centre_m(k);
    column.concentration()[k] = z < 0.008 ? 0.58 : (z < 0.011 ? 0.2 : 0.0);  // bed, sheet layer, clear
    inertia[k] = 0.5 * 1000.0 * column.concentration()[k] * column.dz();
    drag[k] = 50.0 * column.concentration()[k];
  }
  const double dt = 8.7e-7, omega = 2.0 * 3.141592653589793 / 4.64;  // s, rad/s: the King case
  double t = 0.0;
  for (auto _ : state) {
    column.advance(dt, 1.18 * omega * std::cos(omega * t), source, 0.0, inertia, drag);
    t += dt;
    benchmark::DoNotOptimize(column.velocity().data());
  }
  state.counters["slab_steps_per_s"] =
      benchmark::Counter(static_cast<double>(state.iterations() * n), benchmark::Counter::kIsRate);
}

}  // namespace

BENCHMARK(BM_FluidStep)->Name("FluidStep")->Arg(40)->Arg(80)->ArgName("slabs");
