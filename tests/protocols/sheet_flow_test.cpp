// The sheet-flow experiment on a reduced bed (SPEC §7): grains go with the flow, a down-slope bed carries
// more than an up-slope one, momentum closes, and no grain leaves the domain.
#include "sheetflow/protocols/sheet_flow.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/scene/scene_builder.hpp"

namespace sheetflow {
namespace {

// 150 spheres of 1.1 mm on a rough base in 8 x 8 mm, a 0.6 s wave of 1.18 m/s, one scored period.
std::string reduced_case(double bed_slope, int seed) {
  std::ostringstream c;
  c << "seed = " << seed << "\n[domain]\nlength_x_m = 0.008\nlength_y_m = 0.008\nheight_m = 0.025\nbed_slope = "
    << bed_slope << "\n[material]\nnormal_stiffness_N_per_m = 8000.0\n[fixed_layer]\nball_diameter_m = 0.0011\n"
    << "[[grains]]\ncount = 150\nshape = \"sphere\"\ndiameter_m = 0.0011\nplacement = \"random\"\n"
    << "z_min_m = 0.0015\nz_max_m = 0.015\n"
    << "[fluid]\nslabs = 25\n[fluid.free_stream]\nkind = \"sine\"\namplitude_m_per_s = 1.18\nperiod_s = 0.6\n"
    << "[sheet_flow]\nsettle_s = 0.2\nperiods = 1\ndiscarded_periods = 0\nprofile_phases = 2\n";
  return c.str();
}

struct Recorder : SheetFlowSink {
  std::vector<FluxSample> samples;
  std::vector<CycleRecord> cycles;
  std::size_t profiles = 0;
  void flux(const Simulation&, const FluxSample& f) override { samples.push_back(f); }
  void profile(const Simulation&, std::size_t, double) override { ++profiles; }
  void cycle(const CycleRecord& c) override { cycles.push_back(c); }
};

SheetFlowSettings settings_of(const CaseSpec& spec) {
  SheetFlowSettings s;
  s.period_s = spec.fluid->free_stream.period_s;
  s.velocity_scale_m_per_s = spec.fluid->free_stream.amplitude_m_per_s;
  s.settle_s = spec.sheet_flow->settle_s;
  s.periods = spec.sheet_flow->periods;
  s.discarded_periods = spec.sheet_flow->discarded_periods;
  s.profile_phases = spec.sheet_flow->profile_phases;
  s.output_interval_s = 0.01;
  return s;
}

double first_half_transport(const Recorder& r) {
  for (const auto& c : r.cycles)
    if (c.part == "first_half") return c.transport_m2;
  ADD_FAILURE() << "no first half cycle recorded";
  return NAN;
}

struct ReducedRun {
  Recorder rec;
  SheetFlowResult result;
  std::unique_ptr<Simulation> sim;
};

ReducedRun run_reduced(double bed_slope, int seed) {
  const CaseSpec spec = read_case_text(reduced_case(bed_slope, seed), "reduced.toml");
  ReducedRun r;
  r.sim = make_simulation(spec, build_world(spec));
  r.result = run_sheet_flow(*r.sim, settings_of(spec), r.rec, nullptr);
  return r;
}

TEST(SheetFlow, GrainsGoWithTheFlowInTheFirstHalfCycleAndBackInTheSecond) {
  const ReducedRun r = run_reduced(0.0, 11);
  ASSERT_EQ(r.rec.cycles.size(), 3u);  // first half, second half, period
  EXPECT_GT(first_half_transport(r.rec), 0.0);
  EXPECT_LT(r.rec.cycles[1].transport_m2, 0.0);
  EXPECT_EQ(r.rec.cycles[1].part, "second_half");
  EXPECT_NEAR(r.rec.cycles[2].transport_m2, r.rec.cycles[0].transport_m2 + r.rec.cycles[1].transport_m2,
              1e-12 * std::abs(r.rec.cycles[0].transport_m2));
  EXPECT_EQ(r.rec.profiles, 2u);
  // While U∞ > 0.5 U the transport rate is positive, while U∞ < -0.5 U negative.
  for (const auto& f : r.rec.samples) {
    if (f.free_stream_m_per_s > 0.59) {
      EXPECT_GT(f.transport_rate_m2_per_s, 0.0) << "t = " << f.time_s;
    }
    if (f.free_stream_m_per_s < -0.59) {
      EXPECT_LT(f.transport_rate_m2_per_s, 0.0) << "t = " << f.time_s;
    }
  }
  // No grain left the domain: above the floor and below the top of the box.
  for (std::size_t i = 0; i < r.sim->world().bodies.size(); ++i) {
    EXPECT_GE(r.sim->world().bodies.position[i].z, 0.0) << "body " << i;
    EXPECT_LT(r.sim->world().bodies.position[i].z, 0.025) << "body " << i;
  }
  std::cout << "flat bed: first half Q = " << r.rec.cycles[0].transport_m2 << " m^2, second half "
            << r.rec.cycles[1].transport_m2 << " m^2\n";
}

TEST(SheetFlow, ADownSlopeBedCarriesMoreInTheFirstHalfCycleThanAnUpSlopeOne) {
  const ReducedRun down = run_reduced(0.16, 12), up = run_reduced(-0.16, 12);
  std::cout << "first half Q: tan(beta) = +0.16: " << first_half_transport(down.rec)
            << " m^2, -0.16: " << first_half_transport(up.rec) << " m^2\n";
  EXPECT_GT(first_half_transport(down.rec), first_half_transport(up.rec));
}

TEST(SheetFlow, MomentumOfFluidAndGrainsClosesWithEveryExternalImpulseOfASlopedBed) {
  // The reduced bed on a 0.16 slope, forced from rest: contacts with the fixed layer and the floor, the
  // down-slope buoyant weight, the pressure gradient, the wall stress and the fluid's drag on the fixed
  // balls are the only x impulses.
  const CaseSpec spec = read_case_text(reduced_case(0.16, 13), "reduced.toml");
  auto sim = make_simulation(spec, build_world(spec));
  sim->run_steps(20000);  // let the grains land first: contacts with the base are then in the balance
  const double dt = sim->options().dt, area = 0.008 * 0.008, rho = 1000.0;
  const FluidColumn& col = sim->fluid()->column();
  const std::size_t n = col.slabs();
  const auto grain_momentum = [&]() {  // at the half step ahead (see the coupling's momentum test)
    const Bodies& b = sim->world().bodies;
    double p = 0.0;
    for (std::size_t i = 0; i < b.size(); ++i)
      if (!b.frozen(i)) p += b.mass[i] * (b.velocity[i].x + 0.5 * dt * b.force[i].x * b.inv_mass[i]);
    return p;
  };
  double mobile_volume = 0.0, buoyant_weight_x = 0.0;
  for (std::size_t i = 0; i < sim->world().bodies.size(); ++i) {
    const Bodies& b = sim->world().bodies;
    if (b.frozen(i)) continue;
    mobile_volume += b.volume[i];
    buoyant_weight_x += (b.mass[i] - rho * b.volume[i]) * sim->world().gravity.x;
  }
  const double p0 = grain_momentum();
  double fluid_gain = 0.0, impulse = 0.0, contact_impulse = 0.0;
  std::vector<double> before(n);
  for (int k = 0; k < 20000; ++k) {
    std::copy(col.velocity().begin(), col.velocity().end(), before.begin());
    const double t0 = sim->world().time;
    sim->step();
    double fluid_volume = 0.0;
    for (std::size_t j = 0; j < n; ++j) {
      const double eps = 1.0 - col.concentration()[j];
      fluid_gain += rho * eps * col.dz() * area * (col.velocity()[j] - before[j]);
      fluid_volume += eps * col.dz() * area;
    }
    const double g_fs = sim->fluid()->free_stream().mean_acceleration_m_per_s2(t0, sim->world().time);
    contact_impulse += dt * std::abs(sim->contact_stats().force_from_fixed.x);
    impulse += dt * (rho * g_fs * (fluid_volume + mobile_volume) + buoyant_weight_x +
                     sim->contact_stats().force_from_fixed.x - col.wall_stress_Pa() * area -
                     sim->fluid()->force_on_fixed_bodies_N());
  }
  const double gain = fluid_gain + grain_momentum() - p0;
  std::cout << "sloped bed: fluid + grains gained " << gain << " kg m/s, external impulse " << impulse << "\n";
  EXPECT_NEAR(gain, impulse, 1e-9 * (std::abs(fluid_gain) + std::abs(impulse)));
  // The base's contacts took part in the balance (at some steps: grains bounce, so not at every one).
  EXPECT_GT(contact_impulse, 0.0);
}

}  // namespace
}  // namespace sheetflow
