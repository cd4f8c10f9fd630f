// Energies and contact statistics at every output time.
#include "sheetflow/io/time_series_writer.hpp"

#include <algorithm>
#include <cstdio>

#include "sheetflow/engine/simulation.hpp"

namespace sheetflow {

TimeSeriesWriter::TimeSeriesWriter(std::string path) : file_(std::move(path), header()) {}

TimeSeriesWriter::TimeSeriesWriter(std::string path, std::uint64_t saved_size)
    : file_(std::move(path), GrowingFile::Resume{saved_size}) {}

const char* TimeSeriesWriter::header() {
  return "time_s,step,kinetic_translational_J,kinetic_rotational_J,potential_J,total_energy_J,contacts,"
         "wall_contacts,contacts_per_mobile_body,max_overlap_over_d,max_speed_m_per_s,neighbour_rebuilds,hidden_cap_drops";
}

void TimeSeriesWriter::observe(const Simulation& sim) {
  const World& w = sim.world();
  if (w.step == last_step_) return;
  last_step_ = w.step;
  const Energies e = sim.energies();
  const ContactStats& c = sim.contact_stats();
  std::size_t mobile = 0;
  double vmax = 0.0;
  for (std::size_t i = 0; i < w.bodies.size(); ++i) {
    if (w.bodies.frozen(i)) continue;
    ++mobile;
    vmax = std::max(vmax, norm(w.bodies.velocity[i]));
  }
  char line[512];
  std::snprintf(line, sizeof line, "%.9g,%llu,%.9g,%.9g,%.9g,%.9g,%llu,%llu,%.6g,%.6g,%.6g,%llu,%llu\n", w.time,
                static_cast<unsigned long long>(w.step), e.translational, e.rotational, e.potential, e.total(),
                static_cast<unsigned long long>(c.contacts), static_cast<unsigned long long>(c.wall_contacts),
                mobile ? static_cast<double>(c.mobile_ends) / static_cast<double>(mobile) : 0.0,
                c.max_overlap_ratio, vmax, static_cast<unsigned long long>(sim.neighbours().rebuild_count()),
                static_cast<unsigned long long>(c.hidden_dropped));
  file_.append(line);
  file_.flush();
}

void TimeSeriesWriter::finish(const Simulation& sim) {
  observe(sim);
  file_.finish();
}

}  // namespace sheetflow
