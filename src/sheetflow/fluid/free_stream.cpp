// U∞(t) and G(t) = dU∞/dt for the sine, the half-sine pulse, a piecewise-linear series and a steady gradient.
#include "sheetflow/fluid/free_stream.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace sheetflow {

namespace {

constexpr double pi = std::numbers::pi;

[[noreturn]] void refuse(const std::string& forcing, const std::string& name, double value, const std::string& what) {
  std::ostringstream m;
  m.precision(9);
  m << "free stream (" << forcing << "): " << name << " = " << value << " " << what;
  throw std::invalid_argument(m.str());
}

void require_finite(double value, const char* forcing, const char* name) {
  if (!std::isfinite(value)) refuse(forcing, name, value, "is not a finite number");
}

void require_positive(double value, const char* forcing, const char* name, const char* unit) {
  if (!(std::isfinite(value) && value > 0.0)) {
    refuse(forcing, name, value, std::string("is not a positive finite number; give it in ") + unit);
  }
}

std::string indexed(const char* name, std::size_t i) {
  std::ostringstream m;
  m << name << '[' << i << ']';
  return m.str();
}

}  // namespace

FreeStream FreeStream::sine(double amplitude_m_per_s, double period_s, double phase_rad) {
  require_finite(amplitude_m_per_s, "sine", "amplitude_m_per_s");
  require_positive(period_s, "sine", "period_s", "seconds");
  require_finite(phase_rad, "sine", "phase_rad");
  return FreeStream(Sine{amplitude_m_per_s, 2.0 * pi / period_s, phase_rad});
}

FreeStream FreeStream::half_sine_pulse(double amplitude_m_per_s, double duration_s) {
  require_finite(amplitude_m_per_s, "half_sine_pulse", "amplitude_m_per_s");
  require_positive(duration_s, "half_sine_pulse", "duration_s", "seconds (the pulse length, half a sine period)");
  return FreeStream(HalfSinePulse{amplitude_m_per_s, duration_s});
}

FreeStream FreeStream::half_sine_pulses(double amplitude_m_per_s, double duration_s, double repeat_s) {
  FreeStream f = half_sine_pulse(amplitude_m_per_s, duration_s);
  if (!(std::isfinite(repeat_s) && repeat_s >= duration_s))
    refuse("half_sine_pulse", "repeat_s", repeat_s, "is shorter than the pulse; give the wave period (>= the pulse length)");
  std::get<HalfSinePulse>(f.shape_).repeat = repeat_s;
  return f;
}

FreeStream FreeStream::starting_at(double start_s) const {
  if (!std::isfinite(start_s)) refuse("start", "start_s", start_s, "is not a finite number");
  FreeStream f = *this;
  f.start_s_ = start_s;
  return f;
}

double FreeStream::velocity_m_per_s(double t) const { return t < start_s_ ? 0.0 : local_velocity(t - start_s_); }

double FreeStream::acceleration_m_per_s2(double t) const {
  return t < start_s_ ? 0.0 : local_acceleration(t - start_s_);
}

FreeStream FreeStream::series(std::vector<double> time_s, std::vector<double> velocity_m_per_s) {
  if (time_s.size() != velocity_m_per_s.size()) {
    throw std::invalid_argument("free stream (series): " + std::to_string(time_s.size()) + " times but " +
                                std::to_string(velocity_m_per_s.size()) + " velocities; give one velocity per time");
  }
  if (time_s.size() < 2) {
    throw std::invalid_argument("free stream (series): " + std::to_string(time_s.size()) +
                                " point(s); give at least two (time, velocity) points");
  }
  for (std::size_t i = 0; i < time_s.size(); ++i) {
    if (!std::isfinite(time_s[i])) refuse("series", indexed("time_s", i), time_s[i], "is not a finite number");
    if (!std::isfinite(velocity_m_per_s[i])) {
      refuse("series", indexed("velocity_m_per_s", i), velocity_m_per_s[i], "is not a finite number");
    }
    if (i > 0 && !(time_s[i] > time_s[i - 1])) {
      std::ostringstream what;
      what.precision(9);
      what << "does not exceed " << indexed("time_s", i - 1) << " = " << time_s[i - 1]
           << "; times must be strictly increasing";
      refuse("series", indexed("time_s", i), time_s[i], what.str());
    }
  }
  return FreeStream(Series{std::move(time_s), std::move(velocity_m_per_s)});
}

FreeStream FreeStream::steady(double acceleration_m_per_s2) {
  require_finite(acceleration_m_per_s2, "steady", "acceleration_m_per_s2");
  return FreeStream(Steady{acceleration_m_per_s2});
}

std::size_t FreeStream::Series::segment(double t) const {
  return static_cast<std::size_t>(std::upper_bound(time.begin(), time.end(), t) - time.begin()) - 1;
}

double FreeStream::local_velocity(double t) const {
  struct {
    double t;
    double operator()(const Sine& s) const { return s.amplitude * std::sin(s.angular_frequency * t + s.phase); }
    double operator()(const HalfSinePulse& p) const {
      const double tp = p.phase_time(t);
      return tp >= 0.0 && tp < p.duration ? p.amplitude * std::sin(pi * tp / p.duration) : 0.0;
    }
    double operator()(const Series& s) const {
      if (t <= s.time.front()) return s.velocity.front();
      if (t >= s.time.back()) return s.velocity.back();
      const std::size_t i = s.segment(t);
      const double w = (t - s.time[i]) / (s.time[i + 1] - s.time[i]);
      return (1.0 - w) * s.velocity[i] + w * s.velocity[i + 1];
    }
    double operator()(const Steady& s) const { return s.acceleration * t; }
  } at{t};
  return std::visit(at, shape_);
}

double FreeStream::local_acceleration(double t) const {
  struct {
    double t;
    double operator()(const Sine& s) const {
      return s.amplitude * s.angular_frequency * std::cos(s.angular_frequency * t + s.phase);
    }
    double operator()(const HalfSinePulse& p) const {
      const double tp = p.phase_time(t);
      return tp >= 0.0 && tp < p.duration ? p.amplitude * pi / p.duration * std::cos(pi * tp / p.duration) : 0.0;
    }
    double operator()(const Series& s) const {
      if (t < s.time.front() || t >= s.time.back()) return 0.0;
      const std::size_t i = s.segment(t);
      return (s.velocity[i + 1] - s.velocity[i]) / (s.time[i + 1] - s.time[i]);
    }
    double operator()(const Steady& s) const { return s.acceleration; }
  } at{t};
  return std::visit(at, shape_);
}

double FreeStream::mean_acceleration_m_per_s2(double t0_s, double t1_s) const {
  if (!(t1_s > t0_s)) {
    std::ostringstream m;
    m.precision(17);
    m << "free stream: the mean acceleration over [" << t0_s << ", " << t1_s << "] s needs the end after the start";
    throw std::invalid_argument(m.str());
  }
  return (velocity_m_per_s(t1_s) - velocity_m_per_s(t0_s)) / (t1_s - t0_s);
}

}  // namespace sheetflow
