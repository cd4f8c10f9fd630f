// Shows that the forcing's G is the derivative of its U∞ for every kind (SPEC §4), that the pulse rests after
// T_p and the series holds its ends, that the step-mean G carries the frictionless fluid exactly along U∞,
// and that bad input is refused naming the argument.
#include "sheetflow/fluid/free_stream.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

namespace sheetflow {
namespace {

constexpr double pi = std::numbers::pi;

// Central difference of U∞ (error ~ h² U''' / 6).
double numerical_derivative(const FreeStream& f, double t, double h = 1e-5) {
  return (f.velocity_m_per_s(t + h) - f.velocity_m_per_s(t - h)) / (2.0 * h);
}

TEST(FreeStream, SineHasTheSetAmplitudePeriodAndPhase) {
  const FreeStream f = FreeStream::sine(1.18, 4.64, 0.3);
  EXPECT_NEAR(f.velocity_m_per_s(0.0), 1.18 * std::sin(0.3), 1e-15);
  EXPECT_NEAR(f.velocity_m_per_s(4.64 / 4.0 - 0.3 / (2.0 * pi) * 4.64), 1.18, 1e-12);
  EXPECT_NEAR(f.velocity_m_per_s(1.0 + 4.64), f.velocity_m_per_s(1.0), 1e-12);
  EXPECT_NEAR(f.acceleration_m_per_s2(0.0), 1.18 * 2.0 * pi / 4.64 * std::cos(0.3), 1e-14);
}

TEST(FreeStream, AccelerationIsTheTimeDerivativeOfTheVelocity) {
  const std::vector<FreeStream> forcings = {FreeStream::sine(1.18, 4.64, 0.7), FreeStream::half_sine_pulse(1.5, 2.0),
                                            FreeStream::series({0.0, 1.0, 1.5, 4.0}, {0.0, 2.0, -1.0, 0.5}),
                                            FreeStream::steady(0.05)};
  for (std::size_t i = 0; i < forcings.size(); ++i) {
    for (const double t : {-0.5, 0.3, 0.77, 1.2, 1.9, 2.5, 3.3, 4.5}) {
      EXPECT_NEAR(forcings[i].acceleration_m_per_s2(t), numerical_derivative(forcings[i], t), 1e-8)
          << "forcing " << i << " at t = " << t;
    }
  }
}

TEST(FreeStream, HalfSinePulseRisesAndFallsOnceThenRests) {
  const FreeStream f = FreeStream::half_sine_pulse(1.5, 2.0);
  EXPECT_EQ(f.velocity_m_per_s(-0.1), 0.0);
  EXPECT_EQ(f.velocity_m_per_s(0.0), 0.0);
  EXPECT_NEAR(f.velocity_m_per_s(1.0), 1.5, 1e-15);
  EXPECT_NEAR(f.velocity_m_per_s(2.0), 0.0, 1e-15);
  EXPECT_NEAR(f.acceleration_m_per_s2(0.0), 1.5 * pi / 2.0, 1e-15);
  EXPECT_NEAR(f.acceleration_m_per_s2(1.999999), -1.5 * pi / 2.0, 1e-9);
  for (const double t : {2.0, 2.5, 10.0}) {
    EXPECT_EQ(f.velocity_m_per_s(t), 0.0) << "t = " << t;
    EXPECT_EQ(f.acceleration_m_per_s2(t), 0.0) << "t = " << t;
  }
}

TEST(FreeStream, SeriesInterpolatesLinearlyAndHoldsItsEndValues) {
  const FreeStream f = FreeStream::series({1.0, 2.0, 4.0}, {0.5, 1.5, -0.5});
  EXPECT_EQ(f.velocity_m_per_s(0.0), 0.5);
  EXPECT_EQ(f.acceleration_m_per_s2(0.0), 0.0);
  EXPECT_NEAR(f.velocity_m_per_s(1.25), 0.75, 1e-15);
  EXPECT_NEAR(f.acceleration_m_per_s2(1.25), 1.0, 1e-15);
  EXPECT_NEAR(f.velocity_m_per_s(3.0), 0.5, 1e-15);
  EXPECT_NEAR(f.acceleration_m_per_s2(2.0), -1.0, 1e-15);  // a knot belongs to the segment it starts
  EXPECT_EQ(f.velocity_m_per_s(9.0), -0.5);
  EXPECT_EQ(f.acceleration_m_per_s2(4.0), 0.0);
}

TEST(FreeStream, StepMeanAccelerationCarriesTheFrictionlessFluidAlongTheFreeStream) {
  // du/dt = G with G the step mean: after any number of uneven steps u = U∞(t) − U∞(0) to round-off.
  const std::vector<FreeStream> forcings = {FreeStream::sine(1.18, 4.64), FreeStream::half_sine_pulse(1.0, 0.9),
                                            FreeStream::series({0.1, 0.4, 1.3}, {0.2, -0.3, 0.8}),
                                            FreeStream::steady(-0.2)};
  for (std::size_t i = 0; i < forcings.size(); ++i) {
    const FreeStream& f = forcings[i];
    double t = 0.0, u = f.velocity_m_per_s(0.0);
    for (int n = 0; n < 1000; ++n) {
      const double dt = 1e-3 * (1.0 + 0.9 * std::sin(0.37 * n));
      u += dt * f.mean_acceleration_m_per_s2(t, t + dt);
      t += dt;
    }
    EXPECT_NEAR(u, f.velocity_m_per_s(t), 1e-12) << "forcing " << i;
  }
  EXPECT_THROW((void)FreeStream::sine(1.0, 1.0).mean_acceleration_m_per_s2(1.0, 1.0), std::invalid_argument);
}

// Expects `make` to throw std::invalid_argument whose message holds `fragment`.
template <class Make>
void expect_refused_naming(Make make, const std::string& fragment) {
  try {
    make();
    ADD_FAILURE() << "nothing thrown; expected a message naming " << fragment;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(FreeStream, RefusesBadInputNamingTheArgument) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  expect_refused_naming([] { (void)FreeStream::sine(1.0, 0.0); }, "period_s");
  expect_refused_naming([&] { (void)FreeStream::sine(nan, 1.0); }, "amplitude_m_per_s");
  expect_refused_naming([&] { (void)FreeStream::sine(1.0, 1.0, inf); }, "phase_rad");
  expect_refused_naming([] { (void)FreeStream::half_sine_pulse(1.0, -2.0); }, "duration_s");
  expect_refused_naming([] { (void)FreeStream::series({0.0}, {1.0}); }, "at least two");
  expect_refused_naming([] { (void)FreeStream::series({0.0, 1.0}, {1.0}); }, "one velocity per time");
  expect_refused_naming(
      [] {
        (void)FreeStream::series({0.0, 1.0, 1.0}, {1.0, 2.0, 3.0});
      },
      "time_s[2] = 1 does not exceed time_s[1]");
  expect_refused_naming([&] { (void)FreeStream::series({0.0, 1.0}, {1.0, nan}); }, "velocity_m_per_s[1]");
  expect_refused_naming([&] { (void)FreeStream::steady(inf); }, "acceleration_m_per_s2");
}

}  // namespace
}  // namespace sheetflow
