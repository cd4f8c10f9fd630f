// Fluid outputs of a run with a [fluid] (issue: coupled runs): per-slab profiles and the free-stream series.
#pragma once

#include <cstdint>
#include <string>

#include "sheetflow/engine/observer.hpp"
#include "sheetflow/io/growing_file.hpp"

namespace sheetflow {

// fluid_profiles.csv: one row per slab and output time (velocity, concentration, and on the slab's top
// face: mixing length, eddy viscosity, shear stress). fluid_series.csv: one row per output time (U∞, the
// top slab's velocity, wall stress, pressure gradient, fluid momentum, fluid force on fixed bodies).
class FluidWriter : public Observer {
 public:
  FluidWriter(const std::string& profiles_path, const std::string& series_path);
  // Continues the files of an interrupted run, cut back to the sizes saved with its checkpoint.
  struct Sizes {
    std::uint64_t profiles = 0, series = 0;
  };
  FluidWriter(const std::string& profiles_path, const std::string& series_path, const Sizes& saved);
  Sizes sizes() { return {profiles_.size(), series_.size()}; }
  void observe(const Simulation& sim) override;
  void finish(const Simulation& sim) override;
  static const char* profiles_header();
  static const char* series_header();

 private:
  GrowingFile profiles_, series_;
  std::uint64_t last_step_ = ~std::uint64_t{0};
};

}  // namespace sheetflow
