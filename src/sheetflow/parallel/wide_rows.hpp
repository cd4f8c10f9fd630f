// Rows of eight doubles for the AVX-512 forms (parallel/wide_simd.hpp): 3-vectors and quaternions moved between
// the state's arrays (x y z x y z ..., w x y z w x y z ...) and one row per component, by whole-vector loads and
// shuffles. The helpers move values, and the packed operators apply one operation lane by lane, so a loop written on
// these rows gives the bits of the scalar loop with the same expressions per lane, the compiler fusing the same
// multiply-adds (unfused_product where the scalar form's product stays apart). Always inlined into AVX-512 forms.
#pragma once

#include <cstdint>
#include <cstring>

#include "sheetflow/math/quaternion.hpp"
#include "sheetflow/math/vec3.hpp"
#include "sheetflow/parallel/wide_simd.hpp"

#if SHEETFLOW_WIDE_SIMD
#include <immintrin.h>

#define SHEETFLOW_WIDE_HELPER [[gnu::target("avx512f,avx512dq,avx512vl"), gnu::always_inline]] inline

namespace sheetflow::wide {

using Row = double __attribute__((vector_size(64)));  // eight lanes
using Vec3Lanes = double __attribute__((vector_size(32)));

// Eight 3-vectors (each with a fourth lane, unused) as three rows of eight: halves joined, x y z parted, the
// halves' components put together (eleven shuffles, where a scalar form moves each component on its own).
SHEETFLOW_WIDE_HELPER void transpose(const Vec3Lanes (&v)[8], Row& x, Row& y, Row& z) {
  const Row a = __builtin_shufflevector(v[0], v[1], 0, 1, 2, 3, 4, 5, 6, 7);  // x0 y0 z0 . x1 y1 z1 .
  const Row b = __builtin_shufflevector(v[2], v[3], 0, 1, 2, 3, 4, 5, 6, 7);
  const Row c = __builtin_shufflevector(v[4], v[5], 0, 1, 2, 3, 4, 5, 6, 7);
  const Row d = __builtin_shufflevector(v[6], v[7], 0, 1, 2, 3, 4, 5, 6, 7);
  const Row xy03 = __builtin_shufflevector(a, b, 0, 4, 8, 12, 1, 5, 9, 13);  // x0 x1 x2 x3 y0 y1 y2 y3
  const Row xy47 = __builtin_shufflevector(c, d, 0, 4, 8, 12, 1, 5, 9, 13);
  const Vec3Lanes z03 = __builtin_shufflevector(a, b, 2, 6, 10, 14), z47 = __builtin_shufflevector(c, d, 2, 6, 10, 14);
  x = __builtin_shufflevector(xy03, xy47, 0, 1, 2, 3, 8, 9, 10, 11);
  y = __builtin_shufflevector(xy03, xy47, 4, 5, 6, 7, 12, 13, 14, 15);
  z = __builtin_shufflevector(z03, z47, 0, 1, 2, 3, 4, 5, 6, 7);
}

// a * b, rounded on its own: never fused with an add that follows (a multiply-add), where the scalar form's
// product is kept apart (by a select between it and another value, say).
SHEETFLOW_WIDE_HELPER Row unfused_product(Row a, Row b) {
  return _mm512_maskz_mul_round_pd(0xFF, a, b, _MM_FROUND_CUR_DIRECTION);
}

// mul_add (math/vec3.hpp) on rows: fused where the build's target has multiply-adds, else a rounded product and a sum.
SHEETFLOW_WIDE_HELPER Row mul_add(Row a, Row b, Row c) {
#ifdef __FMA__
  return _mm512_fmadd_pd(a, b, c);
#else
  return unfused_product(a, b) + c;
#endif
}

// Eight consecutive doubles.
SHEETFLOW_WIDE_HELPER Row load_row(const double* at) {
  Row v;
  std::memcpy(&v, at, sizeof v);
  return v;
}

SHEETFLOW_WIDE_HELPER void store_row(double* at, Row v) { std::memcpy(at, &v, sizeof v); }

// Eight consecutive 3-vectors as they lie in memory: three rows of x y z x y z x y | z x y z ... .
struct Packed3 {
  Row r[3];
};

SHEETFLOW_WIDE_HELPER Packed3 load_packed(const Vec3* at) {
  Packed3 p;
  std::memcpy(p.r, &at->x, sizeof p.r);
  return p;
}

SHEETFLOW_WIDE_HELPER void store_packed(Vec3* at, const Packed3& p) { std::memcpy(&at->x, p.r, sizeof p.r); }

// Lane by lane arithmetic on packed 3-vectors: the same operation on every component.
SHEETFLOW_WIDE_HELPER Packed3 operator+(const Packed3& a, const Packed3& b) {
  return {{a.r[0] + b.r[0], a.r[1] + b.r[1], a.r[2] + b.r[2]}};
}
SHEETFLOW_WIDE_HELPER Packed3 operator*(const Packed3& a, const Packed3& b) {
  return {{a.r[0] * b.r[0], a.r[1] * b.r[1], a.r[2] * b.r[2]}};
}
SHEETFLOW_WIDE_HELPER Packed3 operator*(const Packed3& a, double s) { return {{a.r[0] * s, a.r[1] * s, a.r[2] * s}}; }

// One value per vector (a row of eight) spread over its three components, packed.
SHEETFLOW_WIDE_HELPER Packed3 spread(Row s) {
  return {{__builtin_shufflevector(s, s, 0, 0, 0, 1, 1, 1, 2, 2), __builtin_shufflevector(s, s, 2, 3, 3, 3, 4, 4, 4, 5),
           __builtin_shufflevector(s, s, 5, 5, 6, 6, 6, 7, 7, 7)}};
}

// Packed 3-vectors as one row per component, and back.
SHEETFLOW_WIDE_HELPER void unpack(const Packed3& p, Row& x, Row& y, Row& z) {
  const Row& a = p.r[0];
  const Row& b = p.r[1];
  const Row& c = p.r[2];
  x = __builtin_shufflevector(__builtin_shufflevector(a, b, 0, 3, 6, 9, 12, 15, 0, 0), c, 0, 1, 2, 3, 4, 5, 10, 13);
  y = __builtin_shufflevector(__builtin_shufflevector(a, b, 1, 4, 7, 10, 13, 0, 0, 0), c, 0, 1, 2, 3, 4, 8, 11, 14);
  z = __builtin_shufflevector(__builtin_shufflevector(a, b, 2, 5, 8, 11, 14, 0, 0, 0), c, 0, 1, 2, 3, 4, 9, 12, 15);
}

SHEETFLOW_WIDE_HELPER Packed3 pack(Row x, Row y, Row z) {
  const Row a = __builtin_shufflevector(x, y, 0, 8, 0, 1, 9, 0, 2, 10);  // x0 y0 . x1 y1 . x2 y2
  const Row b = __builtin_shufflevector(x, y, 0, 3, 11, 0, 4, 12, 0, 5);  // . x3 y3 . x4 y4 . x5
  const Row c = __builtin_shufflevector(x, y, 13, 0, 6, 14, 0, 7, 15, 0);  // y5 . x6 y6 . x7 y7 .
  return {{__builtin_shufflevector(a, z, 0, 1, 8, 3, 4, 9, 6, 7),
           __builtin_shufflevector(b, z, 10, 1, 2, 11, 4, 5, 12, 7),
           __builtin_shufflevector(c, z, 0, 13, 2, 3, 14, 5, 6, 15)}};
}

// Eight consecutive quaternions as one row per component, and back.
SHEETFLOW_WIDE_HELPER void load_quats(const Quat* at, Row& w, Row& x, Row& y, Row& z) {
  Row q[4];  // w0 x0 y0 z0 w1 x1 y1 z1 | w2 ...
  std::memcpy(q, &at->w, sizeof q);
  const Row wy01 = __builtin_shufflevector(q[0], q[1], 0, 4, 8, 12, 2, 6, 10, 14);  // w0..w3 y0..y3
  const Row xz01 = __builtin_shufflevector(q[0], q[1], 1, 5, 9, 13, 3, 7, 11, 15);
  const Row wy23 = __builtin_shufflevector(q[2], q[3], 0, 4, 8, 12, 2, 6, 10, 14);
  const Row xz23 = __builtin_shufflevector(q[2], q[3], 1, 5, 9, 13, 3, 7, 11, 15);
  w = __builtin_shufflevector(wy01, wy23, 0, 1, 2, 3, 8, 9, 10, 11);
  y = __builtin_shufflevector(wy01, wy23, 4, 5, 6, 7, 12, 13, 14, 15);
  x = __builtin_shufflevector(xz01, xz23, 0, 1, 2, 3, 8, 9, 10, 11);
  z = __builtin_shufflevector(xz01, xz23, 4, 5, 6, 7, 12, 13, 14, 15);
}

SHEETFLOW_WIDE_HELPER void store_quats(Quat* at, Row w, Row x, Row y, Row z) {
  const Row wx_lo = __builtin_shufflevector(w, x, 0, 8, 1, 9, 2, 10, 3, 11);  // w0 x0 w1 x1 w2 x2 w3 x3
  const Row yz_lo = __builtin_shufflevector(y, z, 0, 8, 1, 9, 2, 10, 3, 11);
  const Row wx_hi = __builtin_shufflevector(w, x, 4, 12, 5, 13, 6, 14, 7, 15);
  const Row yz_hi = __builtin_shufflevector(y, z, 4, 12, 5, 13, 6, 14, 7, 15);
  const Row q[4] = {__builtin_shufflevector(wx_lo, yz_lo, 0, 1, 8, 9, 2, 3, 10, 11),
                    __builtin_shufflevector(wx_lo, yz_lo, 4, 5, 12, 13, 6, 7, 14, 15),
                    __builtin_shufflevector(wx_hi, yz_hi, 0, 1, 8, 9, 2, 3, 10, 11),
                    __builtin_shufflevector(wx_hi, yz_hi, 4, 5, 12, 13, 6, 7, 14, 15)};
  std::memcpy(&at->w, q, sizeof q);
}

}  // namespace sheetflow::wide

#endif
