// Ball-pair contacts a batch at a time, so that the contact law runs several contacts per instruction
// (SIMD). Three passes per batch: (1) the distance test over listed pairs, keeping the touching ones'
// indices without a branch; (2) gathering each touching pair's balls, bodies and spring into
// structure-of-arrays rows (with AVX-512, each 3-vector by one load and shuffles: session 30); (3) the law over the
// batch, one plain loop of arithmetic and selects the compiler vectorizes; then the forces are added to the bodies
// in list order, as the one-pair-at-a-time loop added them. Same arithmetic as that loop (SPEC §3), same order of
// sums. docs/PERFORMANCE.md, session 10.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "sheetflow/math/vec3.hpp"
#include "sheetflow/parallel/wide_rows.hpp"
#include "sheetflow/parallel/wide_simd.hpp"
#include "sheetflow/world/world.hpp"

#if SHEETFLOW_WIDE_SIMD
#include <immintrin.h>
#endif

namespace sheetflow {

// One batch of touching pairs, as rows of plain arrays (one array per component).
struct alignas(64) PairBatch {
  static constexpr std::size_t kCapacity = 64;  // a multiple of kLanes
  // Rows are filled up to a multiple of kLanes (the last pair repeated), so that every contact goes through
  // the vector body of the law's loop and none through its scalar remainder: a contact's forces then do not
  // depend on where in a batch it falls (where a thread's part of the list starts), bit for bit.
  static constexpr std::size_t kLanes = kWideSimdLanes;
  std::size_t size = 0, rows = 0;
  std::uint32_t pair[kCapacity], ball_i[kCapacity], body_i[kCapacity], body_j[kCapacity];
  std::uint32_t ball_j[kCapacity];  // of the AVX-512 forms only
  // Separation j - i (minimum image, m), radii (m), spring history (m).
  double dx[kCapacity], dy[kCapacity], dz[kCapacity], ri[kCapacity], rj[kCapacity];
  double sx[kCapacity], sy[kCapacity], sz[kCapacity];
  // Gathered from the bodies: ball centre minus body CM (m), velocities (m/s, rad/s), inverse masses (1/kg),
  // cap_side * body axis and cap_side * cap_plane of each ball (zero: no cap test).
  double oix[kCapacity], oiy[kCapacity], oiz[kCapacity], ojx[kCapacity], ojy[kCapacity], ojz[kCapacity];
  double vix[kCapacity], viy[kCapacity], viz[kCapacity], vjx[kCapacity], vjy[kCapacity], vjz[kCapacity];
  double wix[kCapacity], wiy[kCapacity], wiz[kCapacity], wjx[kCapacity], wjy[kCapacity], wjz[kCapacity];
  double imi[kCapacity], imj[kCapacity];
  double aix[kCapacity], aiy[kCapacity], aiz[kCapacity], ajx[kCapacity], ajy[kCapacity], ajz[kCapacity];
  double pi[kCapacity], pj[kCapacity];
  // Of the AVX-512 forms only: the balls' centres (m) and cap sides.
  double cix[kCapacity], ciy[kCapacity], ciz[kCapacity], cjx[kCapacity], cjy[kCapacity], cjz[kCapacity];
  double side_i[kCapacity], side_j[kCapacity];
  // Results: force on body i (N; j gets its negative), torques about each CM (N m), the unit normal,
  // the overlap (m) and whether the contact counts (1) or falls on a hidden cap (0).
  double fx[kCapacity], fy[kCapacity], fz[kCapacity];
  double tix[kCapacity], tiy[kCapacity], tiz[kCapacity], tjx[kCapacity], tjy[kCapacity], tjz[kCapacity];
  double nx[kCapacity], ny[kCapacity], nz[kCapacity], overlap[kCapacity];
  double visible[kCapacity];
};

namespace detail {

// Pass 1: from pair `p` on, the distance test, until the batch is full or `end` is reached; returns the next
// pair to test. Each pair's index is written to the next free row and kept only if the pair touches (no
// branch on the test, whose outcome no predictor can learn).
inline std::size_t fill_touching(const World& w, const std::uint32_t* first, const std::uint32_t* second,
                                 std::size_t p, std::size_t end, PairBatch& b) {
  const PeriodicImage image = w.box.image();
  const Vec3* pos = w.balls.position.data();
  const double* radius = w.balls.radius.data();
  std::size_t n = 0;
  for (; p < end && n < PairBatch::kCapacity; ++p) {
    const std::uint32_t i = first[p], j = second[p];
    const Vec3 d = image(pos[j] - pos[i]);
    const double reach = radius[i] + radius[j];
    b.pair[n] = static_cast<std::uint32_t>(p);
    n += norm2(d) < reach * reach;
  }
  b.size = n;
  return p;
}

// Pass 2, the rows every contact needs: the pair's balls and bodies, separation, radii, spring, the bodies'
// velocities and inverse masses; into row k, for pair p of balls i and j.
[[gnu::always_inline]] inline void gather_motion(const World& w, std::uint32_t p, std::uint32_t i, std::uint32_t j,
                                                 const Vec3* springs, const PeriodicImage& image, std::size_t k,
                                                 PairBatch& b) {
  const auto& bodies = w.bodies;
  const auto& balls = w.balls;
  const std::uint32_t bi = balls.body[i], bj = balls.body[j];
  b.ball_i[k] = i;
  b.body_i[k] = bi;
  b.body_j[k] = bj;
  const Vec3 d = image(balls.position[j] - balls.position[i]);
  b.dx[k] = d.x, b.dy[k] = d.y, b.dz[k] = d.z, b.ri[k] = balls.radius[i], b.rj[k] = balls.radius[j];
  const Vec3 s = springs[p];
  b.sx[k] = s.x, b.sy[k] = s.y, b.sz[k] = s.z;
  const Vec3 vi = bodies.velocity[bi], vj = bodies.velocity[bj];
  b.vix[k] = vi.x, b.viy[k] = vi.y, b.viz[k] = vi.z, b.vjx[k] = vj.x, b.vjy[k] = vj.y, b.vjz[k] = vj.z;
  const Vec3 wi = bodies.angular_velocity[bi], wj = bodies.angular_velocity[bj];
  b.wix[k] = wi.x, b.wiy[k] = wi.y, b.wiz[k] = wi.z, b.wjx[k] = wj.x, b.wjy[k] = wj.y, b.wjz[k] = wj.z;
  b.imi[k] = bodies.inv_mass[bi], b.imj[k] = bodies.inv_mass[bj];
}

// Pass 2: each touching pair's balls, bodies and spring, in rows. cap_filter = false: no cap test (rows of
// zeros).
inline void gather_touching(const World& w, const std::uint32_t* first, const std::uint32_t* second,
                            const Vec3* springs, bool cap_filter, PairBatch& b) {
  const auto& bodies = w.bodies;
  const auto& balls = w.balls;
  const PeriodicImage image = w.box.image();
  b.rows = (b.size + PairBatch::kLanes - 1) / PairBatch::kLanes * PairBatch::kLanes;
  for (std::size_t k = 0; k < b.rows; ++k) {
    const std::uint32_t p = b.pair[std::min(k, b.size - 1)], i = first[p], j = second[p];
    gather_motion(w, p, i, j, springs, image, k, b);
    const std::uint32_t bi = balls.body[i], bj = balls.body[j];
    const Vec3 oi = balls.position[i] - bodies.position[bi], oj = balls.position[j] - bodies.position[bj];
    b.oix[k] = oi.x, b.oiy[k] = oi.y, b.oiz[k] = oi.z, b.ojx[k] = oj.x, b.ojy[k] = oj.y, b.ojz[k] = oj.z;
    // cap_side * (axis . arm - cap_plane) >= 0 is (cap_side axis) . arm - cap_side cap_plane >= 0 exactly
    // (cap_side is -1, 0 or 1).
    // A ball without a cap (a sphere's) leaves its body's axis and cap plane unread: one branch, the same way
    // for every contact in a bed of spheres or of composites, against two loads from random places.
    const double si = cap_filter ? balls.cap_side[i] : 0.0, sj = cap_filter ? balls.cap_side[j] : 0.0;
    const Vec3 ai = si != 0.0 ? si * bodies.axis[bi] : Vec3{}, aj = sj != 0.0 ? sj * bodies.axis[bj] : Vec3{};
    b.aix[k] = ai.x, b.aiy[k] = ai.y, b.aiz[k] = ai.z, b.ajx[k] = aj.x, b.ajy[k] = aj.y, b.ajz[k] = aj.z;
    b.pi[k] = si != 0.0 ? si * balls.cap_plane[i] : 0.0, b.pj[k] = sj != 0.0 ? sj * balls.cap_plane[j] : 0.0;
  }
}

// Pass 2 where every ball is its body's only ball, at the body's centre of mass and without a cap (a bed of
// spheres: NeighbourList::centred_balls): the offsets from the CMs are zero and no contact point is hidden, so
// those rows are neither gathered nor read (batch_forces<Law, true>). A third fewer loads and stores per contact.
inline void gather_touching_centred(const World& w, const std::uint32_t* first, const std::uint32_t* second,
                                    const Vec3* springs, PairBatch& b) {
  const PeriodicImage image = w.box.image();
  b.rows = (b.size + PairBatch::kLanes - 1) / PairBatch::kLanes * PairBatch::kLanes;
  for (std::size_t k = 0; k < b.rows; ++k) {
    const std::uint32_t p = b.pair[std::min(k, b.size - 1)];
    gather_motion(w, p, first[p], second[p], springs, image, k, b);
  }
}

#if SHEETFLOW_WIDE_SIMD
// The rows of parallel/wide_rows.hpp.
using WideRow = wide::Row;
using wide::transpose;
using wide::Vec3Lanes;

// at[index[0 .. 7]] as three rows of eight.
[[gnu::target("avx512f,avx512dq,avx512vl"), gnu::always_inline]] inline void load_transposed(
    const Vec3* at, const std::uint32_t* index, WideRow& x, WideRow& y, WideRow& z) {
  Vec3Lanes v[8];
  for (int l = 0; l < 8; ++l) v[l] = _mm256_maskz_loadu_pd(0x7, &at[index[l]].x);  // x y z, no read beyond
  transpose(v, x, y, z);
}

// Rows k .. k + 7 of at[index[0 .. 7]].
[[gnu::target("avx512f,avx512dq,avx512vl"), gnu::always_inline]] inline void rows_of(const Vec3* at,
                                                                                     const std::uint32_t* index,
                                                                                     double* x, double* y, double* z) {
  WideRow rx, ry, rz;
  load_transposed(at, index, rx, ry, rz);
  std::memcpy(x, &rx, sizeof rx), std::memcpy(y, &ry, sizeof ry), std::memcpy(z, &rz, sizeof rz);
}

// The lanes of v that keep selects, in order, from row on (eight doubles written: the row has room).
[[gnu::target("avx512f,avx512dq,avx512vl"), gnu::always_inline]] inline void store_kept(__mmask8 keep, WideRow v,
                                                                                        double* row) {
  _mm512_storeu_pd(row, _mm512_maskz_compress_pd(keep, v));
}

// Pass 1 (fill_touching) in the AVX-512 form: eight listed pairs at a time, their balls' centres by one masked load
// each and shuffles, the test by the build's form's arithmetic on each lane (PeriodicImage and norm2 written out),
// and the touching pairs' indices, balls, separations, radii and (unless Centred) ball centres compressed into the
// batch's rows for gather_touching_wide<Centred>. A batch ends when fewer than eight rows are left (a contact's
// result does not depend on where its batch starts or ends). The same touching pairs
// (PairBatch.TheWideTestFindsTheSamePairs).
template <bool Centred>
SHEETFLOW_AVX512_FORM std::size_t fill_touching_wide(const World& w, const std::uint32_t* first,
                                                            const std::uint32_t* second, std::size_t p,
                                                            std::size_t end, PairBatch& b) {
  const PeriodicImage image = w.box.image();
  const Vec3* pos = w.balls.position.data();
  const double* radius = w.balls.radius.data();
  std::size_t n = 0;
  const WideRow lx = WideRow{} + image.lx, ly = WideRow{} + image.ly;
  const WideRow inv_lx = WideRow{} + image.inv_lx, inv_ly = WideRow{} + image.inv_ly;
  for (; p < end && n + 8 <= PairBatch::kCapacity;) {
    const std::size_t m = std::min<std::size_t>(8, end - p);
    // Lanes past the end read ball 0 (a masked load's zero); their test is dropped.
    const auto lanes = static_cast<__mmask8>((1u << m) - 1u);
    const __m256i iv = _mm256_maskz_loadu_epi32(lanes, first + p), jv = _mm256_maskz_loadu_epi32(lanes, second + p);
    WideRow cix, ciy, ciz, cjx, cjy, cjz;
    if (m == 8) {  // the balls' indices read from the list as they lie: loads, not moves out of iv and jv
      load_transposed(pos, first + p, cix, ciy, ciz);
      load_transposed(pos, second + p, cjx, cjy, cjz);
    } else {
      alignas(32) std::uint32_t i[8], j[8];
      _mm256_store_si256(reinterpret_cast<__m256i*>(i), iv), _mm256_store_si256(reinterpret_cast<__m256i*>(j), jv);
      load_transposed(pos, i, cix, ciy, ciz);
      load_transposed(pos, j, cjx, cjy, cjz);
    }
    // PeriodicImage and norm2 written out on rows of eight (nearbyint: rounding in the current mode, quietly).
    WideRow dx = cjx - cix, dy = cjy - ciy;
    const WideRow dz = cjz - ciz;
    dx -= lx * WideRow(_mm512_maskz_roundscale_pd(0xFF, dx * inv_lx, _MM_FROUND_CUR_DIRECTION | _MM_FROUND_NO_EXC));
    dy -= ly * WideRow(_mm512_maskz_roundscale_pd(0xFF, dy * inv_ly, _MM_FROUND_CUR_DIRECTION | _MM_FROUND_NO_EXC));
    const WideRow r_i = _mm512_mask_i32gather_pd(_mm512_setzero_pd(), lanes, iv, radius, 8);
    const WideRow r_j = _mm512_mask_i32gather_pd(_mm512_setzero_pd(), lanes, jv, radius, 8);
    const WideRow reach = r_i + r_j;
    const WideRow d2 = dx * dx + dy * dy + dz * dz;
    const unsigned touching = _mm512_mask_cmp_pd_mask(lanes, d2, reach * reach, _CMP_LT_OQ);
    const __m256i index =
        _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(p)), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.pair + n),
                        _mm256_maskz_compress_epi32(static_cast<__mmask8>(touching), index));
    // The touching pairs' balls, separations, radii and (for grains) ball centres, for the gather.
    const auto keep = static_cast<__mmask8>(touching);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.ball_i + n), _mm256_maskz_compress_epi32(keep, iv));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(b.ball_j + n), _mm256_maskz_compress_epi32(keep, jv));
    store_kept(keep, dx, b.dx + n), store_kept(keep, dy, b.dy + n), store_kept(keep, dz, b.dz + n);
    store_kept(keep, r_i, b.ri + n), store_kept(keep, r_j, b.rj + n);
    if constexpr (!Centred) {  // a bed of spheres needs no offsets from the centres
      store_kept(keep, cix, b.cix + n), store_kept(keep, ciy, b.ciy + n), store_kept(keep, ciz, b.ciz + n);
      store_kept(keep, cjx, b.cjx + n), store_kept(keep, cjy, b.cjy + n), store_kept(keep, cjz, b.cjz + n);
    }
    n += static_cast<std::size_t>(__builtin_popcount(touching));
    p += m;
  }
  b.size = n;
  return p;
}

