// Velocity Verlet + NO_SQUISH free-rotor splitting (SPEC §2).
#include "sheetflow/dynamics/rigid_body_integrator.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <type_traits>

#include "sheetflow/parallel/thread_part.hpp"
#include "sheetflow/parallel/wide_rows.hpp"
#include "sheetflow/parallel/wide_simd.hpp"
#include "sheetflow/world/world_builder.hpp"

namespace sheetflow {

namespace {

inline void kick_body(Bodies& b, std::size_t i, double h, bool refresh_angular_velocity) {
  b.velocity[i] += b.force[i] * (b.inv_mass[i] * h);
  const Vec3& inv_i = b.inv_inertia[i];
  // I1 = I2: the world-frame angular momentum (Bodies) takes the world torque as it stands, and omega needs the
  // body axis, which the drift has just stored (the same bits as body_z_axis of the orientation).
  if (has_axisymmetric_inertia(inv_i)) {
    const Vec3 L = b.angular_momentum[i] += b.torque[i] * h;
    if (refresh_angular_velocity) b.angular_velocity[i] = top_angular_velocity(b.axis[i], inv_i, L);
    return;
  }
  const Quat& q = b.orientation[i];
  b.angular_momentum[i] += rotate_inverse(q, b.torque[i]) * h;
  if (refresh_angular_velocity) b.angular_velocity[i] = angular_velocity_from(q, inv_i, b.angular_momentum[i]);
}

#if SHEETFLOW_WIDE_SIMD
// The inverse masses and principal inverse inertias (rows) of bodies [k, k + 8), and whether all eight are mobile
// with I1 = I2 (the bodies the eight-at-a-time paths take).
SHEETFLOW_WIDE_HELPER bool eight_mobile_tops(const Bodies& b, std::size_t k, wide::Row& inv_mass, wide::Row& ix,
                                             wide::Row& iy, wide::Row& iz) {
  using namespace wide;
  inv_mass = load_row(&b.inv_mass[k]);
  unpack(load_packed(&b.inv_inertia[k]), ix, iy, iz);
  return (_mm512_cmp_pd_mask(inv_mass, Row{}, _CMP_NEQ_UQ) & _mm512_cmp_pd_mask(ix, iy, _CMP_EQ_OQ)) == 0xFFu;
}

// The half kick of bodies [k, k + 8) on their packed 3-vectors (parallel/wide_rows.hpp) if all eight are mobile
// with I1 = I2: kick_body's operations on each lane. Returns false, having changed nothing, otherwise.
SHEETFLOW_AVX512_FORM bool kick_eight_wide(Bodies& b, double h, bool refresh_angular_velocity, std::size_t k) {
  using namespace wide;
  Row inv_mass, ix, iy, iz;
  if (!eight_mobile_tops(b, k, inv_mass, ix, iy, iz)) return false;
  store_packed(&b.velocity[k], load_packed(&b.velocity[k]) + load_packed(&b.force[k]) * spread(inv_mass * h));
  const Packed3 L = load_packed(&b.angular_momentum[k]) + load_packed(&b.torque[k]) * h;
  store_packed(&b.angular_momentum[k], L);
  if (!refresh_angular_velocity) return true;
  const auto sphere = static_cast<__mmask8>(_mm512_cmp_pd_mask(iz, ix, _CMP_EQ_OQ));
  if (sphere == 0xFFu) {
    store_packed(&b.angular_velocity[k], spread(ix) * L);  // a sphere's L / I
    return true;
  }
  // top_angular_velocity on each lane, its multiply-adds written out as there; a sphere's lane L / I.
  Row lx, ly, lz, ax, ay, az;
  unpack(L, lx, ly, lz);
  unpack(load_packed(&b.axis[k]), ax, ay, az);
  const Row spin = (iz - ix) * mul_add(lz, az, mul_add(lx, ax, ly * ay));
  const Row wx = ix * lx, wy = ix * ly, wz = ix * lz;
  store_packed(&b.angular_velocity[k],
               pack(_mm512_mask_mov_pd(mul_add(spin, ax, wx), sphere, wx),
                    _mm512_mask_mov_pd(mul_add(spin, ay, wy), sphere, wy),
                    _mm512_mask_mov_pd(mul_add(spin, az, wz), sphere, wz)));
  return true;
}
#endif

}  // namespace

// Eight bodies at a time where kick_eight_wide takes them (the AVX-512 form), the others one by one.
void kick_range(Bodies& b, double h, bool refresh_angular_velocity, std::size_t begin, std::size_t end) {
#if SHEETFLOW_WIDE_SIMD
  const bool wide = wide_simd_available();
#endif
  for (std::size_t k = begin; k < end;) {
#if SHEETFLOW_WIDE_SIMD
    if (wide && k + 8 <= end && kick_eight_wide(b, h, refresh_angular_velocity, k)) {
      k += 8;
      continue;
    }
#endif
    for (const std::size_t stop = std::min(end, k + 8); k < stop; ++k)
      if (b.inv_mass[k] != 0.0) kick_body(b, k, h, refresh_angular_velocity);
  }
}

void kick(Bodies& b, double h, int threads, bool refresh_angular_velocity, const BodySplit* split) {
  const std::size_t n = b.size();
  on_each_thread(threads, [&](const ThreadPart me) {
    kick_range(b, h, refresh_angular_velocity, part_begin(split, me, n), part_end(split, me, n));
  });
}

namespace {

// cos and sin of x. A DEM step turns a body by |x| << 0.05 rad; there a Taylor series is exact to round-off and
// far cheaper than libm's sincos (the fallback): the series to x^7 (sin) and x^8 (cos) drops terms of relative
// size x^8/9! < 1.1e-16. One tier for every angle below 0.05, not a shorter series for the smallest: the angles
// of grains in a moving sheet straddle any such split at random, and the mispredicted branch cost more than the
// terms it saved (docs/PERFORMANCE.md, session 11). Reciprocals are constants: a division by a literal is not
// turned into a product by the compiler.
inline void small_angle_cos_sin(double x, double& c, double& s) {
  constexpr double i6 = 1.0 / 6.0, i20 = 1.0 / 20.0, i42 = 1.0 / 42.0;
  constexpr double i12 = 1.0 / 12.0, i30 = 1.0 / 30.0, i56 = 1.0 / 56.0;
  const double x2 = x * x;
  if (std::abs(x) < 0.05) [[likely]] {
    s = x * (1.0 - x2 * i6 * (1.0 - x2 * i20 * (1.0 - x2 * i42)));
    c = 1.0 - 0.5 * x2 * (1.0 - x2 * i12 * (1.0 - x2 * i30 * (1.0 - x2 * i56)));
  } else {
    c = std::cos(x);
    s = std::sin(x);
  }
}

// q * (ch + sh e_k): the quaternion product with a turn about body axis k, written out (half the products).
template <int k>
inline Quat times_axis_turn(const Quat& q, double ch, double sh) {
  if constexpr (k == 0) return {q.w * ch - q.x * sh, q.x * ch + q.w * sh, q.y * ch + q.z * sh, q.z * ch - q.y * sh};
  if constexpr (k == 1) return {q.w * ch - q.y * sh, q.x * ch - q.z * sh, q.y * ch + q.w * sh, q.z * ch + q.x * sh};
  if constexpr (k == 2) return {q.w * ch - q.z * sh, q.x * ch + q.y * sh, q.y * ch - q.x * sh, q.z * ch + q.w * sh};
}

template <int k>
inline void free_rotor_turn(Quat& q, Vec3& L, const Vec3& inv_inertia, double tau) {
  // The body turns by phi about its axis k; the world angular momentum is unchanged, so its body-frame
  // components turn by -phi about the same axis. One cos/sin pair of phi/2 serves both (double-angle identities).
  double ch, sh;
  small_angle_cos_sin(L[k] * (0.5 * inv_inertia[k] * tau), ch, sh);  // one product on L's dependency chain
  const double c = ch * ch - sh * sh, s = 2.0 * sh * ch;
  constexpr int i = (k + 1) % 3, j = (k + 2) % 3;
  const double li = L[i], lj = L[j];
  L[i] = c * li + s * lj;
  L[j] = -s * li + c * lj;
  q = times_axis_turn<k>(q, ch, sh);
}

}  // namespace

void rotate_about_principal_axis(Quat& q, Vec3& L, const Vec3& inv_inertia, int k, double tau) {
  if (k == 0) free_rotor_turn<0>(q, L, inv_inertia, tau);
  else if (k == 1) free_rotor_turn<1>(q, L, inv_inertia, tau);
  else free_rotor_turn<2>(q, L, inv_inertia, tau);
}

namespace {

// The splitting R3(dt/2) R2(dt/2) R1(dt) R2(dt/2) R3(dt/2) of one body.
inline void split_free_rotation(Quat& q, Vec3& L, const Vec3& inv_i, double dt) {
  const double half = 0.5 * dt;
  free_rotor_turn<2>(q, L, inv_i, half);
  free_rotor_turn<1>(q, L, inv_i, half);
  free_rotor_turn<0>(q, L, inv_i, dt);
  free_rotor_turn<1>(q, L, inv_i, half);
  free_rotor_turn<2>(q, L, inv_i, half);
}

// The same for two bodies at once. Each turn depends on the last through L, so one body's splitting is a
// long chain of dependent products; written side by side, two bodies' chains run in parallel in the core.
inline void split_free_rotation(Quat& qa, Vec3& la, const Vec3& ia, Quat& qb, Vec3& lb, const Vec3& ib, double dt) {
  const double half = 0.5 * dt;
  free_rotor_turn<2>(qa, la, ia, half);
  free_rotor_turn<2>(qb, lb, ib, half);
  free_rotor_turn<1>(qa, la, ia, half);
  free_rotor_turn<1>(qb, lb, ib, half);
  free_rotor_turn<0>(qa, la, ia, dt);
  free_rotor_turn<0>(qb, lb, ib, dt);
  free_rotor_turn<1>(qa, la, ia, half);
  free_rotor_turn<1>(qb, lb, ib, half);
  free_rotor_turn<2>(qa, la, ia, half);
  free_rotor_turn<2>(qb, lb, ib, half);
}

// Isotropic inertia (a sphere; the first turn of a symmetric top): the free rotor turns exactly about omega,
// which is parallel to L, and L is unchanged in either frame; no splitting is needed. The turn by x = a |L|
// (a = dt / 2I) needs cos x and sin(x)/|L| = a sin(x)/x, both series in x^2 = a^2 |L|^2 (the tier of
// small_angle_cos_sin): no square root below |x| = 0.05. This is the quaternion of that turn, about L in
// whichever frame L is given.
inline Quat isotropic_turn(const Vec3& L, double inv_i, double dt) {
  const double a = 0.5 * inv_i * dt;
  const double x2 = a * a * norm2(L);
  double c, f;
  if (x2 < 0.0025) [[likely]] {
    constexpr double i6 = 1.0 / 6.0, i20 = 1.0 / 20.0, i42 = 1.0 / 42.0;
    constexpr double i12 = 1.0 / 12.0, i30 = 1.0 / 30.0, i56 = 1.0 / 56.0;
    f = a * (1.0 - x2 * i6 * (1.0 - x2 * i20 * (1.0 - x2 * i42)));
    c = 1.0 - 0.5 * x2 * (1.0 - x2 * i12 * (1.0 - x2 * i30 * (1.0 - x2 * i56)));
  } else {
    const double l = std::sqrt(norm2(L));
    double s;
    small_angle_cos_sin(a * l, c, s);
    f = s / l;
  }
  return {c, L.x * f, L.y * f, L.z * f};
}

// Symmetric top (I1 = I2: every composite grain; a sphere is the case I3 = I1): the free rotor has a
// closed-form flow (Goldstein, Classical Mechanics, §5.6). The body-frame angular velocity is L_body / I1 + Omega e3
// with Omega = L3 (1/I3 - 1/I1), and both parts are constant turns: R(t) = R_L(t) R0 R3(t), R_L a turn about the
// fixed world L by |L| t / I1 and R3 a turn about the body axis e3 by Omega t. In the world frame, where such a
// body carries L (Bodies), q(t) = (turn about L by |L| t / I1) q0 (turn about e3 by Omega t) with
// L3 = L . R(q0) e3, and L does not change. Exact (no splitting error), so symplectic and time-reversible; two
// turns instead of the splitting's five, and for a sphere (Omega = 0) the second is the identity exactly.
inline void symmetric_top_free_rotation(Quat& q, const Vec3& L, const Vec3& inv_i, double dt) {
  double ch, sh;  // half the turn about e3; independent of the turn about L, so both series run side by side
  small_angle_cos_sin(dot(L, body_z_axis(q)) * (0.5 * (inv_i.z - inv_i.x) * dt), ch, sh);
  q = times_axis_turn<2>(isotropic_turn(L, inv_i.x, dt) * q, ch, sh);
}

// Round-off drift of |q| is removed; each turn itself keeps |q| = 1 exactly. |q|^2 - 1 is of the order of
// round-off, so one Newton step for 1/|q|, (3 - |q|^2)/2, normalises to O((|q|^2 - 1)^2) without sqrt or division.
inline void renormalise(Quat& q) {
  const double f = 1.5 - 0.5 * (q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z);
  q = {q.w * f, q.x * f, q.y * f, q.z * f};
}

}  // namespace

void split_free_rotation_step(Quat& q, Vec3& L, const Vec3& inv_inertia, double dt) {
  split_free_rotation(q, L, inv_inertia, dt);
}

namespace {

// A batch of symmetric tops, or of spheres, L in the world frame, as rows of plain arrays, so that their
// closed-form turns run several bodies per instruction (SIMD): the same arithmetic as
// symmetric_top_free_rotation with its series always evaluated, no branch and no libm call (a sphere's turn
// about e3, by Omega = 0, is the identity and left out).
// Rows are filled up to a multiple of kLanes (the last body repeated), so that every body goes through the
// vector body of the loop and none through a scalar remainder, which could round differently: a body's turn
// then does not depend on where a batch or a thread's part starts. A body whose angles leave the series'
// range (`small` = 0) is turned again by the scalar path.
struct TopRows {
  static constexpr std::size_t kCapacity = 32, kLanes = kWideSimdLanes;
  std::size_t size = 0;
  std::uint32_t body[kCapacity];
  double qw[kCapacity], qx[kCapacity], qy[kCapacity], qz[kCapacity];
  double lx[kCapacity], ly[kCapacity], lz[kCapacity];
  double ia[kCapacity], ic[kCapacity];  // 1/I1 (= 1/I2) and 1/I3, 1/(kg m^2)
  // Results: the world angular velocity (rad/s), the world direction of the body axis, series in range.
  double wx[kCapacity], wy[kCapacity], wz[kCapacity], ax[kCapacity], ay[kCapacity], az[kCapacity];
  double small[kCapacity];
};

// Fills the rows up to a multiple of kLanes with copies of the last body (never stored); returns the row count.
std::size_t pad_rows(TopRows& r) {
  const std::size_t rows = (r.size + TopRows::kLanes - 1) / TopRows::kLanes * TopRows::kLanes;
  for (std::size_t k = r.size; k < rows; ++k) {
    r.qw[k] = r.qw[r.size - 1], r.qx[k] = r.qx[r.size - 1], r.qy[k] = r.qy[r.size - 1], r.qz[k] = r.qz[r.size - 1];
    r.lx[k] = r.lx[r.size - 1], r.ly[k] = r.ly[r.size - 1], r.lz[k] = r.lz[r.size - 1];
    r.ia[k] = r.ia[r.size - 1], r.ic[k] = r.ic[r.size - 1];
  }
  return rows;
}

// Inlined into the two compiled forms below (parallel/wide_simd.hpp). Isotropic: a batch of spheres (I1 = I2 =
// I3), which is turned about L alone (Omega = 0, the turn about e3 is the identity) and whose omega = L / I the
// drift stores itself; only q and the axis come out.
template <bool Isotropic>
[[gnu::always_inline]] inline void turn_tops_rows(TopRows& r, double dt) {
  constexpr double i6 = 1.0 / 6.0, i20 = 1.0 / 20.0, i42 = 1.0 / 42.0;
  constexpr double i12 = 1.0 / 12.0, i30 = 1.0 / 30.0, i56 = 1.0 / 56.0;
  const std::size_t rows = pad_rows(r);
  for (std::size_t k = 0; k < rows; ++k) {
    const double lx = r.lx[k], ly = r.ly[k], lz = r.lz[k], ia = r.ia[k];
    const Quat q0{r.qw[k], r.qx[k], r.qy[k], r.qz[k]};
    // Turn about L by |L| dt / I1: half-angle x, x^2 = a^2 |L|^2 (isotropic_turn).
    const double a = 0.5 * ia * dt;
    const double x2 = a * a * (lx * lx + ly * ly + lz * lz);
    const double f = a * (1.0 - x2 * i6 * (1.0 - x2 * i20 * (1.0 - x2 * i42)));
    const double c = 1.0 - 0.5 * x2 * (1.0 - x2 * i12 * (1.0 - x2 * i30 * (1.0 - x2 * i56)));
    if constexpr (Isotropic) {
      r.small[k] = x2 < 0.0025 ? 1.0 : 0.0;
      Quat q = Quat{c, lx * f, ly * f, lz * f} * q0;
      renormalise(q);
      const Vec3 axis = body_z_axis(q);
      r.qw[k] = q.w, r.qx[k] = q.x, r.qy[k] = q.y, r.qz[k] = q.z;
      r.ax[k] = axis.x, r.ay[k] = axis.y, r.az[k] = axis.z;
      continue;
    }
    const double ic = r.ic[k];
    // Turn about e3 by Omega dt, half-angle h (small_angle_cos_sin); L3 is conserved.
    const double l3 = dot(Vec3{lx, ly, lz}, body_z_axis(q0));
    const double h = l3 * (0.5 * (ic - ia) * dt);
    const double h2 = h * h;
    const double sh = h * (1.0 - h2 * i6 * (1.0 - h2 * i20 * (1.0 - h2 * i42)));
    const double ch = 1.0 - 0.5 * h2 * (1.0 - h2 * i12 * (1.0 - h2 * i30 * (1.0 - h2 * i56)));
    r.small[k] = static_cast<int>(x2 < 0.0025) & static_cast<int>(h2 < 0.0025) ? 1.0 : 0.0;  // no branch
    Quat q = times_axis_turn<2>(Quat{c, lx * f, ly * f, lz * f} * q0, ch, sh);
    renormalise(q);
    const Vec3 axis = body_z_axis(q);
    const double spin = (ic - ia) * l3;  // omega = L / I1 + L3 (1/I3 - 1/I1) axis
    r.qw[k] = q.w, r.qx[k] = q.x, r.qy[k] = q.y, r.qz[k] = q.z;
    r.wx[k] = ia * lx + spin * axis.x, r.wy[k] = ia * ly + spin * axis.y, r.wz[k] = ia * lz + spin * axis.z;
    r.ax[k] = axis.x, r.ay[k] = axis.y, r.az[k] = axis.z;
  }
}

// Flattened like the AVX-512 form, so that both see the same statements at any -O.
template <bool Isotropic>
[[gnu::flatten]] void turn_tops(TopRows& r, double dt) {
  turn_tops_rows<Isotropic>(r, dt);
}

#if SHEETFLOW_WIDE_SIMD
// 8 bodies per instruction, where wide_simd_available(); the same bits
// (WideSimd.TheAvx512FormsOfTheStepGiveTheBitsOfTheBuildsOwn).
template <bool Isotropic>
SHEETFLOW_AVX512_FORM void turn_tops_wide(TopRows& r, double dt) {
  turn_tops_rows<Isotropic>(r, dt);
}
#endif

template <bool Isotropic>
void turn_tops_in_form(bool wide, TopRows& r, double dt) {
#if SHEETFLOW_WIDE_SIMD
  if (wide) return turn_tops_wide<Isotropic>(r, dt);
#else
  (void)wide;
#endif
  turn_tops<Isotropic>(r, dt);
}

#if SHEETFLOW_WIDE_SIMD
// The drift of bodies [k, k + 8) before their turn, on their packed 3-vectors (parallel/wide_rows.hpp), if all
// eight are mobile spheres (I1 = I2 = I3, one ball) or all eight mobile symmetric tops, and all stay inside the
// box's periodic sides (no wrap): drift_part's branch for them on each lane (Kick: after the half kick by h), the
// eight queued for their turn in rows n .. n + 7 of `spheres` or `tops` (room for them is the caller's). Returns
// false, having changed nothing, otherwise.
template <bool Kick>
SHEETFLOW_AVX512_FORM bool drift_eight_wide(World& w, double h, double dt, std::size_t k, TopRows& spheres,
                                            TopRows& tops) {
  using namespace wide;
  auto& b = w.bodies;
  Row inv_mass, ix, iy, iz;
  if (!eight_mobile_tops(b, k, inv_mass, ix, iy, iz)) return false;
  const __m256i ball_count = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(&b.ball_count[k]));
  const unsigned sphere =
      _mm512_cmp_pd_mask(iz, ix, _CMP_EQ_OQ) & _mm256_cmpeq_epi32_mask(ball_count, _mm256_set1_epi32(1));
  if (sphere != 0u && sphere != 0xFFu) return false;
  Packed3 v = load_packed(&b.velocity[k]), L = load_packed(&b.angular_momentum[k]);
  if constexpr (Kick) {  // kick_eight_wide's operations
    v = v + load_packed(&b.force[k]) * spread(inv_mass * h);
    L = L + load_packed(&b.torque[k]) * h;
  } else {
    (void)h;
  }
  const Packed3 x = load_packed(&b.position[k]) + v * dt;
  Row px, py, pz;
  unpack(x, px, py, pz);
  const Box& box = w.box;  // Box::wrap's common case, lane by lane
  const unsigned inside = _mm512_cmp_pd_mask(px, Row{} + box.lo.x, _CMP_GE_OQ) &
                          _mm512_cmp_pd_mask(px, Row{} + box.hi.x, _CMP_LT_OQ) &
                          _mm512_cmp_pd_mask(py, Row{} + box.lo.y, _CMP_GE_OQ) &
                          _mm512_cmp_pd_mask(py, Row{} + box.hi.y, _CMP_LT_OQ);
  if (inside != 0xFFu) return false;
  store_packed(&b.position[k], x);
  if constexpr (Kick) store_packed(&b.velocity[k], v), store_packed(&b.angular_momentum[k], L);
  if (sphere != 0u) {
    // A sphere's one ball sits at its CM, and omega = L / I is known before the turn.
    const std::uint32_t* first = &b.first_ball[k];
    const __m256i balls = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(first));
    const __m256i in_order = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(first[0])),
                                              _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
    if (_mm256_cmpeq_epi32_mask(balls, in_order) == 0xFFu) {
      store_packed(&w.balls.position[first[0]], x);
    } else {
      for (std::size_t l = 0; l < 8; ++l) w.balls.position[first[l]] = b.position[k + l];
    }
    store_packed(&b.angular_velocity[k], spread(ix) * L);
  }
  TopRows& rows = sphere != 0u ? spheres : tops;
  const std::size_t n = rows.size;
  for (std::size_t l = 0; l < 8; ++l) rows.body[n + l] = static_cast<std::uint32_t>(k + l);
  Row qw, qx, qy, qz, lx, ly, lz;
  load_quats(&b.orientation[k], qw, qx, qy, qz);
  unpack(L, lx, ly, lz);
  store_row(rows.qw + n, qw), store_row(rows.qx + n, qx), store_row(rows.qy + n, qy), store_row(rows.qz + n, qz);
  store_row(rows.lx + n, lx), store_row(rows.ly + n, ly), store_row(rows.lz + n, lz);
  store_row(rows.ia + n, ix), store_row(rows.ic + n, iz);
  rows.size = n + 8;
  return true;
}

