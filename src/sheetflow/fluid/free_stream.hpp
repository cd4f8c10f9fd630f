// The forcing of the wave-bottom boundary layer (SPEC §4): the free-stream velocity U∞(t) and the acceleration
// G(t) = dU∞/dt = −(1/ρ) ∂p/∂x of the uniform pressure gradient that drives the fluid and the grains.
#pragma once

#include <cmath>
#include <cstddef>
#include <utility>
#include <variant>
#include <vector>

namespace sheetflow {

class FreeStream {
 public:
  // U∞ = U sin(ωt + φ), ω = 2π/T; the paper's forcing F ∝ cos ωt is phase 0.
  static FreeStream sine(double amplitude_m_per_s, double period_s, double phase_rad = 0.0);
  // U∞ = U sin(π t / T_p) for 0 ≤ t < T_p (T_p the pulse duration, half a period of the sine), then rest;
  // U∞ = 0 before t = 0. G = (Uπ/T_p) cos(π t/T_p) on the same interval, 0 outside it (it jumps at 0 and T_p).
  static FreeStream half_sine_pulse(double amplitude_m_per_s, double duration_s);
  // The pulse repeated every repeat_s (> duration_s): each period a half sine, then rest until the next.
  static FreeStream half_sine_pulses(double amplitude_m_per_s, double duration_s, double repeat_s);
  // U∞ piecewise linear through (t_i, U_i), times strictly increasing, at least two points, all finite. G is
  // the slope of the segment [t_i, t_{i+1}) holding t; before t_0 and from t_last on, U∞ is held at the end
  // value and G = 0.
  static FreeStream series(std::vector<double> time_s, std::vector<double> velocity_m_per_s);
  // A constant pressure gradient G (a channel flow, for the log-profile check). No free stream bounds it:
  // U∞ = G t, the velocity that gradient gives a frictionless fluid from rest, so dU∞/dt = G still holds.
  // Meant for a stress-free top; a free-stream top would be dragged at G t.
  static FreeStream steady(double acceleration_m_per_s2);

  // The same forcing started at start_s: still (U∞ = 0, G = 0) before it, f(t − start_s) after (a bed
  // settles in still water first).
  FreeStream starting_at(double start_s) const;
  double start_s() const { return start_s_; }

  double velocity_m_per_s(double t_s) const;
  double acceleration_m_per_s2(double t_s) const;
  // (U∞(t1) − U∞(t0)) / (t1 − t0), t1 > t0: the mean of G over a step, the impulse that keeps the
  // frictionless fluid exactly on U∞ whatever the step. Throws std::invalid_argument if t1 ≤ t0.
  double mean_acceleration_m_per_s2(double t0_s, double t1_s) const;

 private:
  struct Sine {
    double amplitude, angular_frequency, phase;
  };
  struct HalfSinePulse {
    double amplitude, duration;
    double repeat = 0.0;  // 0: once
    double phase_time(double t) const { return repeat > 0.0 && t >= 0.0 ? std::fmod(t, repeat) : t; }
  };
  struct Series {
    std::vector<double> time, velocity;
    std::size_t segment(double t) const;  // i with t_i ≤ t < t_{i+1}, for t_0 ≤ t < t_last
  };
  struct Steady {
    double acceleration;
  };
  using Shape = std::variant<Sine, HalfSinePulse, Series, Steady>;

  // Built in place: moving a whole variant trips GCC 12's -Wmaybe-uninitialized under the sanitizers.
  template <class Alternative>
  explicit FreeStream(Alternative a) : shape_(std::in_place_type<Alternative>, std::move(a)) {}
  double local_velocity(double t) const;
  double local_acceleration(double t) const;

  Shape shape_;
  double start_s_ = 0.0;
};

}  // namespace sheetflow