// Pass 2 (gather_touching, or gather_touching_centred if Centred) in the AVX-512 form, after fill_touching_wide
// (whose rows of balls, separations, radii and ball centres it completes): each 3-vector by one masked load and its
// rows by the shuffles above, the bodies, inverse masses and cap planes as the build's form has them; then the
// offsets from the CMs and the cap rows from those rows, by the build's form's expressions. The same rows bit for
// bit (PairBatch.TheWideGatherGivesTheRowsOfTheBuildsOwn).
template <bool Centred>
SHEETFLOW_AVX512_FORM void gather_touching_wide(const World& w, const Vec3* springs, bool cap_filter, PairBatch& b) {
  const auto& bodies = w.bodies;
  const auto& balls = w.balls;
  b.rows = (b.size + PairBatch::kLanes - 1) / PairBatch::kLanes * PairBatch::kLanes;
  for (std::size_t k = b.size; k < b.rows; ++k) {  // padding: the last pair again
    const std::size_t z = b.size - 1;
    b.pair[k] = b.pair[z], b.ball_i[k] = b.ball_i[z], b.ball_j[k] = b.ball_j[z];
    b.dx[k] = b.dx[z], b.dy[k] = b.dy[z], b.dz[k] = b.dz[z], b.ri[k] = b.ri[z], b.rj[k] = b.rj[z];
    if constexpr (!Centred) {
      b.cix[k] = b.cix[z], b.ciy[k] = b.ciy[z], b.ciz[k] = b.ciz[z];
      b.cjx[k] = b.cjx[z], b.cjy[k] = b.cjy[z], b.cjz[k] = b.cjz[z];
    }
  }
  for (std::size_t k0 = 0; k0 < b.rows; k0 += 8) {
    for (std::size_t k = k0; k < k0 + 8; ++k) {
      const std::uint32_t i = b.ball_i[k], j = b.ball_j[k], bi = balls.body[i], bj = balls.body[j];
      b.body_i[k] = bi, b.body_j[k] = bj;
      b.imi[k] = bodies.inv_mass[bi], b.imj[k] = bodies.inv_mass[bj];
      if constexpr (!Centred) {
        const double si = cap_filter ? balls.cap_side[i] : 0.0, sj = cap_filter ? balls.cap_side[j] : 0.0;
        b.side_i[k] = si, b.side_j[k] = sj;
        b.pi[k] = si != 0.0 ? si * balls.cap_plane[i] : 0.0, b.pj[k] = sj != 0.0 ? sj * balls.cap_plane[j] : 0.0;
      }
    }
    rows_of(springs, b.pair + k0, b.sx + k0, b.sy + k0, b.sz + k0);
    rows_of(bodies.velocity.data(), b.body_i + k0, b.vix + k0, b.viy + k0, b.viz + k0);
    rows_of(bodies.velocity.data(), b.body_j + k0, b.vjx + k0, b.vjy + k0, b.vjz + k0);
    rows_of(bodies.angular_velocity.data(), b.body_i + k0, b.wix + k0, b.wiy + k0, b.wiz + k0);
    rows_of(bodies.angular_velocity.data(), b.body_j + k0, b.wjx + k0, b.wjy + k0, b.wjz + k0);
    if constexpr (!Centred) {  // the CMs into the offset rows, the axes into the cap rows, made good below
      rows_of(bodies.position.data(), b.body_i + k0, b.oix + k0, b.oiy + k0, b.oiz + k0);
      rows_of(bodies.position.data(), b.body_j + k0, b.ojx + k0, b.ojy + k0, b.ojz + k0);
      rows_of(bodies.axis.data(), b.body_i + k0, b.aix + k0, b.aiy + k0, b.aiz + k0);
      rows_of(bodies.axis.data(), b.body_j + k0, b.ajx + k0, b.ajy + k0, b.ajz + k0);
    }
  }
  if constexpr (!Centred) {
    for (std::size_t k = 0; k < b.rows; ++k) {
      const Vec3 ci{b.cix[k], b.ciy[k], b.ciz[k]}, cj{b.cjx[k], b.cjy[k], b.cjz[k]};
      const Vec3 oi = ci - Vec3{b.oix[k], b.oiy[k], b.oiz[k]}, oj = cj - Vec3{b.ojx[k], b.ojy[k], b.ojz[k]};
      b.oix[k] = oi.x, b.oiy[k] = oi.y, b.oiz[k] = oi.z, b.ojx[k] = oj.x, b.ojy[k] = oj.y, b.ojz[k] = oj.z;
      const double si = b.side_i[k], sj = b.side_j[k];
      const Vec3 ai = si != 0.0 ? si * Vec3{b.aix[k], b.aiy[k], b.aiz[k]} : Vec3{};
      const Vec3 aj = sj != 0.0 ? sj * Vec3{b.ajx[k], b.ajy[k], b.ajz[k]} : Vec3{};
      b.aix[k] = ai.x, b.aiy[k] = ai.y, b.aiz[k] = ai.z, b.ajx[k] = aj.x, b.ajy[k] = aj.y, b.ajz[k] = aj.z;
    }
  }
}
#endif