// The balls of eight consecutive tops [i, i + 8) with two balls each on their axis (offsets (0, 0, o_z)), in
// order from ball first_ball[i], at x + o_z axis (place_balls on each lane). Returns false, having changed
// nothing, for any other arrangement.
SHEETFLOW_WIDE_HELPER bool place_eight_ball_pairs(World& w, std::size_t i, wide::Row ax, wide::Row ay, wide::Row az) {
  using namespace wide;
  const auto& b = w.bodies;
  const std::uint32_t* first = &b.first_ball[i];
  const __m256i two = _mm256_set1_epi32(2);
  const __m256i in_order = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(first[0])),
                                            _mm256_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14));
  if ((_mm256_cmpeq_epi32_mask(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(&b.ball_count[i])), two) &
       _mm256_cmpeq_epi32_mask(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(first)), in_order)) != 0xFFu)
    return false;
  Row ox0, oy0, oz0, ox1, oy1, oz1;  // balls 0-7 and 8-15 of the sixteen
  unpack(load_packed(&w.balls.offset[first[0]]), ox0, oy0, oz0);
  unpack(load_packed(&w.balls.offset[first[0] + 8]), ox1, oy1, oz1);
  const Row zero{};
  if ((_mm512_cmp_pd_mask(ox0, zero, _CMP_EQ_OQ) & _mm512_cmp_pd_mask(oy0, zero, _CMP_EQ_OQ) &
       _mm512_cmp_pd_mask(ox1, zero, _CMP_EQ_OQ) & _mm512_cmp_pd_mask(oy1, zero, _CMP_EQ_OQ)) != 0xFFu)
    return false;
  const Row oz_a = __builtin_shufflevector(oz0, oz1, 0, 2, 4, 6, 8, 10, 12, 14);  // each body's first ball
  const Row oz_b = __builtin_shufflevector(oz0, oz1, 1, 3, 5, 7, 9, 11, 13, 15);
  Row px, py, pz;
  unpack(load_packed(&b.position[i]), px, py, pz);
  // place_balls chooses o_z axis or a rotation of the offset, so its product is not fused with the add.
  const Row xa = px + unfused_product(oz_a, ax), ya = py + unfused_product(oz_a, ay);
  const Row za = pz + unfused_product(oz_a, az);
  const Row xb = px + unfused_product(oz_b, ax), yb = py + unfused_product(oz_b, ay);
  const Row zb = pz + unfused_product(oz_b, az);
  store_packed(&w.balls.position[first[0]],
               pack(__builtin_shufflevector(xa, xb, 0, 8, 1, 9, 2, 10, 3, 11),
                    __builtin_shufflevector(ya, yb, 0, 8, 1, 9, 2, 10, 3, 11),
                    __builtin_shufflevector(za, zb, 0, 8, 1, 9, 2, 10, 3, 11)));
  store_packed(&w.balls.position[first[0] + 8],
               pack(__builtin_shufflevector(xa, xb, 4, 12, 5, 13, 6, 14, 7, 15),
                    __builtin_shufflevector(ya, yb, 4, 12, 5, 13, 6, 14, 7, 15),
                    __builtin_shufflevector(za, zb, 4, 12, 5, 13, 6, 14, 7, 15)));
  return true;
}

