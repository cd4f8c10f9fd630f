// Throughput of Simulation::run_steps on dense, settled, periodic beds of spheres and beach-sand composites
// on a floor wall under gravity, plus a bed-size scaling series (docs/PERFORMANCE.md).
//
// Every bed is a TOML case read by read_case_text, built by build_world and run by make_simulation. It is
// settled once (not timed) and its state is cached as a state file keyed by a hash of the resolved case and
// the settling protocol, so later runs skip the settling. The timed bed always starts from that state file,
// fresh or cached, so every run times the same trajectory.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "bed_energy.hpp"
#include "sheetflow/contact/contact_forces.hpp"
#include "sheetflow/contact/neighbour_list.hpp"
#include "sheetflow/dynamics/gravity.hpp"
#include "sheetflow/dynamics/rigid_body_integrator.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/io/state_file.hpp"
#include "sheetflow/scene/scene_builder.hpp"

namespace {

using namespace sheetflow;

// One bed: spheres (d = 1.1 mm) or beach-sand composites (r2/r1 = 0.5, gamma2 = 0.625 pi, d_n = 1.1 mm),
// generated on a jittered lattice in the periodic box and dropped onto the floor wall z = 0.
struct Bed {
  std::string name;
  bool composite = false;
  int count = 0;
  double length_x_m = 0.0, length_y_m = 0.0, height_m = 0.0;
  double jitter = 0.1;  // lattice offsets, fraction of the site spacing
};

// The same plan-area density (1000 bodies per cm^2: about 11 grain diameters of settled spheres) in every
// sphere bed, so the scaling series changes only the footprint. The composite bed has the 1000-sphere bed's
// footprint and body count, so the two compare body for body.
const std::vector<Bed>& beds() {
  static const std::vector<Bed> b = {
      {"spheres_500", false, 500, 0.010, 0.005, 0.030},           {"spheres_1000", false, 1000, 0.010, 0.010, 0.030},
      {"spheres_2000", false, 2000, 0.020, 0.010, 0.030},         {"spheres_4000", false, 4000, 0.020, 0.020, 0.030},
      {"composites_1000", true, 1000, 0.010, 0.010, 0.050, 0.02},
  };
  return b;
}

std::string case_toml(const Bed& bed) {
  std::ostringstream t;
  t.precision(17);
  t << "title = \"benchmark bed " << bed.name << "\"\n"
    << "seed = 7\n"
    << "[domain]\n"
    << "length_x_m = " << bed.length_x_m << "\nlength_y_m = " << bed.length_y_m << "\nheight_m = " << bed.height_m
    << "\ngravity_m_per_s2 = [0.0, 0.0, -9.81]\n"
    << "[material]\n"
    << "density_kg_per_m3 = 2650.0\nnormal_stiffness_N_per_m = 8000.0\nrestitution = 0.8\nfriction = 0.5\n"
    << "[contact]\nhidden_cap_filter = true\n"
    << "[[walls]]\npoint_m = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]\n"
    << "[[grains]]\n"
    << "count = " << bed.count << "\n";
  if (bed.composite)
    t << "shape = \"composite\"\nr2_over_r1 = 0.5\ngamma2 = \"0.625pi\"\n";
  else
    t << "shape = \"sphere\"\n";
  t << "diameter_m = 0.0011\nsize_distribution = \"single\"\nplacement = \"lattice\"\njitter = " << bed.jitter << "\n"
    << "z_min_m = 0.0\norientation = \"random\"\n"
    << "[time]\nsteps_per_contact = 20\nskin_fraction = 0.2\n";
  return t.str();
}

// Settling protocol: run at least kSettleMin, then until the mean kinetic energy per body is below
// kKeTarget * m g d (rms speed ~ 1.5 mm/s), at most kSettleMax.
constexpr double kSettleMin = 0.20, kSettleMax = 0.40, kSettleChunk = 0.005, kKeTarget = 1e-4;
constexpr const char* kSettleProtocol = "settle v1: min 0.20 s, max 0.40 s, chunk 0.005 s, KE < 1e-4 m g d";

std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::filesystem::path cache_dir() {
  if (const char* env = std::getenv("SHEETFLOW_BENCH_CACHE")) return env;
  return SHEETFLOW_BENCH_CACHE_DIR;
}

using sheetflow::bench::kinetic_energy_ratio;

struct SettledBed {
  CaseSpec restart;  // the case with its grains replaced by the settled state file
  World world;       // built from the state file
  double settle_time_s = 0.0;
  double settle_ke_ratio = 0.0;
  bool from_cache = false;
};

const SettledBed& settled(const Bed& bed) {
  static std::map<std::string, std::unique_ptr<SettledBed>> memo;
  auto& slot = memo[bed.name];
  if (slot) return *slot;
  slot = std::make_unique<SettledBed>();
  SettledBed& s = *slot;

  const CaseSpec spec = read_case_text(case_toml(bed), bed.name + ".toml");
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx",
                static_cast<unsigned long long>(fnv1a(write_case_toml(spec) + kSettleProtocol)));
  std::filesystem::create_directories(cache_dir());
  const std::filesystem::path state = cache_dir() / (bed.name + "_" + hash + ".csv");
  const std::filesystem::path info = cache_dir() / (bed.name + "_" + hash + ".txt");