// Pass 1 in the form chosen for the processor (wide: wide_simd_available(), read once by the caller, who gathers in
// the same form; Centred as the gather's: a bed of spheres).
template <bool Centred>
inline std::size_t fill_touching_in_form(bool wide, const World& w, const std::uint32_t* first,
                                         const std::uint32_t* second, std::size_t p, std::size_t end, PairBatch& b) {
#if SHEETFLOW_WIDE_SIMD
  if (wide) return fill_touching_wide<Centred>(w, first, second, p, end, b);
#else
  (void)wide;
#endif
  return fill_touching(w, first, second, p, end, b);
}

// Pass 2 in the form of pass 1 (wide: wide_simd_available()); Centred: gather_touching_centred.
template <bool Centred>
inline void gather_touching_in_form(bool wide, const World& w, const std::uint32_t* first, const std::uint32_t* second,
                                    const Vec3* springs, bool cap_filter, PairBatch& b) {
#if SHEETFLOW_WIDE_SIMD
  if (wide) return gather_touching_wide<Centred>(w, springs, cap_filter, b);
#else
  (void)wide;
#endif
  if constexpr (Centred) gather_touching_centred(w, first, second, springs, b);
  else gather_touching(w, first, second, springs, cap_filter, b);
}

// Pass 3: the contact law over the batch; springs back into the list. One loop of arithmetic and selects.
// (The springs of listed pairs apart are cleared by the caller.) Inlined into the compiled forms below.
// Centred: the rows of gather_touching_centred (offsets zero, every contact point visible).
template <class Law, bool Centred>
[[gnu::always_inline]] inline void batch_forces_rows(const Law& law, double dt, PairBatch& b, Vec3* springs) {
  for (std::size_t k = 0; k < b.rows; ++k) {
    const Vec3 d{b.dx[k], b.dy[k], b.dz[k]};
    const double ri = b.ri[k], rj = b.rj[k];
    const double dist = std::sqrt(norm2(d));
    const double overlap = (ri + rj) - dist;
    const Vec3 n = d * (1.0 / dist);
    // Contact point at the middle of the overlap; arms from each body's CM.
    const Vec3 oi = Centred ? Vec3{} : Vec3{b.oix[k], b.oiy[k], b.oiz[k]};
    const Vec3 oj = Centred ? Vec3{} : Vec3{b.ojx[k], b.ojy[k], b.ojz[k]};
    const Vec3 arm_i = oi + (ri - 0.5 * overlap) * n;
    const Vec3 arm_j = oj - (rj - 0.5 * overlap) * n;
    // Both tests, not a short-circuit: no branch in the vectorized loop. Centred: no cap, so the tests pass but
    // where the normal is undefined (centres at one point, or NaN), which they, comparing NaN, would fail.
    const bool visible =
        Centred ? dist > 0.0
                : static_cast<bool>(static_cast<int>(dot(Vec3{b.aix[k], b.aiy[k], b.aiz[k]}, arm_i) - b.pi[k] >= 0.0) &
                                    static_cast<int>(dot(Vec3{b.ajx[k], b.ajy[k], b.ajz[k]}, arm_j) - b.pj[k] >= 0.0));
    const Vec3 wi{b.wix[k], b.wiy[k], b.wiz[k]}, wj{b.wjx[k], b.wjy[k], b.wjz[k]};
    const Vec3 vc = (Vec3{b.vix[k], b.viy[k], b.viz[k]} + cross(wi, arm_i)) -
                    (Vec3{b.vjx[k], b.vjy[k], b.vjz[k]} + cross(wj, arm_j));
    const double m_eff = 1.0 / (b.imi[k] + b.imj[k]);
    Vec3 spring{b.sx[k], b.sy[k], b.sz[k]};
    const Vec3 f = select(visible, law.force(overlap, n, vc, m_eff, spring, dt, ri * rj / (ri + rj)), Vec3{});
    spring = select(visible, spring, Vec3{});
    b.sx[k] = spring.x, b.sy[k] = spring.y, b.sz[k] = spring.z;
    const Vec3 ti = cross(arm_i, f), tj = cross(arm_j, f);
    b.fx[k] = f.x, b.fy[k] = f.y, b.fz[k] = f.z;
    b.tix[k] = ti.x, b.tiy[k] = ti.y, b.tiz[k] = ti.z, b.tjx[k] = tj.x, b.tjy[k] = tj.y, b.tjz[k] = tj.z;
    b.nx[k] = n.x, b.ny[k] = n.y, b.nz[k] = n.z, b.overlap[k] = overlap;
    b.visible[k] = visible ? 1.0 : 0.0;
  }
  for (std::size_t k = 0; k < b.size; ++k) springs[b.pair[k]] = Vec3{b.sx[k], b.sy[k], b.sz[k]};
}

