// The grain-fluid coupling (SPEC §5, paper eq. 2.9) against closed forms and an independent integration:
// terminal and hindered settling, added mass, and Newton's third law as conservation of momentum.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <optional>
#include <random>
#include <vector>

#include "../testing/scene.hpp"
#include "sheetflow/coupling/drag_law.hpp"
#include "sheetflow/coupling/fluid_particle_forces.hpp"
#include "sheetflow/coupling/slab_concentration.hpp"
#include "sheetflow/dynamics/gravity.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/scene/scene_builder.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {
namespace {

constexpr double kRho = 1000.0, kNu = 1.0e-6, kQuartz = 2650.0, kG = 9.81;

LinearSpringDashpotParams quartz_contacts() {
  LinearSpringDashpotParams p;
  p.normal_stiffness = 8000.0;
  p.tangential_stiffness = 8000.0 * 2.0 / 7.0;
  p.restitution = 0.8;
  p.friction = 0.5;
  return p;
}

FluidColumnSettings water_column(std::size_t slabs, double dz, bool mixing_length) {
  FluidColumnSettings s;
  s.slabs = slabs;
  s.slab_thickness_m = dz;
  s.mixing_length = mixing_length;
  return s;
}

Simulation coupled(World w, double dt, const FluidColumnSettings& column, FreeStream stream,
                   const CouplingSettings& settings = {}) {
  EngineOptions o;
  o.dt = dt;
  o.skin = 1e-4;
  return Simulation(std::move(w), ContactLaw{LinearSpringDashpot(quartz_contacts())}, o,
                    FluidCoupling(FluidColumn(column), std::move(stream), settings));
}

// Settling speed w solving (ρ_s − ρ) V g = ½ ρ C_D*(Re, c) A w² (eqs. 2.9-2.11), by bisection on the speed:
// independent of the engine's drag_factor.
double settling_speed(double d, double rho_s, double c) {
  const double v = std::numbers::pi * d * d * d / 6.0, a = std::numbers::pi * d * d / 4.0;
  const double weight = (rho_s - kRho) * v * kG;
  const auto drag = [&](double w) {
    const double re = w * d / kNu;
    const double cstar = std::pow(1.0 - c - c * c / 3.0, -2.5);
    return 0.5 * kRho * cstar * (24.0 / re + 4.0 / std::sqrt(re) + 0.4) * a * w * w;
  };
  double lo = 1e-9, hi = 10.0;
  for (int k = 0; k < 200; ++k) {
    const double mid = 0.5 * (lo + hi);
    (drag(mid) < weight ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// One grain released from rest high in still water; returns its vertical speed after `t_s`.
double fall_speed_after(const CompositeShape& shape, double t_s, double* slab_concentration = nullptr) {
  World w = testing::empty_world({0, 0, 0}, {0.01, 0.01, 0.5}, {0, 0, -kG});
  BodyInit init;
  init.position = {0.005, 0.005, 0.45};
  add_body(w, shape, kQuartz, init);
  // 0.4 m of 1 mm slabs; the grain starts above them and falls through: the top slab serves it until then.
  Simulation sim = coupled(std::move(w), 1e-5, water_column(400, 1e-3, false), FreeStream::steady(0.0));
  sim.run_steps(static_cast<std::uint64_t>(std::llround(t_s / 1e-5)));
  if (slab_concentration) *slab_concentration = shape.volume() / (0.01 * 0.01 * 1e-3);
  return -sim.world().bodies.velocity[0].z;
}

TEST(Settling, ASphereInStillWaterReachesTheTerminalVelocityOfTheDragLaw) {
  const double d = 1.1e-3;
  double c = 0.0;
  const double w = fall_speed_after(CompositeShape::sphere(0.5 * d), 0.5, &c);
  const double expected = settling_speed(d, kQuartz, c);
  std::cout << "sphere d = 1.1 mm: settles at " << w << " m/s, drag law " << expected << " m/s\n";
  EXPECT_NEAR(w / expected, 1.0, 0.01) << "measured " << w << " m/s, drag law " << expected << " m/s";
  EXPECT_GT(expected, 0.1);  // ~0.15 m/s for a 1.1 mm quartz sphere: the test is not of a vanishing speed
}

TEST(Settling, TheBeachSandGrainSettlesAsItsVolumeEquivalentSphere) {
  const CompositeShape grain = testing::beach_sand(0.6e-3);
  const double d = grain.equivalent_diameter();
  double c = 0.0;
  const double w = fall_speed_after(grain, 0.5, &c);
  std::cout << "beach-sand grain d_n = " << d << " m: settles at " << w << " m/s, drag law "
            << settling_speed(d, kQuartz, c) << " m/s\n";
  EXPECT_NEAR(w / settling_speed(d, kQuartz, c), 1.0, 0.01) << "measured " << w << " m/s";
}

TEST(Settling, AUniformSuspensionSettlesAtTheHinderedVelocityOfTheConcentrationCorrection) {
  // Layers of spheres, one per 1.32 mm slab, spaced so that c = 0.3 in every slab the suspension fills; all
  // fall together, so each slab keeps one layer (CM rule) while they settle.
  const double d = 1.1e-3, c = 0.3;
  const double v = std::numbers::pi * d * d * d / 6.0;
  const double s = std::cbrt(v / c);  // lattice spacing = slab thickness
  const int n = 4, layers = 12;
  World w = testing::empty_world({0, 0, 0}, {n * s, n * s, 200 * s}, {0, 0, -kG});
  for (int k = 0; k < layers; ++k)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        BodyInit init;
        init.position = {(i + 0.5) * s, (j + 0.5) * s, (150.5 + k) * s};
        add_body(w, CompositeShape::sphere(0.5 * d), kQuartz, init);
      }
  Simulation sim = coupled(std::move(w), 1e-5, water_column(200, s, false), FreeStream::steady(0.0));
  sim.run_steps(20000);  // 0.2 s: many relaxation times of the hindered grains
  const auto& b = sim.world().bodies;
  // The middle layers (full slabs above and below) settle at the hindered speed.
  double sum = 0.0;
  int count = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    const int layer = static_cast<int>(i) / (n * n);
    if (layer < 2 || layer >= layers - 2) continue;
    sum += -b.velocity[i].z;
    ++count;
  }
  const double measured = sum / count;
  const double clear = settling_speed(d, kQuartz, 0.0), hindered = settling_speed(d, kQuartz, c);
  std::cout << "suspension c = 0.3: settles at " << measured << " m/s, hindered " << hindered << " m/s, clear water "
            << clear << " m/s\n";
  EXPECT_NEAR(measured / hindered, 1.0, 0.01) << "measured " << measured << " m/s, hindered " << hindered
                                              << " m/s, clear water " << clear << " m/s";
  EXPECT_LT(hindered, 0.8 * clear);  // the correction matters at this concentration
}

// u_s(t) of one grain in a uniformly accelerating fluid u = G t (no gravity), by RK4 on
// (ρ_s + c_m ρ) V du_s/dt = (1 + c_m) ρ V G + β(|u − u_s|)(u − u_s): independent of the engine.
double accelerated_grain_speed(double d, double rho_s, double c, double g_fs, double t_end) {
  const double v = std::numbers::pi * d * d * d / 6.0, m = (rho_s + 0.5 * kRho) * v;
  const auto f = [&](double t, double us) {
    const double slip = g_fs * t - us;
    return ((1.5) * kRho * v * g_fs + drag_factor(std::abs(slip), d, c, kRho, kNu) * slip) / m;
  };
  const int n = 20000;
  const double h = t_end / n;
  double us = 0.0, t = 0.0;
  for (int k = 0; k < n; ++k, t += h) {
    const double k1 = f(t, us), k2 = f(t + h / 2, us + h * k1 / 2), k3 = f(t + h / 2, us + h * k2 / 2),
                 k4 = f(t + h, us + h * k3);
    us += h * (k1 + 2 * k2 + 2 * k3 + k4) / 6.0;
  }
  return us;
}

// A grain in the middle of a grain-free column driven by a steady pressure gradient G from rest.
Simulation pushed_grain(double rho_s, double g_fs) {
  World w = testing::empty_world({0, 0, 0}, {0.02, 0.02, 0.1}, {0, 0, 0});
  BodyInit init;
  init.position = {0.01, 0.01, 0.0505};
  add_body(w, CompositeShape::sphere(0.55e-3), rho_s, init);
  return coupled(std::move(w), 1e-5, water_column(100, 1e-3, false), FreeStream::steady(g_fs));
}

TEST(AddedMass, ANeutrallyBuoyantGrainMovesExactlyWithTheAcceleratingFluid) {
  // ρ_s = ρ: (ρ + c_m ρ) V a = (1 + c_m) ρ V G, so a = G and the grain never slips, whatever the drag.
  Simulation sim = pushed_grain(kRho, 0.5);
  sim.run_steps(10000);
  const double t = sim.world().time;
  EXPECT_NEAR(sim.world().bodies.velocity[0].x / (0.5 * t), 1.0, 1e-3);
}

TEST(AddedMass, AQuartzGrainLagsTheFluidAsTheEffectiveMassPredicts) {
  const double g_fs = 0.5;
  Simulation sim = pushed_grain(kQuartz, g_fs);
  // Early on the slip is small and drag negligible: u_s = (1 + c_m) ρ G t / (ρ_s + c_m ρ).
  sim.run_steps(200);
  const double t = sim.world().time;
  const double early = 1.5 * kRho * g_fs * t / (kQuartz + 0.5 * kRho);
  const double early_measured = sim.world().bodies.velocity[0].x;
  std::cout << "early: " << early_measured << " m/s against " << early << " m/s\n";
  EXPECT_NEAR(sim.world().bodies.velocity[0].x / early, 1.0, 0.01);
  // Without added mass the grain would follow ρ G t / ρ_s instead: 0.377 G t against 0.476 G t.
  EXPECT_GT(sim.world().bodies.velocity[0].x, 1.2 * kRho * g_fs * t / kQuartz);
  // Later drag matters: compare with an independent integration of the grain's equation of motion.
  sim.run_steps(19800);
  const double d = 1.1e-3, c = std::numbers::pi * d * d * d / 6.0 / (0.02 * 0.02 * 1e-3);
  const double expected = accelerated_grain_speed(d, kQuartz, c, g_fs, sim.world().time);
  std::cout << "quartz grain pushed by G = 0.5 m/s^2: u_s(" << sim.world().time << " s) = "
            << sim.world().bodies.velocity[0].x << " m/s, independent integration " << expected << " m/s; at "
            << t << " s: " << early << " m/s expected from the effective mass\n";
  EXPECT_NEAR(sim.world().bodies.velocity[0].x / expected, 1.0, 2e-3) << expected;
}

// Grains settling through an oscillating turbulent boundary layer, crossing slabs, no contacts: the fluid's and
// the grains' momentum gains and the impulse of the pressure gradient and the wall over 20 000 steps. The
// column is 60 mm tall so that no grain rises above it (grains above it exchange nothing with it).
void expect_momentum_closes(const CouplingSettings& settings) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u01;
  World w = testing::empty_world({0, 0, 0}, {0.01, 0.01, 0.07}, {0, 0, -kG});
  for (int i = 0; i < 30; ++i) {
    BodyInit init;
    init.position = {0.01 * u01(rng), 0.01 * u01(rng), 0.004 + 0.03 * (i + 0.5) / 30.0};
    init.velocity = {0.3 * (u01(rng) - 0.5), 0.0, 0.0};
    init.orientation = testing::random_orientation(rng);
    add_body(w, testing::beach_sand(0.6e-3), kQuartz, init);
  }
  const double dt = 2e-5;
  Simulation sim = coupled(std::move(w), dt, water_column(60, 1e-3, true), FreeStream::sine(1.18, 0.5), settings);
  const double area = 1e-4, dz = 1e-3;
  // Velocity Verlet: the grains' momentum at the half step after the forces of step n (v^n + ½ a^n dt) has
  // taken the kick of exactly the forces whose reaction the fluid took at step n.
  const auto half_step_momentum = [&]() {
    const Bodies& b = sim.world().bodies;
    double p = 0.0;
    for (std::size_t i = 0; i < b.size(); ++i)
      p += b.mass[i] * (b.velocity[i].x + 0.5 * dt * b.force[i].x * b.inv_mass[i]);
    return p;
  };
  std::vector<double> u_before(60);
  double particle_start = half_step_momentum(), fluid_gain = 0.0, impulse = 0.0, volume = 0.0;
  for (std::size_t i = 0; i < sim.world().bodies.size(); ++i) volume += sim.world().bodies.volume[i];
  for (int step = 0; step < 20000; ++step) {
    const auto u = sim.fluid()->column().velocity();
    std::copy(u.begin(), u.end(), u_before.begin());
    sim.step();
    const FluidColumn& col = sim.fluid()->column();
    double fluid_volume = 0.0;
    for (std::size_t k = 0; k < 60; ++k) {
      const double eps = 1.0 - col.concentration()[k];
      fluid_gain += kRho * eps * dz * area * (col.velocity()[k] - u_before[k]);
      fluid_volume += eps * dz * area;
    }
    const double g_fs = FreeStream::sine(1.18, 0.5).mean_acceleration_m_per_s2(sim.world().time - dt, sim.world().time);
    impulse += dt * (kRho * g_fs * (fluid_volume + volume) - col.wall_stress_Pa() * area);
  }
  const double particle_gain = half_step_momentum() - particle_start;
  const double total = fluid_gain + particle_gain;
  std::cout << "fluid gained " << fluid_gain << ", grains " << particle_gain << ", impulse " << impulse
            << " kg m/s; mismatch " << total - impulse << "\n";
  ASSERT_GT(std::abs(particle_gain), 1e-8);  // the grains did exchange momentum
  EXPECT_NEAR(total, impulse, 1e-12 * (std::abs(fluid_gain) + std::abs(particle_gain) + std::abs(impulse)))
      << "fluid " << fluid_gain << ", grains " << particle_gain << ", impulse " << impulse;
}

TEST(Momentum, FluidAndGrainsTogetherGainExactlyTheImpulseOfThePressureGradientAndTheWall) {
  expect_momentum_closes({});
}

TEST(Momentum, WithTheVelocityInterpolatedAtEachGrainTheExchangeStillConservesMomentumExactly) {
  CouplingSettings s;
  s.velocity_at_grain = FluidVelocityAtGrain::interpolated;
  expect_momentum_closes(s);
}

// Eight beach-sand grains, some fixed, in a column with a sheared flow, for one exchange of each rule.
struct ExchangeCase {
  World world;
  FluidCoupling coupling;
};
ExchangeCase sheared_exchange(const std::vector<double>& heights_m, FluidVelocityAtGrain rule) {
  World w = testing::empty_world({0, 0, 0}, {0.01, 0.01, 0.03}, {0, 0, -kG});
  std::mt19937_64 rng(3);
  for (std::size_t i = 0; i < heights_m.size(); ++i) {
    BodyInit init;
    init.position = {0.001 + 0.001 * static_cast<double>(i), 0.005, heights_m[i]};
    init.velocity = {0.05 * static_cast<double>(i % 3), 0.01, -0.02};
    init.orientation = testing::random_orientation(rng);
    init.frozen = i % 4 == 3;
    add_body(w, testing::beach_sand(0.6e-3), kQuartz, init);
  }
  CouplingSettings s;
  s.velocity_at_grain = rule;
  FluidColumn column(water_column(20, 1e-3, true));
  auto u = column.velocity();
  for (std::size_t k = 0; k < u.size(); ++k) u[k] = 0.04 * static_cast<double>(k * k);
  FluidCoupling f(std::move(column), FreeStream::sine(1.0, 0.5), s);
  f.attach(w);
  return {std::move(w), std::move(f)};
}

TEST(InterpolatedVelocity, GrainsAtSlabCentresFeelAndMoveTheFluidExactlyAsUnderTheCentreOfMassRule) {
  std::vector<double> z;
  for (int k = 0; k < 8; ++k) z.push_back((static_cast<double>(2 * k + 1) + 0.5) * 1e-3);  // centres of slabs 1, 3, …
  ExchangeCase cm = sheared_exchange(z, FluidVelocityAtGrain::cm_slab);
  ExchangeCase in = sheared_exchange(z, FluidVelocityAtGrain::interpolated);
  for (int step = 0; step < 3; ++step) {  // the same positions: only the fluid and the forces evolve
    for (ExchangeCase* c : {&cm, &in}) {
      start_forces_with_gravity(c->world);
      c->coupling.exchange(c->world, 0.1 + 1e-4 * step, 1e-4);
    }
    for (std::size_t i = 0; i < z.size(); ++i) {
      EXPECT_EQ(in.world.bodies.force[i].x, cm.world.bodies.force[i].x) << "grain " << i;
      EXPECT_EQ(in.world.bodies.force[i].z, cm.world.bodies.force[i].z) << "grain " << i;
    }
    for (std::size_t k = 0; k < 20; ++k)
      EXPECT_EQ(in.coupling.column().velocity()[k], cm.coupling.column().velocity()[k]) << "slab " << k;
    EXPECT_EQ(in.coupling.force_on_fixed_bodies_N(), cm.coupling.force_on_fixed_bodies_N());
  }
}

TEST(InterpolatedVelocity, AGrainBetweenTwoSlabCentresIsDraggedByTheLinearMixOfTheirVelocities) {
  // One free grain a quarter of a slab above the centre of slab 4 (then below it), and an exchange that does
  // not step the fluid (dt = 0): its x force is the pressure gradient's ρ V G plus the drag β(|w|) w with
  // w = ¾ u_4 + ¼ u_5 − v_x (then ¼ u_3 + ¾ u_4 − v_x), c* of its CM slab (4), the drag law of eqs. 2.10–2.11
  // written out here.
  struct Where {
    double z_m;
    std::size_t lower;
    double upper_weight;
  };
  for (const Where at : {Where{4.75e-3, 4, 0.25}, Where{4.25e-3, 3, 0.75}}) {
    ExchangeCase c = sheared_exchange({at.z_m}, FluidVelocityAtGrain::interpolated);
    start_forces_with_gravity(c.world);
    c.coupling.exchange(c.world, 0.0, 0.0);  // G = dU/dt at t = 0 of the sine: 2π/T · 1 m/s
    const Bodies& b = c.world.bodies;
    const auto u = c.coupling.column().velocity();
    const double u_g = (1.0 - at.upper_weight) * u[at.lower] + at.upper_weight * u[at.lower + 1];
    const Vec3 slip = Vec3{u_g, 0.0, 0.0} - b.velocity[0];
    const double d = std::cbrt(6.0 * b.volume[0] / std::numbers::pi), area = std::numbers::pi * d * d / 4.0;
    const double conc = b.volume[0] / (0.01 * 0.01 * 1e-3);
    const double cstar = std::pow(1.0 - conc - conc * conc / 3.0, -2.5), w = norm(slip);
    const double beta = 0.5 * kRho * area * cstar * (24.0 * kNu / d + 4.0 * std::sqrt(kNu * w / d) + 0.4 * w);
    const double pressure = kRho * b.volume[0] * 2.0 * std::numbers::pi / 0.5;
    EXPECT_NEAR(b.force[0].x, beta * slip.x + pressure, 1e-12 * std::abs(beta * slip.x)) << "z = " << at.z_m;
    EXPECT_NEAR(b.force[0].y, beta * slip.y, 1e-12 * std::abs(beta * slip.y)) << "z = " << at.z_m;
    ASSERT_GT(std::abs(u[at.lower + 1] - u[at.lower]), 0.2) << "the two slabs flow differently";
    // The CM rule would have used u_4 alone: a different force.
    EXPECT_GT(std::abs(b.force[0].x - (beta * (u[4] - b.velocity[0].x) + pressure)), 1e-3 * std::abs(b.force[0].x));
  }
}

TEST(Coupling, AGrainAboveTheColumnAndEmptySlabsStayFinite) {
  World w = testing::empty_world({0, 0, 0}, {0.01, 0.01, 0.1}, {0, 0, -kG});
  BodyInit init;
  init.position = {0.005, 0.005, 0.09};  // above the 40 mm column
  init.velocity = {1.0, 0.0, 0.0};
  add_body(w, CompositeShape::sphere(0.55e-3), kQuartz, init);
  Simulation sim = coupled(std::move(w), 1e-5, water_column(40, 1e-3, true), FreeStream::sine(1.18, 4.64));
  sim.run_steps(5000);
  for (const double u : sim.fluid()->column().velocity()) EXPECT_TRUE(std::isfinite(u));
  EXPECT_TRUE(std::isfinite(sim.world().bodies.velocity[0].x));
  EXPECT_LT(std::abs(sim.world().bodies.velocity[0].x - sim.fluid()->column().velocity()[39]), 1.0);
}

TEST(Coupling, GrainsAboveTheColumnSettleAsInDiluteStillWaterAndLeaveTheColumnAlone) {
  // 27 grains on a 3 x 3 x 3 lattice at 60 mm, above a 40 mm column of still water: were they lumped into
  // the top slab, its concentration (c = 1.2, capped at 0.74) would multiply their drag by c* = 44 and hold
  // them nearly still. They fall at the dilute settling speed, and the column stays at rest and empty.
  const double d = 1.1e-3;
  World w = testing::empty_world({0, 0, 0}, {0.004, 0.004, 0.1}, {0, 0, -kG});
  for (int i = 0; i < 27; ++i) {
    BodyInit init;
    init.position = {0.0007 + 0.0013 * (i % 3), 0.0007 + 0.0013 * ((i / 3) % 3), 0.06 + 0.0013 * (i / 9)};
    add_body(w, CompositeShape::sphere(0.5 * d), kQuartz, init);
  }
  Simulation sim = coupled(std::move(w), 1e-5, water_column(40, 1e-3, false), FreeStream::steady(0.0));
  sim.run_steps(5000);  // 0.05 s: past the ~0.02 s relaxation time, still above the column
  double mean_fall = 0.0;
  for (std::size_t i = 0; i < 27; ++i) {
    ASSERT_GT(sim.world().bodies.position[i].z, 0.04) << "grain " << i << " reached the column";
    mean_fall -= sim.world().bodies.velocity[i].z / 27.0;
  }
  const double dilute = settling_speed(d, kQuartz, 0.0);
  EXPECT_GT(mean_fall, 0.8 * dilute) << "dilute settling speed " << dilute << " m/s";
  EXPECT_LE(mean_fall, 1.01 * dilute);
  for (std::size_t k = 0; k < 40; ++k) {
    EXPECT_EQ(sim.fluid()->column().concentration()[k], 0.0) << "slab " << k;
    EXPECT_EQ(sim.fluid()->column().velocity()[k], 0.0) << "slab " << k;
  }
}

TEST(Coupling, AnOverfilledSlabIsCappedBelowTheDivergenceOfTheCorrection) {
  // 20 grains with their centres in one 1 mm slab of 4 x 4 mm: c = 0.87 by the CM rule.
  World w = testing::empty_world({0, 0, 0}, {0.004, 0.004, 0.05}, {0, 0, 0});
  for (int i = 0; i < 20; ++i) {
    BodyInit init;
    init.position = {2e-4 * i, 0.001 * (i % 4), 0.0105 + 1e-5 * i};
    add_body(w, CompositeShape::sphere(0.55e-3), kQuartz, init);
  }
  Simulation sim = coupled(std::move(w), 1e-6, water_column(40, 1e-3, true), FreeStream::sine(1.18, 4.64));
  EXPECT_GT(sim.fluid()->raw_concentration()[10], 0.85);
  EXPECT_DOUBLE_EQ(sim.fluid()->column().concentration()[10], CouplingSettings{}.concentration_cap);
}

TEST(Coupling, APackedLayerUnderTheKingWaveStaysBounded) {
  // One layer of touching spheres whose centres share a 0.55 mm slab: c = 1.05 by the CM rule, capped at
  // 0.74, where an explicit added-mass exchange amplifies the slab's acceleration by c_m c/ε = 1.4 a step.
  const double d = 1.1e-3;
  World w = testing::empty_world({0, 0, 0}, {8 * d, 8 * d, 0.03}, {0, 0, 0});
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) {
      BodyInit init;
      init.position = {(i + 0.5) * d, (j + 0.5) * d, 0.0055 * 0.5 + 0.0011};
      add_body(w, CompositeShape::sphere(0.5 * d), kQuartz, init);
    }
  Simulation sim = coupled(std::move(w), 1e-5, water_column(50, 0.55e-3, true), FreeStream::sine(1.18, 4.64));
  const std::size_t slab = slab_of(sim.world().bodies.position[0].z, 0.55e-3, 50);
  ASSERT_GT(sim.fluid()->raw_concentration()[slab], 1.0);
  sim.run_steps(50000);  // 0.5 s
  for (const double u : sim.fluid()->column().velocity()) EXPECT_LT(std::abs(u), 1.5);
  for (const Vec3& v : sim.world().bodies.velocity) EXPECT_LT(norm(v), 1.5);
}

