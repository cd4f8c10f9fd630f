// Fluid profiles and free-stream series at every output time.
#include "sheetflow/io/fluid_writer.hpp"

#include <cstdio>
#include <stdexcept>

#include "sheetflow/engine/simulation.hpp"

namespace sheetflow {

FluidWriter::FluidWriter(const std::string& profiles_path, const std::string& series_path)
    : profiles_(profiles_path, profiles_header()), series_(series_path, series_header()) {}

FluidWriter::FluidWriter(const std::string& profiles_path, const std::string& series_path, const Sizes& saved)
    : profiles_(profiles_path, GrowingFile::Resume{saved.profiles}),
      series_(series_path, GrowingFile::Resume{saved.series}) {}

const char* FluidWriter::profiles_header() {
  return "time_s,slab,z_m,velocity_m_per_s,concentration,concentration_uncapped,top_face_z_m,mixing_length_m,"
         "eddy_viscosity_m2_per_s,shear_stress_Pa";
}

const char* FluidWriter::series_header() {
  return "time_s,free_stream_m_per_s,top_slab_velocity_m_per_s,wall_stress_Pa,pressure_gradient_m_per_s2,"
         "fluid_momentum_kg_per_m_s,fluid_force_on_fixed_bodies_N";
}

void FluidWriter::observe(const Simulation& sim) {
  const FluidCoupling* f = sim.fluid();
  if (!f) throw std::logic_error("FluidWriter on a run without a fluid");
  const double t = sim.world().time;
  if (sim.world().step == last_step_) return;
  last_step_ = sim.world().step;
  const FluidColumn& col = f->column();
  const auto u = col.velocity();
  const auto c = col.concentration();
  const auto& raw = f->raw_concentration();
  const auto l = col.mixing_length_m();
  const auto nut = col.eddy_viscosity_m2_per_s();
  const auto tau = col.shear_stress_Pa();
  std::string rows;
  char line[512];
  for (std::size_t k = 0; k < col.slabs(); ++k) {
    std::snprintf(line, sizeof line, "%.9g,%zu,%.9g,%.9g,%.6g,%.6g,%.9g,%.6g,%.6g,%.6g\n", t, k, col.slab_centre_m(k),
                  u[k], c[k], raw[k], col.dz() * static_cast<double>(k + 1), l[k + 1], nut[k + 1], tau[k + 1]);
    rows += line;
  }
  profiles_.append(rows);
  profiles_.flush();
  std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g\n", t, f->free_stream().velocity_m_per_s(t),
                u[col.slabs() - 1], col.wall_stress_Pa(), f->free_stream().acceleration_m_per_s2(t),
                col.momentum_per_area(), f->force_on_fixed_bodies_N());
  series_.append(line);
  series_.flush();
}

void FluidWriter::finish(const Simulation& sim) {
  observe(sim);
  profiles_.finish();
  series_.finish();
}

}  // namespace sheetflow