// The law as the build's target vectorizes it (4 contacts per instruction with AVX2, x86-64-v3). Flattened
// like the AVX-512 form, so that both see the same statements (and fuse the same multiply-adds) at any -O.
template <class Law, bool Centred = false>
[[gnu::flatten]] void batch_forces(const Law& law, double dt, PairBatch& b, Vec3* springs) {
  batch_forces_rows<Law, Centred>(law, dt, b, springs);
}

#if SHEETFLOW_WIDE_SIMD
// The same loop 8 contacts per instruction (AVX-512), where wide_simd_available(); the same bits
// (WideSimd.TheAvx512FormsOfTheStepGiveTheBitsOfTheBuildsOwn).
template <class Law, bool Centred = false>
SHEETFLOW_AVX512_FORM void batch_forces_wide(const Law& law, double dt, PairBatch& b, Vec3* springs) {
  batch_forces_rows<Law, Centred>(law, dt, b, springs);
}
#endif

// The law over the batch in the form chosen for the processor (wide: wide_simd_available(), read once by the
// caller).
template <class Law, bool Centred>
inline void batch_forces_in_form(bool wide, const Law& law, double dt, PairBatch& b, Vec3* springs) {
#if SHEETFLOW_WIDE_SIMD
  if (wide) return batch_forces_wide<Law, Centred>(law, dt, b, springs);
#else
  (void)wide;
#endif
  batch_forces<Law, Centred>(law, dt, b, springs);
}

}  // namespace detail
}  // namespace sheetflow
