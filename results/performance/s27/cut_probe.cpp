// Session 27 probe: the build cut against the recut on a restored King state, and touching pairs per part.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/io/checkpoint.hpp"
#include "sheetflow/scene/scene_builder.hpp"
#include "sheetflow/world/world_builder.hpp"
using namespace sheetflow;
static std::string read_text(const std::string& p) { std::ifstream in(p, std::ios::binary); return {std::istreambuf_iterator<char>(in), {}}; }
int main(int argc, char** argv) {
  const std::string dir = argv[1];
  const int steps = std::atoi(argv[2]);
  const CaseSpec spec = read_case_text(read_text(dir + "/case.resolved.toml"), dir + "/case.resolved.toml", dir);
  auto sim = make_simulation(spec, build_world(spec), nullptr, 2);
  restore_checkpoint_bytes(read_text(dir + "/checkpoint.bin"), dir + "/checkpoint.bin", *sim);
  for (int rep = 0; rep < 4; ++rep) {
    const World& w = sim->world();
    NeighbourList a = sim->neighbours(), b = a;
    BodySplit split; split.plan(w.bodies, 2);
    a.forget_cuts();
    const auto ca = a.balanced_cuts(w, 2, &split);
    b.recut_by_current_contacts(w, 2, &split);
    const auto cb = b.balanced_cuts(w, 2, &split);
    const PeriodicImage image = w.box.image();
    std::size_t touch[2] = {0, 0};
    for (std::size_t p = 0; p < a.size(); ++p) {
      const auto i = a.first()[p], j = a.second()[p];
      const double reach = w.balls.radius[i] + w.balls.radius[j];
      if (norm2(image(w.balls.position[j] - w.balls.position[i])) < reach * reach) ++touch[p >= ca[1]];
    }
    std::printf("t=%.4f step %llu rebuilds %llu pairs %zu build cut %zu recut %zu; touching now in build parts %zu / %zu, foreign %zu/%zu vs %zu/%zu\n",
                w.time, (unsigned long long)w.step, (unsigned long long)sim->neighbours().rebuild_count(), a.size(), ca[1], cb[1], touch[0], touch[1],
                a.cut_foreign_bodies()[0].size(), a.cut_foreign_bodies()[1].size(), b.cut_foreign_bodies()[0].size(), b.cut_foreign_bodies()[1].size());
    sim->run_steps(steps);
  }
}
