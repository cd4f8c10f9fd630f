// Sheet-flow outputs.
#include "sheetflow/io/sheet_flow_writer.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/io/binary_stream.hpp"
#include "sheetflow/io/json_text.hpp"
#include "sheetflow/protocols/bed_measures.hpp"

namespace sheetflow {

SheetFlowWriter::SheetFlowWriter(const std::string& dir)
    : flux_(dir + "/flux.csv",
            "time_s,phase,free_stream_m_per_s,transport_rate_m2_per_s,bed_surface_m,sheet_top_m,sheet_bottom_m,"
            "sheet_thickness_m,top_slab_velocity_m_per_s"),
      cycles_(dir + "/cycles.csv", "period,part,scored,start_s,end_s,transport_m2,peak_rate_m2_per_s"),
      profiles_(dir + "/profiles.csv",
                "period,phase,time_s,free_stream_m_per_s,slab,z_m,fluid_velocity_m_per_s,concentration,"
                "concentration_uncapped,eddy_viscosity_m2_per_s,grain_velocity_m_per_s") {}

namespace {

std::uint64_t saved_size(BinaryIn& in) { return in.get<std::uint64_t>(); }

}  // namespace

SheetFlowWriter::SheetFlowWriter(const std::string& dir, const std::string& saved)
    : SheetFlowWriter(dir, BinaryIn(saved, "output sizes in the checkpoint")) {}

SheetFlowWriter::SheetFlowWriter(const std::string& dir, BinaryIn in)
    : flux_(dir + "/flux.csv", GrowingFile::Resume{saved_size(in)}),
      cycles_(dir + "/cycles.csv", GrowingFile::Resume{saved_size(in)}),
      profiles_(dir + "/profiles.csv", GrowingFile::Resume{saved_size(in)}) {}

std::string SheetFlowWriter::sizes() {
  BinaryOut o;
  o.put(flux_.size()), o.put(cycles_.size()), o.put(profiles_.size());
  return o.bytes();
}

void SheetFlowWriter::flux(const Simulation& sim, const FluxSample& f) {
  const auto u = sim.fluid()->column().velocity();
  char line[400];
  std::snprintf(line, sizeof line, "%.9g,%.9g,%.9g,%.9g,%.6g,%.6g,%.6g,%.6g,%.9g\n", f.time_s, f.phase,
                f.free_stream_m_per_s, f.transport_rate_m2_per_s, f.levels.bed_surface_m, f.levels.sheet_top_m,
                f.levels.sheet_bottom_m, f.levels.sheet_thickness_m(), u[u.size() - 1]);
  flux_.append(line);
  flux_.flush();
}

void SheetFlowWriter::profile(const Simulation& sim, std::size_t period, double phase) {
  const FluidCoupling& f = *sim.fluid();
  const FluidColumn& col = f.column();
  const auto grains = grain_velocity_per_slab(sim.world(), col.dz(), col.slabs());
  const auto nut = col.eddy_viscosity_m2_per_s();
  const double t = sim.world().time;
  std::string rows;
  char line[400];
  for (std::size_t k = 0; k < col.slabs(); ++k) {
    std::snprintf(line, sizeof line, "%zu,%.6g,%.9g,%.9g,%zu,%.6g,%.9g,%.6g,%.6g,%.6g,%.9g\n", period, phase, t,
                  f.free_stream().velocity_m_per_s(t), k, col.slab_centre_m(k), col.velocity()[k],
                  col.concentration()[k], f.raw_concentration()[k], nut[k + 1], grains[k]);
    rows += line;
  }
  profiles_.append(rows);
  profiles_.flush();
}

void SheetFlowWriter::cycle(const CycleRecord& c) {
  char line[300];
  std::snprintf(line, sizeof line, "%zu,%s,%d,%.9g,%.9g,%.9g,%.9g\n", c.period, c.part.c_str(), c.scored ? 1 : 0,
                c.start_s, c.end_s, c.transport_m2, c.peak_rate_m2_per_s);
  cycles_.append(line);
  cycles_.flush();
}

void SheetFlowWriter::finish() {
  flux_.finish();
  cycles_.finish();
  profiles_.finish();
}

namespace {

// "name": {"n": .., "mean": .., "sd": .., "peak_mean": ..} over the scored records of one part.
std::string part_stats(const std::vector<CycleRecord>& cycles, const std::string& part) {
  double sum = 0.0, sum2 = 0.0, peak = 0.0;
  std::size_t n = 0;
  for (const auto& c : cycles) {
    if (!c.scored || c.part != part) continue;
    ++n;
    sum += c.transport_m2;
    sum2 += c.transport_m2 * c.transport_m2;
    peak += c.peak_rate_m2_per_s;
  }
  const double mean = n ? sum / static_cast<double>(n) : NAN;
  const double sd = n > 1 ? std::sqrt(std::max(0.0, (sum2 - static_cast<double>(n) * mean * mean) / static_cast<double>(n - 1))) : NAN;
  std::ostringstream o;
  o << "{\"n\": " << n << ", \"mean_transport_m2\": " << json_number(mean) << ", \"sd_transport_m2\": "
    << json_number(sd) << ", \"mean_peak_rate_m2_per_s\": " << json_number(n ? peak / static_cast<double>(n) : NAN)
    << "}";
  return o.str();
}

}  // namespace

std::string sheet_flow_summary_json(const SheetFlowSummary& s, const std::vector<CycleRecord>& cycles) {
  std::ostringstream o;
  o.precision(10);
  o << "{\n"
    << "  \"title\": " << json_string(s.title) << ",\n"
    << "  \"shape\": " << json_string(s.shape) << ",\n"
    << "  \"bed_slope\": " << s.bed_slope << ",\n"
    << "  \"period_s\": " << s.period_s << ",\n"
    << "  \"amplitude_m_per_s\": " << s.amplitude_m_per_s << ",\n"
    << "  \"mobile_bodies\": " << s.mobile_bodies << ",\n"
    << "  \"fixed_bodies\": " << s.fixed_bodies << ",\n"
    << "  \"dt_s\": " << s.dt_s << ",\n"
    << "  \"steps\": " << s.steps << ",\n"
    << "  \"wall_seconds\": " << s.wall_seconds << ",\n"
    << "  \"first_half\": " << part_stats(cycles, "first_half") << ",\n"
    << "  \"second_half\": " << part_stats(cycles, "second_half") << ",\n"
    << "  \"period\": " << part_stats(cycles, "period") << "\n"
    << "}\n";
  return o.str();
}

}  // namespace sheetflow
