// Wall time of the King case's step against body order and thread count (docs/PERFORMANCE.md).
//
//   sheetflow_king_order RUN_DIR STEPS [REPEATS [ONLY]]
//       RUN_DIR: a sheet-flow run folder with case.resolved.toml and checkpoint.bin (mid-wave, say). The saved
//       bed is rebuilt twice, in its own body order and numbered from the bottom up (the same bodies, states
//       and shapes; fresh contact history and a fluid at rest under the case's wave from its start), and each
//       is run STEPS steps with 1 and with 2 threads, REPEATS times (default 3), one after the other. Prints
//       one line per run: order, threads, wall seconds, steps/s, body-steps/s, contacts, listed pairs. ONLY (e.g.
//       "by_height:2") runs that order and thread count alone (for a profiler); "all" runs every one. REGIONS
//       "per_pass" steps with one OpenMP region per pass instead of one per step (EngineOptions).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <memory>
#include <numeric>
#include <string>
#include <vector>

#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/io/checkpoint.hpp"
#include "sheetflow/scene/scene_builder.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace {

using namespace sheetflow;

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "cannot read %s\n", path.c_str());
    std::exit(2);
  }
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The world's bodies again, in the order `order` (fixed and mobile alike), from their saved states.
World reordered(const World& w, const std::vector<std::size_t>& order) {
  World out;
  out.box = w.box;
  out.gravity = w.gravity;
  out.walls = w.walls;
  out.time = w.time;
  const Bodies& b = w.bodies;
  for (const std::size_t i : order) {
    const ShapeRecord& s = w.shapes[b.shape[i]];
    const CompositeShape shape = s.gamma2 == 0.0 ? CompositeShape::sphere(s.r1) : CompositeShape(s.r1, s.r2, s.gamma2);
    BodyInit init;
    init.position = b.position[i];
    init.orientation = b.orientation[i];
    init.velocity = b.velocity[i];
    init.angular_velocity = b.angular_velocity[i];
    init.frozen = b.frozen(i);
    add_body(out, shape, s.density, init);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s RUN_DIR STEPS [REPEATS [ONLY|all [per_pass]]]\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  const auto steps = static_cast<std::uint64_t>(std::atoll(argv[2]));
  const int repeats = argc > 3 ? std::atoi(argv[3]) : 3;
  const std::string only = argc > 4 && std::string(argv[4]) != "all" ? argv[4] : "";
  const bool per_pass = argc > 5 && std::string(argv[5]) == "per_pass";
  const CaseSpec spec = read_case_text(read_text(dir + "/case.resolved.toml"), dir + "/case.resolved.toml", dir);
  auto saved = make_simulation(spec, build_world(spec));
  restore_checkpoint_bytes(read_text(dir + "/checkpoint.bin"), dir + "/checkpoint.bin", *saved);
  const World& w = saved->world();
  std::vector<std::size_t> as_saved(w.bodies.size()), by_height;
  std::iota(as_saved.begin(), as_saved.end(), std::size_t{0});
  by_height = as_saved;
  std::stable_sort(by_height.begin(), by_height.end(),
                   [&](std::size_t a, std::size_t c) { return w.bodies.position[a].z < w.bodies.position[c].z; });
  std::printf("bed: %zu bodies, %zu balls, t = %.4f s, dt = %.3g s\n", w.bodies.size(), w.balls.size(), w.time,
              saved->options().dt);
  for (int r = 0; r < repeats; ++r) {
    for (const bool sorted : {false, true}) {
      for (const int threads : {1, 2}) {
        if (!only.empty() && only != std::string(sorted ? "by_height:" : "as_saved:") + std::to_string(threads)) continue;
        auto sim = make_simulation(spec, reordered(w, sorted ? by_height : as_saved), nullptr, threads);
        sim->set_one_region_per_step(!per_pass);
        sim->run_steps(200);  // springs and lists settle in
        const std::uint64_t rebuilds0 = sim->neighbours().rebuild_count();
        const auto t0 = std::chrono::steady_clock::now();
        sim->run_steps(steps);
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::printf("order=%s threads=%d regions=%s wall_s=%.3f steps_per_s=%.0f body_steps_per_s=%.3g contacts=%llu pairs=%zu rebuilds=%llu\n",
                    sorted ? "by_height" : "as_saved", threads, per_pass ? "per_pass" : "per_step", s, static_cast<double>(steps) / s,
                    static_cast<double>(steps * w.bodies.size()) / s,
                    static_cast<unsigned long long>(sim->contact_stats().contacts), sim->neighbours().size(),
                    static_cast<unsigned long long>(sim->neighbours().rebuild_count() - rebuilds0));
        std::fflush(stdout);
      }
    }
  }
  return 0;
}
