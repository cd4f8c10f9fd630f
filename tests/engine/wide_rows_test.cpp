// Shows that the rows of the AVX-512 forms (parallel/wide_rows.hpp) move each value to its place and nothing else:
// eight packed 3-vectors or quaternions come apart into one row per component and go back unchanged, and one value
// per body spreads over that body's three components. Every value is distinct, so a swapped lane shows. Skipped
// where the processor has no AVX-512.
#include <gtest/gtest.h>

#include <array>

#include "sheetflow/parallel/wide_rows.hpp"
#include "sheetflow/parallel/wide_simd.hpp"

namespace sheetflow {
namespace {

#if SHEETFLOW_WIDE_SIMD
using Rows3 = std::array<std::array<double, 8>, 3>;
using Rows4 = std::array<std::array<double, 8>, 4>;

SHEETFLOW_AVX512_FORM Rows3 unpacked(const std::array<Vec3, 8>& v) {
  wide::Row x, y, z;
  wide::unpack(wide::load_packed(v.data()), x, y, z);
  Rows3 r;
  wide::store_row(r[0].data(), x), wide::store_row(r[1].data(), y), wide::store_row(r[2].data(), z);
  return r;
}

SHEETFLOW_AVX512_FORM std::array<Vec3, 8> packed(const Rows3& r) {
  std::array<Vec3, 8> v;
  wide::store_packed(v.data(),
                     wide::pack(wide::load_row(r[0].data()), wide::load_row(r[1].data()), wide::load_row(r[2].data())));
  return v;
}

SHEETFLOW_AVX512_FORM std::array<Vec3, 8> spread(const std::array<double, 8>& s) {
  std::array<Vec3, 8> v;
  wide::store_packed(v.data(), wide::spread(wide::load_row(s.data())));
  return v;
}

SHEETFLOW_AVX512_FORM Rows4 quaternion_rows(const std::array<Quat, 8>& q) {
  wide::Row w, x, y, z;
  wide::load_quats(q.data(), w, x, y, z);
  Rows4 r;
  wide::store_row(r[0].data(), w), wide::store_row(r[1].data(), x), wide::store_row(r[2].data(), y);
  wide::store_row(r[3].data(), z);
  return r;
}

SHEETFLOW_AVX512_FORM std::array<Quat, 8> quaternions(const Rows4& r) {
  std::array<Quat, 8> q;
  wide::store_quats(q.data(), wide::load_row(r[0].data()), wide::load_row(r[1].data()), wide::load_row(r[2].data()),
                    wide::load_row(r[3].data()));
  return q;
}
#endif

class WideRows : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!wide_simd_supported()) GTEST_SKIP() << "this processor has no AVX-512: the rows are never used";
  }
};

// Vector l's component c is 10 l + c + 1.
std::array<Vec3, 8> numbered_vectors() {
  std::array<Vec3, 8> v;
  for (int l = 0; l < 8; ++l) v[l] = {10.0 * l + 1.0, 10.0 * l + 2.0, 10.0 * l + 3.0};
  return v;
}

TEST_F(WideRows, EightPackedVectorsComeApartIntoTheirComponentsAndBackUnchanged) {
#if SHEETFLOW_WIDE_SIMD
  const std::array<Vec3, 8> v = numbered_vectors();
  const Rows3 r = unpacked(v);
  for (int l = 0; l < 8; ++l) {
    EXPECT_EQ(r[0][l], v[l].x) << "lane " << l;
    EXPECT_EQ(r[1][l], v[l].y) << "lane " << l;
    EXPECT_EQ(r[2][l], v[l].z) << "lane " << l;
  }
  const std::array<Vec3, 8> back = packed(r);
  for (int l = 0; l < 8; ++l) EXPECT_EQ(back[l], v[l]) << "vector " << l;
#endif
}

TEST_F(WideRows, OneValuePerBodySpreadsOverItsThreeComponents) {
#if SHEETFLOW_WIDE_SIMD
  std::array<double, 8> s;
  for (int l = 0; l < 8; ++l) s[l] = 1.5 * (l + 1);
  const std::array<Vec3, 8> v = spread(s);
  for (int l = 0; l < 8; ++l) EXPECT_EQ(v[l], (Vec3{s[l], s[l], s[l]})) << "vector " << l;
#endif
}

TEST_F(WideRows, EightQuaternionsComeApartIntoTheirComponentsAndBackUnchanged) {
#if SHEETFLOW_WIDE_SIMD
  std::array<Quat, 8> q;
  for (int l = 0; l < 8; ++l) q[l] = {10.0 * l + 1.0, 10.0 * l + 2.0, 10.0 * l + 3.0, 10.0 * l + 4.0};
  const Rows4 r = quaternion_rows(q);
  for (int l = 0; l < 8; ++l) {
    EXPECT_EQ(r[0][l], q[l].w) << "lane " << l;
    EXPECT_EQ(r[1][l], q[l].x) << "lane " << l;
    EXPECT_EQ(r[2][l], q[l].y) << "lane " << l;
    EXPECT_EQ(r[3][l], q[l].z) << "lane " << l;
  }
  const std::array<Quat, 8> back = quaternions(r);
  for (int l = 0; l < 8; ++l) EXPECT_EQ(back[l], q[l]) << "quaternion " << l;
#endif
}

}  // namespace
}  // namespace sheetflow
