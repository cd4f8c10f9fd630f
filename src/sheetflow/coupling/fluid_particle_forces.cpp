// Fluid-grain momentum exchange, paper eq. 2.9 (SPEC §5).
#include "sheetflow/coupling/fluid_particle_forces.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "sheetflow/coupling/drag_law.hpp"
#include "sheetflow/parallel/thread_part.hpp"
#include "sheetflow/parallel/wide_rows.hpp"
#include "sheetflow/parallel/wide_simd.hpp"

namespace sheetflow {
namespace {

// Body i's CM slab and drag factor β (kg/s) from its slip against that slab's u at the start of the step; a body
// above the column (z >= top) has the top slab's u and no concentration correction. The slip speed written out
// with mul_add, in the pattern the compiler had fused, so that the eight-at-a-time form below gives the same
// bits in every build.
void slab_and_drag(const Bodies& b, const GrainDrag* drag, const double* u, const double* correction, double dz,
                   std::size_t n, double top, std::size_t i, std::size_t* slab, double* beta) {
  const double z = b.position[i].z;
  const std::size_t k = slab_of(z, dz, n);
  const Vec3 v = b.velocity[i];
  const double sx = u[k] - v.x, sy = 0.0 - v.y, sz = 0.0 - v.z;
  slab[i] = k;
  beta[i] = drag[i].factor(std::sqrt(mul_add(sz, sz, mul_add(sx, sx, sy * sy))), z >= top ? 1.0 : correction[k]);
}

#if SHEETFLOW_WIDE_SIMD
static_assert(sizeof(GrainDrag) == 3 * sizeof(double), "three constants a body, read as packed 3-vectors");

// slab_and_drag of bodies [i0, i0 + 8 m) in the AVX-512 form, eight at a time, for as many whole eights as
// [i0, i1) holds; returns where it stopped. Each lane does slab_and_drag's operations (slab_of: 0 unless z > 0,
// else floor(z / dz) up to n - 1), so the same bits (WideSimd tests).
SHEETFLOW_AVX512_FORM std::size_t slabs_and_drag_wide(const Bodies& b, const GrainDrag* drag, const double* u,
                                                      const double* correction, double dz, std::size_t n, double top,
                                                      std::size_t i0, std::size_t i1, std::size_t* slab, double* beta) {
  using wide::Row;
  const Row zero{}, one = Row{} + 1.0, last = Row{} + static_cast<double>(n - 1),
                    slabs = Row{} + static_cast<double>(n);
  const Row dz_row = Row{} + dz, top_row = Row{} + top;
  std::size_t i = i0;
  for (; i + 8 <= i1; i += 8) {
    Row px, py, pz, vx, vy, vz, stokes, intermediate, quadratic;
    wide::unpack(wide::load_packed(&b.position[i]), px, py, pz);
    wide::unpack(wide::load_packed(&b.velocity[i]), vx, vy, vz);
    wide::Packed3 constants;
    std::memcpy(constants.r, &drag[i].stokes, sizeof constants.r);
    wide::unpack(constants, stokes, intermediate, quadratic);
    const Row below = _mm512_maskz_roundscale_pd(0xFF, pz / dz_row, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
    Row k = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(below, slabs, _CMP_GE_OQ), below, last);
    k = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(pz, zero, _CMP_GT_OQ), zero, k);
    const __m512i slab_index = _mm512_cvttpd_epi64(k);
    const Row u_k = _mm512_mask_i64gather_pd(zero, 0xFF, slab_index, u, 8);
    const Row c_k = _mm512_mask_blend_pd(_mm512_cmp_pd_mask(pz, top_row, _CMP_GE_OQ),
                                         _mm512_mask_i64gather_pd(zero, 0xFF, slab_index, correction, 8), one);
    const Row sx = u_k - vx, sy = zero - vy, sz = zero - vz;
    const Row speed =
        _mm512_maskz_sqrt_pd(0xFF, wide::mul_add(sz, sz, wide::mul_add(sx, sx, wide::unfused_product(sy, sy))));
    const Row factor =
        wide::mul_add(speed, quadratic, wide::mul_add(intermediate, _mm512_maskz_sqrt_pd(0xFF, speed), stokes));
    _mm512_storeu_si512(slab + i, slab_index);
    wide::store_row(beta + i, wide::unfused_product(c_k, factor));
  }
  return i;
}
#endif

// slab_and_drag of bodies [i0, i1), eight at a time where the processor has AVX-512.
void slabs_and_drag(const Bodies& b, const GrainDrag* drag, const double* u, const double* correction, double dz,
                    std::size_t n, double top, std::size_t i0, std::size_t i1, std::size_t* slab, double* beta) {
  std::size_t i = i0;
#if SHEETFLOW_WIDE_SIMD
  if (wide_simd_available()) i = slabs_and_drag_wide(b, drag, u, correction, dz, n, top, i0, i1, slab, beta);
#endif
  for (; i < i1; ++i) slab_and_drag(b, drag, u, correction, dz, n, top, i, slab, beta);
}

}  // namespace

