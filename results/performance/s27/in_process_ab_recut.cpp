// Session 27 A/B of the pair recut (from session 25 record in_process_ab.cpp)
// temporary global switch `inline bool g_ab_toggle` (in contact_forces.hpp: the foreign-body lists on or off),
// built as an extra bench target linking sheetflow_core. Args: RUN_DIR BLOCKS STEPS_PER_BLOCK THREADS.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>
#include <algorithm>
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/contact/contact_forces.hpp"
#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/io/checkpoint.hpp"
#include "sheetflow/scene/scene_builder.hpp"
#include "sheetflow/world/world_builder.hpp"

using namespace sheetflow;
static std::string read_text(const std::string& p) { std::ifstream in(p, std::ios::binary); return {std::istreambuf_iterator<char>(in), {}}; }
int main(int argc, char** argv) {
  const std::string dir = argv[1];
  const int blocks = std::atoi(argv[2]), block_steps = std::atoi(argv[3]), threads = std::atoi(argv[4]);
  const CaseSpec spec = read_case_text(read_text(dir + "/case.resolved.toml"), dir + "/case.resolved.toml", dir);
  auto sim = make_simulation(spec, build_world(spec), nullptr, threads);
  restore_checkpoint_bytes(read_text(dir + "/checkpoint.bin"), dir + "/checkpoint.bin", *sim);
  std::printf("threads %d t=%.4f\n", sim->options().threads, sim->world().time);
  std::vector<double> t[2];
  const auto r0 = sim->neighbours().rebuild_count();
  for (int b = 0; b < blocks; ++b) {
    const int mode = (b / 1 + (b / 2)) % 2;  // ABBA
    if ((mode == 1) != (g_ab_recut == 1)) { g_ab_recut = mode; g_ab_switched = true; }
    const auto a = std::chrono::steady_clock::now();
    sim->run_steps(block_steps);
    t[mode].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
  }
  for (int m = 0; m < 2; ++m) {
    double s = 0; for (double x : t[m]) s += x;
    std::vector<double> v = t[m]; std::sort(v.begin(), v.end());
    std::printf("mode %d (%s): total %.3f s, median block %.4f s, us/step %.2f\n", m, m ? "toggle on" : "toggle off", s, v[v.size()/2], 1e6 * s / (double(t[m].size()) * block_steps));
  }
  std::printf("rebuilds %llu in %d steps, pairs %zu contacts %llu\n", (unsigned long long)(sim->neighbours().rebuild_count() - r0), blocks * block_steps, sim->neighbours().size(), (unsigned long long)sim->contact_stats().contacts);
  double r = 0; for (size_t k = 0; k < t[0].size(); ++k) r += t[1][k] / t[0][k];
  std::printf("mean per-pair ratio on/off: %.4f\n", r / double(t[0].size()));
}
