// Session 27 probe: the pair loop over each thread's part of the pairs, timed on one core (serially) and on two
// (concurrently, each thread its part), on a restored King state.
#include <omp.h>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>
#include "sheetflow/engine/simulation.hpp"
#include "sheetflow/io/case_reader.hpp"
#include "sheetflow/io/checkpoint.hpp"
#include "sheetflow/scene/scene_builder.hpp"
#include "sheetflow/world/world_builder.hpp"
using namespace sheetflow;
static std::string read_text(const std::string& p) { std::ifstream in(p, std::ios::binary); return {std::istreambuf_iterator<char>(in), {}}; }
int main(int argc, char** argv) {
  const std::string dir = argv[1];
  const int reps = std::atoi(argv[2]);
  const bool swap = argc > 3 && argv[3][0] == 's';
  const CaseSpec spec = read_case_text(read_text(dir + "/case.resolved.toml"), dir + "/case.resolved.toml", dir);
  EngineSetup setup;
  auto sim = make_simulation(spec, build_world(spec), &setup, 2);
  restore_checkpoint_bytes(read_text(dir + "/checkpoint.bin"), dir + "/checkpoint.bin", *sim);
  World w = sim->world();
  NeighbourList list = sim->neighbours();
  BodySplit split; split.plan(w.bodies, 2);
  const auto cuts = list.balanced_cuts(w, 2, &split);
  const LinearSpringDashpot law(spec.material.contact);
  const std::size_t n = w.bodies.size();
  std::vector<Vec3> f[2], tq[2];
  for (int t = 0; t < 2; ++t) f[t].assign(n, Vec3{}), tq[t].assign(n, Vec3{});
  const std::vector<Vec3> springs = list.springs();
  std::vector<double> serial[2], both[2];
  ContactStats st[2];
  for (int r = 0; r < reps; ++r) {
    for (int t = 0; t < 2; ++t) {
      list.springs() = springs;
      const auto a = std::chrono::steady_clock::now();
      detail::accumulate_pairs<false>(w, list, law, setup.options.contact, setup.options.dt, cuts[t], cuts[t + 1], f[t].data(), tq[t].data(), st[t]);
      serial[t].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
    }
    list.springs() = springs;
#pragma omp parallel num_threads(2)
    {
      const int t = swap ? 1 - omp_get_thread_num() : omp_get_thread_num();
#pragma omp barrier
      const auto a = std::chrono::steady_clock::now();
      detail::accumulate_pairs<false>(w, list, law, setup.options.contact, setup.options.dt, cuts[t], cuts[t + 1], f[t].data(), tq[t].data(), st[t]);
      both[t].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
    }
  }
  std::vector<double> ab[2];
  for (int r = 0; r < reps; ++r)
    for (int m : {r % 2, 1 - r % 2}) {
      g_ab_toggle = m == 1;
      list.springs() = springs;
      const auto a = std::chrono::steady_clock::now();
      detail::accumulate_pairs<false>(w, list, law, setup.options.contact, setup.options.dt, 0, list.size(), f[0].data(), tq[0].data(), st[0]);
      ab[m].push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
    }
  g_ab_toggle = false;
  // Dynamic: K chunks of equal pair count, each into its own arrays, taken by whichever thread is free.
  const int K = argc > 4 ? std::atoi(argv[4]) : 16;
  std::vector<std::vector<Vec3>> cf(K, std::vector<Vec3>(n)), ct(K, std::vector<Vec3>(n));
  std::vector<ContactStats> cst(K);
  std::vector<double> dyn, stat;
  for (int r = 0; r < reps; ++r) {
    for (int mode = 0; mode < 2; ++mode) {
      list.springs() = springs;
      const auto a = std::chrono::steady_clock::now();
      if (mode == 0) {
#pragma omp parallel num_threads(2)
        {
          const int t = omp_get_thread_num();
          detail::accumulate_pairs<false>(w, list, law, setup.options.contact, setup.options.dt, cuts[t], cuts[t + 1], f[t].data(), tq[t].data(), st[t]);
        }
        stat.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
      } else {
#pragma omp parallel for num_threads(2) schedule(dynamic, 1)
        for (int k = 0; k < K; ++k) {
          const std::size_t p0 = list.size() * k / K, p1 = list.size() * (k + 1) / K;
          detail::accumulate_pairs<false>(w, list, law, setup.options.contact, setup.options.dt, p0, p1, cf[k].data(), ct[k].data(), cst[k]);
        }
        dyn.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
      }
    }
  }
  const auto med = [](std::vector<double> v) { std::sort(v.begin(), v.end()); return 1e6 * v[v.size() / 2]; };
  std::printf("whole loop, one core: toggle off %.1f us, on %.1f us\n", 1e6 * [&]{auto v = ab[0]; std::sort(v.begin(), v.end()); return v[v.size()/2];}(), 1e6 * [&]{auto v = ab[1]; std::sort(v.begin(), v.end()); return v[v.size()/2];}());
  std::printf("two threads, region included: static halves %.1f us, dynamic %d chunks %.1f us\n", med(stat), K, med(dyn));
  std::printf("%s%s: pairs %zu cut %zu; one core: part0 %.1f us part1 %.1f us; two cores: part0 %.1f us part1 %.1f us\n", dir.c_str(), swap ? " (thread 0 runs part 1)" : "",
              list.size(), cuts[1], med(serial[0]), med(serial[1]), med(both[0]), med(both[1]));
}
