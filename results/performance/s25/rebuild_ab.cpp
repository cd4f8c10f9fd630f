// Session 25 record (docs/PERFORMANCE.md), not part of the build: two NeighbourLists on the restored King state rebuilt
// alternately (temporary globals g_tmp_stencil in NeighbourList::configure, g_tmp_soa in find_pairs).
// Args: RUN_DIR ROUNDS THREADS WHICH (0: stencil 1 against 2; 1: gathered against item order).
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>
#include <algorithm>
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/io/checkpoint.hpp"
#include "sheetflow/scene/scene_builder.hpp"
#include "sheetflow/world/world_builder.hpp"
using namespace sheetflow;
static std::string read_text(const std::string& p) { std::ifstream in(p, std::ios::binary); return {std::istreambuf_iterator<char>(in), {}}; }
int main(int argc, char** argv) {
  const std::string dir = argv[1];
  const int rounds = std::atoi(argv[2]), threads = std::atoi(argv[3]);
  const CaseSpec spec = read_case_text(read_text(dir + "/case.resolved.toml"), dir + "/case.resolved.toml", dir);
  auto sim = make_simulation(spec, build_world(spec), nullptr, threads);
  restore_checkpoint_bytes(read_text(dir + "/checkpoint.bin"), dir + "/checkpoint.bin", *sim);
  const World& w = sim->world();
  double rmax = 0; for (double r : w.balls.radius) rmax = std::max(rmax, r);
  NeighbourList lists[2];
  const int which = std::atoi(argv[4]);  // 0: stencil 1 vs 2; 1: stencil 2 gathered vs in item order
  for (int m = 0; m < 2; ++m) { g_tmp_stencil = which ? 2 : m + 1; lists[m].configure(w, sim->neighbours().skin(), rmax); }
  BodySplit split; split.plan(w.bodies, threads);
  std::vector<double> t[2];
  for (int r = 0; r < rounds; ++r)
    for (int mm = 0; mm < 2; ++mm) {
      const int m = (r % 2) ? 1 - mm : mm;
      const auto a = std::chrono::steady_clock::now();
      g_tmp_soa = which ? m == 1 : false;
      lists[m].rebuild(w, threads, &split);
      t[m].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
    }
  for (int m = 0; m < 2; ++m) { std::sort(t[m].begin(), t[m].end()); std::printf("stencil %d: median rebuild %.1f us, pairs %zu\n", m + 1, 1e6 * t[m][t[m].size() / 2], lists[m].size()); }
  std::printf("same list: %d\n", lists[0].first() == lists[1].first() && lists[0].second() == lists[1].second());
}
