// The pair search's inner loop: which of the binned balls in a searching ball's stencil are its listed
// neighbours (NeighbourList). In two forms, the build's own (one ball at a time) and, where the processor has
// it, AVX-512 (eight at a time, kept ones compressed into place); both keep the same balls, in the same order,
// by the same arithmetic on each lane (mul_add written out, so no compiler fusing decides a borderline pair).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "sheetflow/math/vec3.hpp"
#include "sheetflow/parallel/wide_rows.hpp"
#include "sheetflow/world/world.hpp"

namespace sheetflow {

// The binned balls in the cells' item order, one row per quantity: a stencil's row of cells is one run of
// them, read in order instead of from all over the ball arrays.
struct BinnedBalls {
  std::vector<double> x, y, z, radius;  // m
  std::vector<std::uint32_t> ball, body;
  std::vector<std::uint8_t> frozen;  // 1: the ball's body is fixed
  void resize(std::size_t n) {
    x.resize(n), y.resize(n), z.resize(n), radius.resize(n), ball.resize(n), body.resize(n), frozen.resize(n);
  }
};

// The ball whose neighbours are searched.
struct SearchingBall {
  std::uint32_t ball = 0, body = 0;
  bool frozen = false;
  Vec3 position;        // m
  double radius = 0.0;  // m
};

// Runs [begin[r], end[r]) of the binned balls, the stencil of one searching ball.
struct StencilRuns {
  static constexpr int kMax = 2 * 5 * 5;  // two per row of the 5 x 5 stencil's 5 layers
  int count = 0;
  std::uint32_t begin[kMax], end[kMax];
};

// Whether binned ball k is a neighbour of s: a later ball (j > i, so each pair once), of another body, not both
// fixed, surfaces closer than `skin` (minimum image in x and y).
inline bool is_listed_neighbour(const BinnedBalls& items, std::size_t k, const SearchingBall& s, double skin,
                                const PeriodicImage& image) {
  double dx = items.x[k] - s.position.x, dy = items.y[k] - s.position.y;
  const double dz = items.z[k] - s.position.z;
  dx = mul_add(-image.lx, std::nearbyint(dx * image.inv_lx), dx);
  dy = mul_add(-image.ly, std::nearbyint(dy * image.inv_ly), dy);
  const double d2 = mul_add(dz, dz, mul_add(dy, dy, dx * dx));
  const double cut = s.radius + items.radius[k] + skin;
  return static_cast<int>(items.ball[k] > s.ball) & static_cast<int>(items.body[k] != s.body) &
         static_cast<int>(!(s.frozen && items.frozen[k] != 0)) & static_cast<int>(d2 < cut * cut);
}

// The neighbours of s among `runs`, in run order, written to kept[0 ..); returns how many. kept has room for
// every ball of the runs (each is written to the next free slot and kept or not without a branch: whether one
// is kept is a coin toss no predictor learns).
inline std::size_t keep_neighbours(const BinnedBalls& items, const StencilRuns& runs, const SearchingBall& s,
                                   double skin, const PeriodicImage& image, std::uint32_t* kept) {
  std::size_t n = 0;
  for (int r = 0; r < runs.count; ++r)
    for (std::uint32_t k = runs.begin[r]; k < runs.end[r]; ++k) {
      kept[n] = items.ball[k];
      n += is_listed_neighbour(items, k, s, skin, image);
    }
  return n;
}

#if SHEETFLOW_WIDE_SIMD
// The minimum image of eight separations along a periodic side of length l: d - l nearbyint(d / l), as
// is_listed_neighbour has it (nearbyint: rounding in the current mode, quietly).
SHEETFLOW_WIDE_HELPER wide::Row periodic_image(wide::Row d, wide::Row minus_l, wide::Row inv_l) {
  constexpr int kRound = _MM_FROUND_CUR_DIRECTION | _MM_FROUND_NO_EXC;
  return wide::mul_add(minus_l, _mm512_maskz_roundscale_pd(0xFF, wide::unfused_product(d, inv_l), kRound), d);
}

// keep_neighbours in the AVX-512 form: eight binned balls at a time by masked loads, the test of
// is_listed_neighbour on each lane, the kept balls compressed into place. kept has room for every ball of the
// runs and eight more (each group's store writes eight). The same balls
// (NeighbourListSearchForms.TheWideSearchListsTheSamePairs).
SHEETFLOW_AVX512_FORM inline std::size_t keep_neighbours_wide(const BinnedBalls& items, const StencilRuns& runs,
                                                              const SearchingBall& s, double skin,
                                                              const PeriodicImage& image, std::uint32_t* kept) {
  using wide::Row;
  const Row px = Row{} + s.position.x, py = Row{} + s.position.y, pz = Row{} + s.position.z;
  const Row minus_lx = Row{} - image.lx, minus_ly = Row{} - image.ly;
  const Row inv_lx = Row{} + image.inv_lx, inv_ly = Row{} + image.inv_ly;
  const Row reach = Row{} + s.radius;
  const Row skin_row = Row{} + skin;
  const __m256i ball_i = _mm256_set1_epi32(static_cast<int>(s.ball)),
                body_i = _mm256_set1_epi32(static_cast<int>(s.body));
  std::size_t n = 0;
  for (int r = 0; r < runs.count; ++r)
    for (std::uint32_t k = runs.begin[r]; k < runs.end[r]; k += 8) {
      const std::uint32_t m = std::min<std::uint32_t>(8, runs.end[r] - k);
      const auto lanes = static_cast<__mmask8>((1u << m) - 1u);
      const Row x = _mm512_maskz_loadu_pd(lanes, items.x.data() + k);
      const Row y = _mm512_maskz_loadu_pd(lanes, items.y.data() + k);
      const Row z = _mm512_maskz_loadu_pd(lanes, items.z.data() + k);
      const Row rj = _mm512_maskz_loadu_pd(lanes, items.radius.data() + k);
      const __m256i ball_j = _mm256_maskz_loadu_epi32(lanes, items.ball.data() + k);
      const __m256i body_j = _mm256_maskz_loadu_epi32(lanes, items.body.data() + k);
      const __m128i frozen_j = _mm_maskz_loadu_epi8(lanes, items.frozen.data() + k);
      const Row dx = periodic_image(x - px, minus_lx, inv_lx), dy = periodic_image(y - py, minus_ly, inv_ly);
      const Row dz = z - pz;
      const Row d2 = wide::mul_add(dz, dz, wide::mul_add(dy, dy, wide::unfused_product(dx, dx)));
      const Row cut = (reach + rj) + skin_row;
      __mmask8 keep = _mm512_mask_cmp_pd_mask(lanes, d2, wide::unfused_product(cut, cut), _CMP_LT_OQ);
      keep = static_cast<__mmask8>(keep & _mm256_cmpgt_epu32_mask(ball_j, ball_i) &
                                   _mm256_cmpneq_epi32_mask(body_j, body_i));
      if (s.frozen) keep = static_cast<__mmask8>(keep & _mm_cmpeq_epi8_mask(frozen_j, _mm_setzero_si128()));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(kept + n), _mm256_maskz_compress_epi32(keep, ball_j));
      n += static_cast<std::size_t>(__builtin_popcount(keep));
    }
  return n;
}
#endif

}  // namespace sheetflow