FluidCoupling::FluidCoupling(FluidColumn column, FreeStream free_stream, const CouplingSettings& s)
    : column_(std::move(column)), free_stream_(std::move(free_stream)), s_(s) {
  if (!(s_.added_mass_coefficient >= 0.0))
    throw std::invalid_argument("added_mass_coefficient must be >= 0 (0.5 for spheres)");
  if (!(s_.concentration_cap > 0.0 && s_.concentration_cap < 0.79))
    throw std::invalid_argument(
        "concentration_cap must be in (0, 0.79): c* = (1 - c - c^2/3)^(-5/2) diverges at 0.791");
  const std::size_t n = column_.slabs();
  raw_c_.assign(n, 0.0);
  source_.assign(n, 0.0);
  inertia_.assign(n, 0.0);
  correction_.assign(n, 1.0);
  drag_.assign(n, 0.0);
  dudt_.assign(n, 0.0);
  previous_u_.assign(n, 0.0);
}

void FluidCoupling::attach(World& w) {
  const double rho = column_.settings().density_kg_per_m3;
  Bodies& b = w.bodies;
  d_n_.resize(b.size());
  for (std::size_t i = 0; i < b.size(); ++i) {
    d_n_[i] = std::cbrt(6.0 * b.volume[i] / std::numbers::pi);
    if (!b.frozen(i)) b.inv_mass[i] = 1.0 / (b.mass[i] + s_.added_mass_coefficient * rho * b.volume[i]);
  }
  derive_drag_constants();
}

void FluidCoupling::derive_drag_constants() {
  const double rho = column_.settings().density_kg_per_m3;
  const double nu = column_.settings().kinematic_viscosity_m2_per_s;
  drag_of_.resize(d_n_.size());
  for (std::size_t i = 0; i < d_n_.size(); ++i) drag_of_[i] = GrainDrag(d_n_[i], rho, nu);
}

void FluidCoupling::exchange(World& w, double t, double dt, int threads, const BodySplit* split) {
  prepare_exchange(w, t, dt, threads);
  on_each_thread(threads, [&](const ThreadPart me) {
    concentration_part(w, me, split);
#pragma omp barrier
#pragma omp single
    sum_concentration();
    forces_part(w, t, dt, me, split);
  });
  finish_exchange(w);
}

void FluidCoupling::prepare_exchange(World& w, double t, double dt, int threads) {
  Bodies& b = w.bodies;
  if (d_n_.size() != b.size()) throw std::logic_error("FluidCoupling::exchange before attach");
  const std::size_t n = column_.slabs();
  pressure_gradient_ =
      dt > 0.0 ? free_stream_.mean_acceleration_m_per_s2(t - dt, t) : free_stream_.acceleration_m_per_s2(t);
  beta_.resize(b.size());
  slab_.resize(b.size());
  // Each thread sums its contiguous part of the bodies into its own slab sums; the parts are then added in
  // thread order, so a run repeats bit for bit for a given thread count (one thread: the plain sum).
  parts_ = static_cast<std::size_t>(std::max(threads, 1));
  part_c_.assign(parts_ * n, 0.0);
  part_source_.assign(parts_ * n, 0.0);
  part_inertia_.assign(parts_ * n, 0.0);
  part_drag_.assign(parts_ * n, 0.0);
  part_fixed_x_.assign(parts_, 0.0);
  if (s_.velocity_at_grain == FluidVelocityAtGrain::interpolated) {
    upper_weight_.resize(b.size());
    part_inertia_up_.assign(parts_ * n, 0.0);
    part_drag_up_.assign(parts_ * n, 0.0);
    inertia_up_.assign(n, 0.0);  // entry k: slabs k and k + 1; the last stays 0
    drag_up_.assign(n, 0.0);
  }
  bad_body_.assign(parts_, b.size());
  failure_ = nullptr;
}

