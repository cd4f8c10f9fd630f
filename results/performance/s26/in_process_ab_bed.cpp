// Session 26 record (docs/PERFORMANCE.md), not part of the build: bench/compare/compare_bed.cpp with its timed runs
// replaced by ABBA blocks, switching a temporary global `g_ab_toggle` (then in neighbour_list.hpp: the wall work in
// the pair cut on or off); built as an extra bench target linking sheetflow_core.
// Settled-bed throughput of sheetflow for the cross-code comparison of bench/compare.sh (bench/compare/RESULTS.md).
//
//   sheetflow_compare_bed CASE.toml SETTLE_STEPS TIMED_STEPS REPEATS [SKIN_M]
//       builds the case (read_case_text, build_world, make_simulation), runs SETTLE_STEPS steps (not timed),
//       then REPEATS times TIMED_STEPS steps, each timed on the wall clock, one after the other on the same
//       simulation (as the LAMMPS and LIGGGHTS inputs do with consecutive `run` commands). Prints key=value lines.
//       SKIN_M: the Verlet skin to use (m); the case's time.skin_fraction is rescaled so that the engine's skin
//       comes out at this value whatever length the engine multiplies the fraction by. One thread unless
//       SHEETFLOW_THREADS is set.
//   sheetflow_compare_bed --shape CASE.toml
//       prints the mass, principal inertia and ball radii/offsets of the case's first body, as built by
//       build_world: bench/compare/make_inputs.py gives the other codes exactly these values.
#include <algorithm>
#include <chrono>
#include <vector>
#include "sheetflow/contact/neighbour_list.hpp"
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>

#include "/work/main/bench/bed_energy.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/scene/scene_builder.hpp"

namespace {

using namespace sheetflow;

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    std::fprintf(stderr, "cannot read %s\n", path.c_str());
    std::exit(2);
  }
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

CaseSpec read_case(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  return read_case_text(read_text(path), path, dir);
}

using sheetflow::bench::kinetic_energy_ratio;

int print_shape(const std::string& path) {
  const CaseSpec spec = read_case(path);
  const World w = build_world(spec);
  const auto& b = w.bodies;
  if (b.size() == 0) return 1;
  std::printf("mass_kg=%.17g\n", b.mass[0]);
  std::printf("volume_m3=%.17g\n", b.volume[0]);
  std::printf("inertia_kg_m2=%.17g %.17g %.17g\n", 1.0 / b.inv_inertia[0].x, 1.0 / b.inv_inertia[0].y,
              1.0 / b.inv_inertia[0].z);
  std::printf("balls=%u\n", b.ball_count[0]);
  for (std::uint32_t k = 0; k < b.ball_count[0]; ++k) {
    const std::uint32_t j = b.first_ball[0] + k;
    const Vec3 o = w.balls.offset[j];
    std::printf("ball%u=%.17g %.17g %.17g %.17g\n", k, w.balls.radius[j], o.x, o.y, o.z);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 3 && std::string(argv[1]) == "--shape") return print_shape(argv[2]);
  if (argc != 5 && argc != 6) {
    std::fprintf(stderr, "usage: %s CASE.toml SETTLE_STEPS TIMED_STEPS REPEATS [SKIN_M] | --shape CASE.toml\n",
                 argv[0]);
    return 2;
  }
  CaseSpec spec = read_case(argv[1]);
  const auto settle_steps = std::strtoull(argv[2], nullptr, 10);
  const auto timed_steps = std::strtoull(argv[3], nullptr, 10);
  const int repeats = std::atoi(argv[4]);

  World world = build_world(spec);
  if (argc == 6) {
    const double skin = std::strtod(argv[5], nullptr);
    const double case_skin = engine_setup(spec, world).options.skin;
    if (!(skin > 0.0) || !(case_skin > 0.0)) {
      std::fprintf(stderr, "bad skin %s (case skin %g m)\n", argv[5], case_skin);
      return 2;
    }
    spec.time.skin_fraction *= skin / case_skin;  // the skin is proportional to the fraction
  }
  // SHEETFLOW_THREADS (environment): OpenMP threads of the step, 1 by default.
  const char* threads_env = std::getenv("SHEETFLOW_THREADS");
  const int threads = threads_env ? std::max(1, std::atoi(threads_env)) : 1;
  auto sim = make_simulation(spec, std::move(world), nullptr, threads);
  std::printf("threads=%d\n", threads);
  const auto& bodies = sim->world().bodies;
  const auto& balls = sim->world().balls;
  std::printf("bodies=%zu\nballs=%zu\n", bodies.size(), balls.size());
  std::printf("dt_s=%.6g\nskin_m=%.6g\n", sim->options().dt, sim->options().skin);

  using clock = std::chrono::steady_clock;
  const auto seconds = [](clock::duration d) { return std::chrono::duration<double>(d).count(); };
  const auto t0 = clock::now();
  sim->run_steps(settle_steps);
  std::printf("settle_steps=%llu\nsettle_wall_s=%.3f\nsettle_ke_ratio=%.3g\n",
              static_cast<unsigned long long>(settle_steps), seconds(clock::now() - t0), kinetic_energy_ratio(*sim));
  std::fflush(stdout);

  std::vector<double> tm[2];
  for (int r = 0; r < repeats; ++r) {
    const int mode = (r + r / 2) % 2;  // ABBA
    sheetflow::g_ab_toggle = mode == 1;
    const auto t = clock::now();
    sim->run_steps(timed_steps);
    tm[mode].push_back(seconds(clock::now() - t));
    std::printf("%d:%.4f ", mode, tm[mode].back());
  }
  std::printf("\n");
  for (int m = 0; m < 2; ++m) {
    double sum = 0; for (double x : tm[m]) sum += x;
    std::vector<double> v = tm[m]; std::sort(v.begin(), v.end());
    std::printf("mode %d (%s): mean block %.5f s, median %.5f s\n", m, m ? "toggle on" : "toggle off", sum / double(tm[m].size()), v[v.size() / 2]);
  }
  { double q = 0; for (std::size_t k = 0; k < tm[0].size(); ++k) q += tm[1][k] / tm[0][k];
    std::printf("mean paired ratio on/off: %.4f over %zu pairs\n", q / double(tm[0].size()), tm[0].size()); }
  // Contacts and bed height of the final state (after the timed runs), measured as in the other codes:
  // contacts = touching ball-ball pairs (each once) + ball-wall contacts; bed height = 2 <z_cm> of the bodies.
  const ContactStats& c = sim->contact_stats();
  double zsum = 0.0;
  for (std::size_t i = 0; i < bodies.size(); ++i) zsum += bodies.position[i].z;
  const double nb = static_cast<double>(balls.size());
  std::printf("ke_ratio=%.3g\n", kinetic_energy_ratio(*sim));
  std::printf("contacts_per_ball=%.4f\nwall_contacts_per_ball=%.4f\nhidden_dropped=%llu\n",
              static_cast<double>(c.contacts) / nb, static_cast<double>(c.wall_contacts) / nb,
              static_cast<unsigned long long>(c.hidden_dropped));
  std::printf("bed_height_m=%.6g\n", 2.0 * zsum / static_cast<double>(bodies.size()));
  std::printf("neighbour_rebuilds=%llu\n", static_cast<unsigned long long>(sim->neighbours().rebuild_count()));
  return 0;
}
