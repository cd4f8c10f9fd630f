// Session 28 (temporary): settle a compare bed, then blocks with g_ab_toggle cycling through MODES values in
// rotated order (0 1 2, 1 2 0, 2 0 1, ...). Args: CASE SETTLE BLOCKS STEPS MODES.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>
#include "sheetflow/contact/pair_batch.hpp"
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/contact/contact_forces.hpp"
#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/scene/scene_builder.hpp"
using namespace sheetflow;
int main(int argc, char** argv) {
  std::ifstream in(argv[1]);
  const std::string text{std::istreambuf_iterator<char>(in), {}};
  CaseSpec spec = read_case_text(text, argv[1], ".");
  const int settle = std::atoi(argv[2]), blocks = std::atoi(argv[3]), steps = std::atoi(argv[4]),
            modes_arg = std::atoi(argv[5]);
  std::vector<int> map;  // AB_MODES="0,6,9": the toggle values of modes 0, 1, 2
  if (const char* e = std::getenv("AB_MODES")) {
    std::string t = e;
    for (std::size_t a = 0; a < t.size();) {
      std::size_t c = t.find(',', a);
      if (c == std::string::npos) c = t.size();
      map.push_back(std::atoi(t.substr(a, c - a).c_str()));
      a = c + 1;
    }
  }
  const int modes = modes_arg < 0 ? 1 : (map.empty() ? modes_arg : static_cast<int>(map.size()));
  const char* te = std::getenv("SHEETFLOW_THREADS");
  auto sim = make_simulation(spec, build_world(spec), nullptr, te ? std::atoi(te) : 1);
  if (modes_arg < 0) g_ab_toggle = -modes_arg;
  sim->run_steps(static_cast<std::uint64_t>(settle));
  for (auto& x : g_ab_ticks) x = 0;
  std::vector<std::vector<double>> t(static_cast<std::size_t>(modes));
  for (int b = 0; b < blocks; ++b) {
    for (int m0 = 0; m0 < modes; ++m0) {
      const int m = (m0 + b) % modes;
      g_ab_toggle = modes_arg < 0 ? -modes_arg : (map.empty() ? m : map[static_cast<std::size_t>(m)]);
      const auto a = std::chrono::steady_clock::now();
      sim->run_steps(static_cast<std::uint64_t>(steps));
      t[static_cast<std::size_t>(m)].push_back(
          std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
    }
  }
  for (int m = 0; m < modes; ++m) {
    auto v = t[static_cast<std::size_t>(m)];
    std::sort(v.begin(), v.end());
    double r = 0;
    for (std::size_t k = 0; k < v.size(); ++k) r += t[static_cast<std::size_t>(m)][k] / t[0][k];
    std::printf("mode %d: median block %.5f s, mean ratio to mode 0 %.4f\n", m, v[v.size() / 2],
                r / static_cast<double>(v.size()));
  }
  for (int k = 0; k < 8; ++k) std::printf("ticks[%d] %.3g\n", k, double(g_ab_ticks[k]));
  double z = 0;
  for (std::size_t i = 0; i < sim->world().bodies.size(); ++i) z += sim->world().bodies.position[i].z;
  std::printf("sum z %.17g contacts %llu hidden %llu\n", z, static_cast<unsigned long long>(sim->contact_stats().contacts), static_cast<unsigned long long>(sim->contact_stats().hidden_dropped));
}