  if (std::filesystem::exists(state) && std::filesystem::exists(info)) {
    s.from_cache = true;
    std::FILE* f = std::fopen(info.c_str(), "r");
    if (!f || std::fscanf(f, "%lf %lf", &s.settle_time_s, &s.settle_ke_ratio) != 2) s.settle_time_s = -1.0;
    if (f) std::fclose(f);
  } else {
    std::fprintf(stderr, "[%s] settling %d bodies (not timed; cached in %s) ...\n", bed.name.c_str(), bed.count,
                 state.c_str());
    auto sim = make_simulation(spec, build_world(spec));
    double ratio = 0.0;
    while (true) {
      sim->run_steps(static_cast<std::uint64_t>(kSettleChunk / sim->options().dt + 0.5));
      ratio = kinetic_energy_ratio(*sim);
      const double t = sim->world().time;
      if ((t >= kSettleMin && ratio < kKeTarget) || t >= kSettleMax) break;
    }
    s.settle_time_s = sim->world().time;
    s.settle_ke_ratio = ratio;
    std::fprintf(stderr, "[%s] settled at t = %.3f s, KE/(m g d) per body = %.2e, %llu steps\n", bed.name.c_str(),
                 s.settle_time_s, ratio, static_cast<unsigned long long>(sim->world().step));
    write_state_file(state.string(), sim->world());
    std::FILE* f = std::fopen(info.c_str(), "w");
    if (f) {
      std::fprintf(f, "%.17g %.17g\n%s\n", s.settle_time_s, s.settle_ke_ratio, kSettleProtocol);
      std::fclose(f);
    }
  }
  s.restart = spec;
  s.restart.grains.clear();
  s.restart.fixed_balls.clear();
  s.restart.fixed_layer = FixedLayerSpec{};
  s.restart.initial_state_file = state.string();
  s.world = build_world(s.restart);
  return s;
}

// Times sim.run_steps(steps) on the settled bed; the simulation is rebuilt from the settled state each time
// the benchmark function is entered, so every measurement starts from the same state.
void BM_SettledBed(benchmark::State& state, const Bed* bed) {
  const SettledBed& s = settled(*bed);
  const auto steps = static_cast<std::uint64_t>(state.range(0));
  auto sim = make_simulation(s.restart, s.world);
  const double bodies = static_cast<double>(sim->world().bodies.size());
  const double balls = static_cast<double>(sim->world().balls.size());
  const std::uint64_t rebuilds_before = sim->neighbours().rebuild_count();
  std::uint64_t total_steps = 0;
  for (auto _ : state) {
    sim->run_steps(steps);
    total_steps += steps;
  }
  const ContactStats& c = sim->contact_stats();
  using C = benchmark::Counter;
  state.counters["bodies"] = bodies;
  state.counters["balls"] = balls;
  state.counters["body_steps/s"] = C(bodies * static_cast<double>(total_steps), C::kIsRate);
  state.counters["ball_steps/s"] = C(balls * static_cast<double>(total_steps), C::kIsRate);
  state.counters["contacts/ball"] = static_cast<double>(c.contacts) / balls;
  state.counters["coordination"] = static_cast<double>(c.mobile_ends) / bodies;
  state.counters["wall/ball"] = static_cast<double>(c.wall_contacts) / balls;
  state.counters["pairs/ball"] = static_cast<double>(sim->neighbours().size()) / balls;
  state.counters["rebuilds"] = static_cast<double>(sim->neighbours().rebuild_count() - rebuilds_before);
  state.counters["steps"] = static_cast<double>(total_steps);
  std::ostringstream label;
  label.precision(3);
  label << "dt=" << sim->options().dt * 1e6 << "us settle=" << s.settle_time_s << "s KE=" << s.settle_ke_ratio
        << (s.from_cache ? " (cached)" : "");
  state.SetLabel(label.str());
}