TEST(BedSlope, TheBuoyantWeightOfAGrainTurnsWithTheBedSlope) {
  const CaseSpec spec = read_case_text(
      "[domain]\nlength_x_m = 0.01\nlength_y_m = 0.01\nheight_m = 0.05\nbed_slope = 0.16\n"
      "[[grains]]\ncount = 1\nshape = \"sphere\"\ndiameter_m = 0.0011\nz_min_m = 0.02\nz_max_m = 0.03\n"
      "[fluid]\n",
      "case.toml");
  auto sim = make_simulation(spec, build_world(spec));
  const Bodies& b = sim->world().bodies;
  const double beta = std::atan(0.16);
  const Vec3 expected = Vec3{std::sin(beta), 0.0, -std::cos(beta)} * ((kQuartz - kRho) * b.volume[0] * kG);
  // At rest in still water the grain feels its buoyant weight only, along the turned gravity: +x down-slope.
  EXPECT_NEAR(b.force[0].x, expected.x, 1e-12 * norm(expected));
  EXPECT_NEAR(b.force[0].z, expected.z, 1e-12 * norm(expected));
  EXPECT_GT(b.force[0].x, 0.0);
}

TEST(DragLaw, AGrainsWorkedOutConstantsGiveTheDragLawsFactor) {
  for (const double d : {0.2e-3, 1.1e-3, 5e-3}) {
    const GrainDrag grain(d, kRho, kNu);
    for (const double w : {0.0, 1e-6, 0.003, 0.07, 1.5}) {
      for (const double c : {0.0, 0.3, 0.6}) {
        const double expected = drag_factor(w, d, c, kRho, kNu);
        EXPECT_NEAR(grain.factor(w, concentration_correction(c)), expected, 1e-14 * expected) << d << " " << w;
      }
    }
  }
}

TEST(DragLaw, TheCorrectionIsOneInClearWaterAndGrowsWithConcentration) {
  EXPECT_DOUBLE_EQ(concentration_correction(0.0), 1.0);
  EXPECT_NEAR(concentration_correction(0.3), std::pow(0.67, -2.5), 1e-12);
  EXPECT_GT(concentration_correction(0.6), concentration_correction(0.5));
  // At Re = 1: C_D = 24 + 4 + 0.4.
  EXPECT_NEAR(drag_coefficient(1.0, 0.0), 28.4, 1e-12);
  // β |w| w equals ½ ρ C_D A w² at any slip speed.
  const double d = 1e-3, w = 0.07, re = w * d / kNu;
  EXPECT_NEAR(drag_factor(w, d, 0.2, kRho, kNu) * w,
              0.5 * kRho * drag_coefficient(re, 0.2) * std::numbers::pi * d * d / 4.0 * w * w, 1e-15);
}

}  // namespace
}  // namespace sheetflow
