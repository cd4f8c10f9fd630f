// Session 32 (temporary): the King state restored from a run folder, its neighbour list rebuilt on one thread again
// and again, the AVX-512 forms on and off in ABBA blocks. Args: RUN_DIR BLOCKS REBUILDS_PER_BLOCK.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>
#include "sheetflow/contact/neighbour_list.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/io/checkpoint.hpp"
#include "sheetflow/parallel/wide_simd.hpp"
#include "sheetflow/scene/scene_builder.hpp"
using namespace sheetflow;
static std::string read_text(const std::string& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}
int main(int argc, char** argv) {
  const std::string dir = argv[1];
  const int blocks = std::atoi(argv[2]), per = std::atoi(argv[3]);
  const CaseSpec spec = read_case_text(read_text(dir + "/case.resolved.toml"), dir + "/case.resolved.toml", dir);
  auto sim = make_simulation(spec, build_world(spec), nullptr, 1);
  restore_checkpoint_bytes(read_text(dir + "/checkpoint.bin"), dir + "/checkpoint.bin", *sim);
  NeighbourList list = sim->neighbours();
  std::vector<double> t[2];
  for (int b = 0; b < blocks; ++b) {
    const int mode = (b + b / 2) % 2;
    use_wide_simd(std::getenv("ONLY") ? std::atoi(std::getenv("ONLY")) == 1 : mode == 1);
    const auto a = std::chrono::steady_clock::now();
    for (int k = 0; k < per; ++k) list.rebuild(sim->world());
    t[mode].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count() / per);
  }
  for (int m = 0; m < 2; ++m) {
    std::vector<double> v = t[m];
    std::sort(v.begin(), v.end());
    std::printf("%s: median %.1f us per rebuild\n", m ? "wide" : "own ", 1e6 * v[v.size() / 2]);
  }
  double r = 0;
  for (std::size_t k = 0; k < t[0].size(); ++k) r += t[1][k] / t[0][k];
  std::printf("mean ratio wide/own %.3f; %zu pairs, %zu balls\n", r / double(t[0].size()), list.size(),
              sim->world().balls.size());
}
