// Shows how the grain-free turbulent column converges under King's (1991) wave (SPEC §4): U = 1.18 m/s,
// T = 4.64 s, mixing length on, 40 mm column, stress-free top, from rest. Over a smooth wall the wall stress
// converges only once the slabs resolve the viscous sublayer (ν/u* ≈ 0.013 mm here), at several times its
// value with the paper's 1 mm slabs; the test prints the table and checks the top slab moves with U∞.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <numbers>
#include <vector>

#include "sheetflow/fluid/fluid_column.hpp"
#include "sheetflow/fluid/free_stream.hpp"

namespace sheetflow {
namespace {

constexpr double pi = std::numbers::pi;
constexpr double U = 1.18, T = 4.64, column_height_m = 0.04;
const double omega = 2.0 * pi / T;
constexpr int periods = 8, steps_per_period = 5000;  // T/5000: 4× more steps change τ by 5e-5 relative
const std::vector<double> profile_heights_m = {1e-3, 2e-3, 5e-3, 10e-3, 20e-3, 35e-3};

// First harmonic of a signal sampled over one period: x ≈ A sin(ωt + φ), φ the lead over U∞ = U sin ωt.
struct Harmonic {
  double cos_part = 0.0, sin_part = 0.0;
  void add(double x, double t, double dt) {
    cos_part += x * std::cos(omega * t) * dt * 2.0 / T;
    sin_part += x * std::sin(omega * t) * dt * 2.0 / T;
  }
  double amplitude() const { return std::hypot(cos_part, sin_part); }
  double lead_deg() const { return std::atan2(cos_part, sin_part) * 180.0 / pi; }
};

struct KingRun {
  double dz_mm = 0.0;
  Harmonic wall_stress, previous_wall_stress, top;  // the last and the last-but-one period
  double top_previous_amplitude = 0.0;
  std::vector<double> velocity_amplitude;  // at profile_heights_m, last period
  double seconds = 0.0;
};

KingRun run_king(double dz_m) {
  const auto start = std::chrono::steady_clock::now();
  FluidColumnSettings s;
  s.slabs = static_cast<std::size_t>(std::lround(column_height_m / dz_m));
  s.slab_thickness_m = dz_m;
  FluidColumn f(s);
  const FreeStream forcing = FreeStream::sine(U, T);
  const double dt = T / steps_per_period;
  KingRun r;
  r.dz_mm = dz_m * 1e3;
  Harmonic top_previous;
  std::vector<Harmonic> slab(f.slabs());
  for (int p = 0; p < periods; ++p) {
    Harmonic wall, top;
    for (int n = 0; n < steps_per_period; ++n) {
      const double t = (p * steps_per_period + n) * dt;
      f.advance(dt, forcing.mean_acceleration_m_per_s2(t, t + dt), {});
      wall.add(f.wall_stress_Pa(), t + dt, dt);
      top.add(f.velocity().back(), t + dt, dt);
      if (p == periods - 1) {
        for (std::size_t k = 0; k < f.slabs(); ++k) slab[k].add(f.velocity()[k], t + dt, dt);
      }
    }
    r.previous_wall_stress = r.wall_stress;
    r.wall_stress = wall;
    top_previous = r.top;
    r.top = top;
  }
  r.top_previous_amplitude = top_previous.amplitude();
  for (const double z : profile_heights_m) {
    // Linear interpolation between the two slab centres around z.
    const double x = z / dz_m - 0.5;
    const auto k = static_cast<std::size_t>(x);
    const double w = x - static_cast<double>(k);
    r.velocity_amplitude.push_back((1.0 - w) * slab[k].amplitude() + w * slab[k + 1].amplitude());
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

// The laminar Stokes layer's largest velocity overshoot, max over η of |1 − e^{−(1+i)η}| (≈ 1.067).
double stokes_overshoot() {
  double best = 0.0;
  for (int i = 0; i < 100000; ++i) {
    const double eta = 1e-4 * i;
    best = std::max(best, std::hypot(1.0 - std::exp(-eta) * std::cos(eta), std::exp(-eta) * std::sin(eta)));
  }
  return best;
}

void print_table(const std::vector<KingRun>& runs) {
  std::printf("King (1991) forcing, grain-free, mixing length, 40 mm column, stress-free top; period %d of %d\n",
              periods, periods);
  std::printf(
      "  dz (mm)  wall stress (Pa)  lead (deg)  change from period %d  top slab amplitude/U  lead (deg)"
      "  run (s)\n",
      periods - 1);
  for (const KingRun& r : runs) {
    std::printf("  %6.3f   %12.4f      %7.3f      %12.1e         %12.4f       %6.3f    %5.2f\n", r.dz_mm,
                r.wall_stress.amplitude(), r.wall_stress.lead_deg(),
                r.wall_stress.amplitude() / r.previous_wall_stress.amplitude() - 1.0, r.top.amplitude() / U,
                r.top.lead_deg(), r.seconds);
  }
  std::printf("  velocity amplitude / U at z (mm) =");
  for (const double z : profile_heights_m) std::printf(" %6.0f", z * 1e3);
  std::printf("\n");
  for (const KingRun& r : runs) {
    std::printf("  dz = %5.3f mm                    ", r.dz_mm);
    for (const double a : r.velocity_amplitude) std::printf(" %6.4f", a / U);
    std::printf("\n");
  }
}

// The runs, finest last, computed once for all the tests below.
const std::vector<KingRun>& king_runs() {
  static const std::vector<KingRun> runs = [] {
    std::vector<KingRun> r;
    for (const double dz_mm : {1.0, 0.5, 0.25, 0.1, 0.05, 0.025}) r.push_back(run_king(dz_mm * 1e-3));
    print_table(r);
    return r;
  }();
  return runs;
}

// Height of the first slab centre in wall units, z⁺ = (Δz/2) u*/ν, with u* from the finest run's wall stress.
double first_centre_wall_units(const KingRun& r) {
  const double u_star = std::sqrt(king_runs().back().wall_stress.amplitude() / 1000.0);
  return 0.5 * r.dz_mm * 1e-3 * u_star / 1.0e-6;
}

constexpr double periodic_tolerance = 1e-3;  // relative change from one period to the next

TEST(KingBoundaryLayer, ReachesAPeriodicStateWithinEightPeriodsFromRest) {
  for (const KingRun& r : king_runs()) {
    EXPECT_NEAR(r.wall_stress.amplitude() / r.previous_wall_stress.amplitude(), 1.0, periodic_tolerance)
        << r.dz_mm << " mm";
    EXPECT_NEAR(r.top.amplitude() / r.top_previous_amplitude, 1.0, periodic_tolerance) << r.dz_mm << " mm";
  }
}

TEST(KingBoundaryLayer, MillimetreSlabsUnderestimateTheSmoothWallStressSeveralFold) {
  const auto& runs = king_runs();
  EXPECT_LT(runs.front().wall_stress.amplitude(), 0.5 * runs.back().wall_stress.amplitude());
}

TEST(KingBoundaryLayer, ConvergesOnceTheFirstSlabCentreIsInsideTheBufferLayer) {
  // With the first centre at z⁺ ≤ 10 each refinement changes the result less than the one before (or by less
  // than the period-to-period tolerance times the value). Coarser slabs put the first centre in the log layer, where
  // the viscous wall flux ν u_1/(Δz/2) misses the sublayer and each halving raises τ_wall by a similar amount.
  const auto& runs = king_runs();
  auto expect_shrinking_differences = [&](auto quantity, const char* name) {
    const double scale = std::abs(quantity(runs.back()));
    for (std::size_t i = 2; i < runs.size(); ++i) {
      if (first_centre_wall_units(runs[i - 2]) > 10.0) continue;
      const double before = std::abs(quantity(runs[i - 1]) - quantity(runs[i - 2]));
      const double now = std::abs(quantity(runs[i]) - quantity(runs[i - 1]));
      EXPECT_TRUE(now < before || now < periodic_tolerance * scale)
          << name << ": refining " << runs[i - 1].dz_mm << " -> " << runs[i].dz_mm << " mm changes it by " << now
          << ", the refinement before by " << before;
    }
  };
  expect_shrinking_differences([](const KingRun& r) { return r.wall_stress.amplitude(); }, "wall stress");
  expect_shrinking_differences([](const KingRun& r) { return r.wall_stress.lead_deg(); }, "wall stress lead");
  for (std::size_t h = 0; h < profile_heights_m.size(); ++h) {
    expect_shrinking_differences([h](const KingRun& r) { return r.velocity_amplitude[h]; }, "velocity amplitude");
  }
  // The finest refinement leaves the wall stress within 2 % and its phase within 0.5°.
  const KingRun& fine = runs.back();
  const KingRun& next = runs[runs.size() - 2];
  EXPECT_NEAR(next.wall_stress.amplitude() / fine.wall_stress.amplitude(), 1.0, 0.02);
  EXPECT_NEAR(next.wall_stress.lead_deg(), fine.wall_stress.lead_deg(), 0.5);
}

TEST(KingBoundaryLayer, TopSlabMovesWithTheFreeStream) {
  // No more overshoot than the laminar Stokes layer's largest, and within 5° of U∞'s phase.
  const double overshoot = stokes_overshoot();
  for (const KingRun& r : king_runs()) {
    EXPECT_LT(std::abs(r.top.amplitude() / U - 1.0), overshoot - 1.0) << r.dz_mm << " mm";
    EXPECT_LT(std::abs(r.top.lead_deg()), 5.0) << r.dz_mm << " mm";
  }
}

}  // namespace
}  // namespace sheetflow