// What the turn of rows k .. k + 7 gives, into bodies body[k] .. body[k] + 7 (consecutive): q and the axis, and for
// tops (not Isotropic) omega and, where place_eight_ball_pairs takes them, the balls. Returns false if the tops'
// balls are left to place_balls (outside the AVX-512 form, whose fused products could differ from it).
template <bool Isotropic>
SHEETFLOW_AVX512_FORM bool store_eight_turns_wide(const TopRows& rows, std::size_t k, World& w) {
  using namespace wide;
  auto& b = w.bodies;
  const std::uint32_t i = rows.body[k];
  store_quats(&b.orientation[i], load_row(rows.qw + k), load_row(rows.qx + k), load_row(rows.qy + k),
              load_row(rows.qz + k));
  const Row ax = load_row(rows.ax + k), ay = load_row(rows.ay + k), az = load_row(rows.az + k);
  store_packed(&b.axis[i], pack(ax, ay, az));
  if constexpr (Isotropic) {
    return true;
  } else {
    store_packed(&b.angular_velocity[i], pack(load_row(rows.wx + k), load_row(rows.wy + k), load_row(rows.wz + k)));
    return place_eight_ball_pairs(w, i, ax, ay, az);
  }
}
#endif

// drift_range, each body first kicked by h if Kick (kick_and_drift_range).
// Positions are drifted at once; symmetric tops are turned a batch at a time (turn_tops), spheres in batches of
// their own, other bodies two at a time by the splitting. Each body's derived state is computed from its new
// state in registers: reading back what was just stored, in other widths, stalls the store-to-load forwarding.
template <bool Kick>
void drift_part(World& w, double h, double dt, std::size_t begin, std::size_t end) {
  auto& b = w.bodies;
  constexpr std::size_t none = static_cast<std::size_t>(-1);
  std::size_t waiting = none;  // an anisotropic body whose rotation waits for a partner
  Quat waiting_q;
  Vec3 waiting_l;
  const auto finish = [&](std::size_t k, Quat q, const Vec3& l) {
    renormalise(q);
    b.orientation[k] = q;
    b.angular_momentum[k] = l;
    set_derived_state(w, k, b.position[k], q, l);
  };
  TopRows tops, spheres;
  const bool wide = wide_simd_available();
  // A body whose angles leave the series' range (`small` = 0) is turned again by the scalar path with libm, from
  // the state before the turn.
  const auto turn_again = [&](std::uint32_t i) {
    Quat q = b.orientation[i];
    symmetric_top_free_rotation(q, b.angular_momentum[i], b.inv_inertia[i], dt);
    finish(i, q, b.angular_momentum[i]);
  };
  // Turns the queued rows and stores what they give: q, omega and the axis of a top, and its balls; q and the
  // axis of a sphere (isotropic: std::true_type), whose omega and ball the loop below has stored already.
  const auto flush = [&](TopRows& rows, auto isotropic) {
    if (rows.size == 0) return;
    turn_tops_in_form<decltype(isotropic)::value>(wide, rows, dt);
    for (std::size_t k = 0; k < rows.size; ++k) {
      const std::uint32_t i = rows.body[k];
#if SHEETFLOW_WIDE_SIMD
      // Eight consecutive bodies, all turned by the series: stored at once.
      if (wide && k + 8 <= rows.size && rows.body[k + 7] == i + 7 &&
          std::all_of(rows.small + k, rows.small + k + 8, [](double s) { return s != 0.0; })) {
        if (!store_eight_turns_wide<decltype(isotropic)::value>(rows, k, w)) {
          for (std::size_t l = k; l < k + 8; ++l)
            place_balls(w, rows.body[l], b.position[rows.body[l]], Quat{rows.qw[l], rows.qx[l], rows.qy[l], rows.qz[l]},
                        Vec3{rows.ax[l], rows.ay[l], rows.az[l]});
        }
        k += 7;
        continue;
      }
#endif
      if (rows.small[k] == 0.0) {
        turn_again(i);
        continue;
      }
      const Quat q{rows.qw[k], rows.qx[k], rows.qy[k], rows.qz[k]};
      const Vec3 axis{rows.ax[k], rows.ay[k], rows.az[k]};
      b.orientation[i] = q;  // L (world frame) is unchanged by the free turn
      b.axis[i] = axis;
      if constexpr (!decltype(isotropic)::value) {
        b.angular_velocity[i] = {rows.wx[k], rows.wy[k], rows.wz[k]};
        place_balls(w, i, b.position[i], q, axis);
      }
    }
    rows.size = 0;
  };
  const auto queue = [](TopRows& rows, std::size_t i, const Quat& q, const Vec3& l, const Vec3& inv_i) {
    const std::size_t k = rows.size++;
    rows.body[k] = static_cast<std::uint32_t>(i);
    rows.qw[k] = q.w, rows.qx[k] = q.x, rows.qy[k] = q.y, rows.qz[k] = q.z;
    rows.lx[k] = l.x, rows.ly[k] = l.y, rows.lz[k] = l.z;
    rows.ia[k] = inv_i.x, rows.ic[k] = inv_i.z;
    return rows.size == TopRows::kCapacity;
  };
  std::size_t next_eight = begin;  // where eight bodies at once are tried next (in steps of eight)
  for (std::size_t i = begin; i < end; ++i) {
#if SHEETFLOW_WIDE_SIMD
    if (wide && i == next_eight && i + 8 <= end) {
      if (spheres.size + 8 > TopRows::kCapacity) flush(spheres, std::true_type{});
      if (tops.size + 8 > TopRows::kCapacity) flush(tops, std::false_type{});
      next_eight = i + 8;
      if (drift_eight_wide<Kick>(w, h, dt, i, spheres, tops)) {
        if (spheres.size == TopRows::kCapacity) flush(spheres, std::true_type{});  // as queue() would
        if (tops.size == TopRows::kCapacity) flush(tops, std::false_type{});
        i += 7;
        continue;
      }
    }
#endif
    if (b.inv_mass[i] == 0.0) continue;
    if constexpr (Kick) kick_body(b, i, h, false);
    const Vec3 x = b.position[i] = w.box.wrap(b.position[i] + b.velocity[i] * dt);
    const Vec3& inv_i = b.inv_inertia[i];
    const Vec3& l = b.angular_momentum[i];
    if (has_axisymmetric_inertia(inv_i) && inv_i.z == inv_i.x && b.ball_count[i] == 1) {
      // A sphere: its one ball sits at the CM (add_body), and the free turn keeps L, so omega = L / I
      // (top_angular_velocity) and the ball's centre are known before the turn.
      b.angular_velocity[i] = inv_i.x * l;
      w.balls.position[b.first_ball[i]] = x;
      if (queue(spheres, i, b.orientation[i], l, inv_i)) flush(spheres, std::true_type{});
      continue;
    }
    if (has_axisymmetric_inertia(inv_i)) {
      if (queue(tops, i, b.orientation[i], l, inv_i)) flush(tops, std::false_type{});
      continue;
    }
    Quat q = b.orientation[i];
    Vec3 lb = l;
    if (waiting == none) {
      waiting = i, waiting_q = q, waiting_l = lb;
    } else {
      split_free_rotation(waiting_q, waiting_l, b.inv_inertia[waiting], q, lb, inv_i, dt);
      finish(waiting, waiting_q, waiting_l);
      finish(i, q, lb);
      waiting = none;
    }
  }
  flush(tops, std::false_type{});
  flush(spheres, std::true_type{});
  if (waiting != none) {
    split_free_rotation(waiting_q, waiting_l, b.inv_inertia[waiting], dt);
    finish(waiting, waiting_q, waiting_l);
  }
}

}  // namespace