// Cost of one full neighbour-list rebuild (cell binning + pair search + spring merge) on the settled bed.
void BM_NeighbourRebuild(benchmark::State& state, const Bed* bed) {
  const SettledBed& s = settled(*bed);
  const EngineSetup setup = engine_setup(s.restart, s.world);
  double max_radius = 0.0;
  for (const double r : s.world.balls.radius) max_radius = std::max(max_radius, r);
  NeighbourList list;
  list.configure(s.world, setup.options.skin, max_radius);
  for (auto _ : state) list.rebuild(s.world);
  const double balls = static_cast<double>(s.world.balls.size());
  state.counters["balls"] = balls;
  state.counters["time/ball"] = benchmark::Counter(balls * static_cast<double>(state.iterations()),
                                                   benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["pairs/ball"] = static_cast<double>(list.size()) / balls;
}

// The parts of one step timed one at a time on the settled bed, each with the engine's own public function
// (docs/PERFORMANCE.md cross-checks the profile with these). Simulation::step calls, per step: kick twice,
// drift once, the skin check once, zeroing + gravity once, the contact forces once.
enum class Part { zero_and_gravity, contact_forces, contact_pairs_only, skin_check, kick_twice, drift };
constexpr const char* kPartNames[] = {"zero_and_gravity", "contact_forces", "contact_pairs_only",
                                      "skin_check",       "kick_twice",     "drift"};

void BM_StepPart(benchmark::State& state, const Bed* bed, Part part) {
  const SettledBed& s = settled(*bed);
  const auto sim = make_simulation(s.restart, s.world);
  World w = sim->world();  // derived state and forces of the settled bed
  NeighbourList list = sim->neighbours();
  if (part == Part::contact_pairs_only) w.walls.clear();
  WallHistory walls;
  walls.resize(w.walls.size(), w.balls.size());
  const LinearSpringDashpot law(s.restart.material.contact);
  const double dt = sim->options().dt;
  auto& b = w.bodies;
  for (auto _ : state) {
    switch (part) {
      case Part::zero_and_gravity:
        start_forces_with_gravity(w);
        break;
      case Part::contact_forces:
      case Part::contact_pairs_only:
        benchmark::DoNotOptimize(add_contact_forces(w, list, walls, law, s.restart.contact, dt));
        break;
      case Part::skin_check:
        benchmark::DoNotOptimize(list.update(w));
        break;
      case Part::kick_twice:
        kick(b, 0.5 * dt);
        kick(b, 0.5 * dt);
        break;
      case Part::drift:
        drift(w, dt);
        break;
    }
    benchmark::ClobberMemory();
  }
  const double balls = static_cast<double>(w.balls.size());
  state.counters["balls"] = balls;
  state.counters["time/ball"] = benchmark::Counter(balls * static_cast<double>(state.iterations()),
                                                   benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["rebuilds"] = static_cast<double>(list.rebuild_count() - sim->neighbours().rebuild_count());
}

}  // namespace

int main(int argc, char** argv) {
  for (const Bed& bed : beds()) {
    benchmark::RegisterBenchmark(("SettledBed/" + bed.name).c_str(), BM_SettledBed, &bed)
        ->Arg(100)
        ->ArgName("steps")
        ->Unit(benchmark::kMillisecond);
  }
  for (const Bed& bed : beds()) {
    if (bed.name != "spheres_2000" && bed.name != "composites_1000") continue;
    benchmark::RegisterBenchmark(("NeighbourRebuild/" + bed.name).c_str(), BM_NeighbourRebuild, &bed)
        ->Unit(benchmark::kMicrosecond)
        ->MinTime(0.5);
    for (int p = 0; p < 6; ++p) {
      benchmark::RegisterBenchmark(("StepPart/" + bed.name + "/" + kPartNames[p]).c_str(), BM_StepPart, &bed,
                                   static_cast<Part>(p))
          ->Unit(benchmark::kMicrosecond)
          ->MinTime(0.5);
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