void FluidCoupling::concentration_part(const World& w, const ThreadPart& me, const BodySplit* split) {
  const std::size_t n = column_.slabs(), nb = w.bodies.size();
  add_slab_concentration(w, column_.dz(), s_.rule, part_begin(split, me, nb), part_end(split, me, nb),
                         std::span<double>(part_c_.data() + me.index * n, n));
}

void FluidCoupling::sum_concentration() {
  const std::size_t n = column_.slabs();
  auto c = column_.concentration();
  sum_parts(raw_c_, part_c_);
  for (std::size_t k = 0; k < n; ++k) {
    c[k] = std::min(raw_c_[k], s_.concentration_cap);
    correction_[k] = concentration_correction(c[k]);
  }
}

void FluidCoupling::sum_parts(std::vector<double>& into, const std::vector<double>& part) const {
  const std::size_t n = into.size();
  std::fill(into.begin(), into.end(), 0.0);
  for (std::size_t p = 0; p < parts_; ++p)
    for (std::size_t k = 0; k < n; ++k) into[k] += part[p * n + k];
}

bool FluidCoupling::forces_part(World& w, double t, double dt, const ThreadPart& me, const BodySplit* split) {
  Bodies& b = w.bodies;
  const std::size_t n = column_.slabs();
  const double dz = column_.dz();
  const double rho = column_.settings().density_kg_per_m3;
  const double cm = s_.added_mass_coefficient;
  const double inv_area = 1.0 / w.box.plan_area();
  const bool interpolate = s_.velocity_at_grain == FluidVelocityAtGrain::interpolated;
  auto u = column_.velocity();
  const double top = column_.height_m();
  // Pass 1: buoyancy and pressure gradient on the grains; drag factors from the slip at the start of the
  // step; and each slab's implicit terms. For a grain of effective mass M = m + α (α = ρ V c_m, φ = m/M)
  // feeling the other x forces F, the fluid receives −φ [β (u' − u_s) + α ∂u/∂t'] + (α/M) F once the grain's
  // own added-mass acceleration is eliminated (eq. 2.9 solved for du_s/dt).
  const auto first_pass = [&](std::size_t i0, std::size_t i1, double* source, double* inertia, double* drag,
                              double* inertia_up, double* drag_up) {
    if (interpolate) return first_pass_interpolated(w, i0, i1, source, inertia, drag, inertia_up, drag_up);
    slabs_and_drag(b, drag_of_.data(), u.data(), correction_.data(), dz, n, top, i0, i1, slab_.data(), beta_.data());
    for (std::size_t i = i0; i < i1; ++i) {
      const std::size_t k = slab_[i];
      // A grain above the column (while a bed dropped from higher up settles) is in water that the column
      // does not model: it feels buoyancy, the pressure gradient, and dilute drag and added mass against the
      // top slab's flow, and adds nothing to the column's concentration or momentum (docs/MODEL.md).
      const bool above = b.position[i].z >= top;
      const double beta = beta_[i];
      const double alpha = rho * b.volume[i] * cm;
      if (above && !b.frozen(i)) {
        b.force[i] += Vec3{rho * b.volume[i] * pressure_gradient_, 0.0, 0.0} - w.gravity * (rho * b.volume[i]);
        continue;
      }
      if (b.frozen(i)) {
        inertia[k] += alpha * inv_area;
        drag[k] += beta * inv_area;
        continue;
      }
      b.force[i] += Vec3{rho * b.volume[i] * pressure_gradient_, 0.0, 0.0} - w.gravity * (rho * b.volume[i]);
      const double phi = b.mass[i] * b.inv_mass[i];
      inertia[k] += phi * alpha * inv_area;
      drag[k] += phi * beta * inv_area;
      source[k] += (phi * beta * b.velocity[i].x + alpha * b.inv_mass[i] * b.force[i].x) * inv_area;
    }
  };
  // Pass 2: drag at the new fluid velocity and the added mass of its acceleration.
  const auto second_pass = [&](std::size_t i0, std::size_t i1, double& fixed_x, std::size_t& bad) {
    if (interpolate) return second_pass_interpolated(w, i0, i1, fixed_x, bad);
    for (std::size_t i = i0; i < i1; ++i) {
      const std::size_t k = slab_[i];
      const double alpha = rho * b.volume[i] * cm;
      const Vec3 slip = Vec3{u[k], 0.0, 0.0} - b.velocity[i];
      if (b.frozen(i)) {
        fixed_x += beta_[i] * slip.x + alpha * dudt_[k];
        continue;
      }
      b.force[i] += slip * beta_[i] + Vec3{alpha * dudt_[k], 0.0, 0.0};
      if (!std::isfinite(b.force[i].x) && bad == b.size()) bad = i;
    }
  };
  const std::size_t i0 = part_begin(split, me, b.size()), i1 = part_end(split, me, b.size()), off = me.index * n;
  first_pass(i0, i1, part_source_.data() + off, part_inertia_.data() + off, part_drag_.data() + off,
             interpolate ? part_inertia_up_.data() + off : nullptr, interpolate ? part_drag_up_.data() + off : nullptr);
#pragma omp barrier
#pragma omp single
  {
    sum_parts(source_, part_source_);
    sum_parts(inertia_, part_inertia_);
    sum_parts(drag_, part_drag_);
    if (interpolate) {
      sum_parts(inertia_up_, part_inertia_up_);
      sum_parts(drag_up_, part_drag_up_);
    }
    if (dt > 0.0) {
      std::copy(u.begin(), u.end(), previous_u_.begin());
      try {  // an exception must not leave the parallel region: kept and thrown by finish_exchange
        if (interpolate)
          column_.advance(dt, pressure_gradient_, source_, free_stream_.velocity_m_per_s(t), inertia_, drag_,
                          std::span(inertia_up_).first(n - 1), std::span(drag_up_).first(n - 1));
        else
          column_.advance(dt, pressure_gradient_, source_, free_stream_.velocity_m_per_s(t), inertia_, drag_);
      } catch (...) {
        failure_ = std::current_exception();
      }
      for (std::size_t k = 0; k < n; ++k) dudt_[k] = (u[k] - previous_u_[k]) / dt;
    }
  }  // the implicit barrier of `single`: every thread sees the new u and du/dt
  if (failure_) return false;
  second_pass(i0, i1, part_fixed_x_[me.index], bad_body_[me.index]);
  return bad_body_[me.index] == b.size();
}

void FluidCoupling::finish_exchange(const World& w) {
  if (failure_) std::rethrow_exception(std::exchange(failure_, nullptr));
  fixed_force_x_ = 0.0;
  for (std::size_t p = 0; p < parts_; ++p) fixed_force_x_ += part_fixed_x_[p];
  const Bodies& b = w.bodies;
  auto u = column_.velocity();
  for (const std::size_t i : bad_body_) {
    if (i == b.size()) continue;
    const std::size_t k = slab_[i];
    std::ostringstream m;
    m << "body " << i << " at z = " << b.position[i].z << " m: non-finite fluid force on the grain (slab " << k
      << ", u = " << u[k] << " m/s, du/dt = " << dudt_[k]
      << " m/s^2); lower the time step (time.steps_per_contact) or check the grain and fluid settings";
    throw std::runtime_error(m.str());
  }
}

}  // namespace sheetflow