void drift_range(World& w, double dt, std::size_t begin, std::size_t end) { drift_part<false>(w, 0.0, dt, begin, end); }

void kick_and_drift_range(World& w, double h, double dt, std::size_t begin, std::size_t end) {
  // One pass where eight bodies are taken at once (the AVX-512 form): each body's state read once. Otherwise two:
  // one body's kick and drift in one pass were measured slower (one long dependency chain) or no faster
  // (docs/PERFORMANCE.md, sessions 3 and 24). Each body is kicked and drifted on its own either way.
  if (wide_simd_available()) return drift_part<true>(w, h, dt, begin, end);
  kick_range(w.bodies, h, false, begin, end);
  drift_range(w, dt, begin, end);
}

void kick_and_drift(World& w, double h, double dt, int threads, const BodySplit* split) {
  const std::size_t n = w.bodies.size();
  on_each_thread(threads, [&](const ThreadPart me) {
    kick_and_drift_range(w, h, dt, part_begin(split, me, n), part_end(split, me, n));
  });
}

void drift(World& w, double dt, int threads, const BodySplit* split) {
  // Every body drifts on its own (the pairing above only interleaves arithmetic), so the result is the
  // same for any thread count and split, bit for bit.
  const std::size_t n = w.bodies.size();
  on_each_thread(threads,
                 [&](const ThreadPart me) { drift_range(w, dt, part_begin(split, me, n), part_end(split, me, n)); });
}

}  // namespace sheetflow
