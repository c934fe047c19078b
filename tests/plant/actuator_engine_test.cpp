// Step responses of the actuators and the two engines against their analytic
// first-order solutions.
#include <cmath>

#include <gtest/gtest.h>

#include "spacs/offsets/units.hpp"
#include "spacs/plant/actuator.hpp"
#include "spacs/plant/aircraft_model.hpp"
#include "spacs/plant/models/engines.hpp"

namespace spacs::plant {
namespace {

using units::kDegToRad;

ActuatorParameters surface() {
  ActuatorParameters p;
  p.limit_rad = 30.0 * kDegToRad;
  p.time_constant_s = 0.05;
  p.rate_limit_radps = 60.0 * kDegToRad;
  return p;
}

TEST(PlantActuatorTest, SmallStepIsFirstOrder) {
  // 1 deg: the initial rate 20 deg/s is below the 60 deg/s limit, so
  // delta(t) = 1 - exp(-t / tau) at every frame.
  const ActuatorParameters p = surface();
  double d = 0.0;
  const double dt = 0.001;
  for (int k = 1; k <= 300; ++k) {
    d = actuator_step(p, d, {1.0 * kDegToRad, dt});
    EXPECT_NEAR(d, 1.0 * kDegToRad * (1.0 - std::exp(-k * dt / p.time_constant_s)), 1e-12) << k;
  }
}

TEST(PlantActuatorTest, LargeStepIsRateLimitedThenFirstOrder) {
  // 20 deg: the lag would start at 400 deg/s; the surface moves at exactly
  // 60 deg/s until the lag's own rate falls below it ((20 - d) / tau < 60,
  // i.e. d > 17 deg), then converges exponentially.
  const ActuatorParameters p = surface();
  double d = 0.0;
  const double dt = 0.001;
  for (int k = 1; k <= 250; ++k) {
    d = actuator_step(p, d, {20.0 * kDegToRad, dt});
    if (k * dt <= 0.28) {
      EXPECT_NEAR(d, 60.0 * kDegToRad * k * dt, 1e-12) << k;
    }
  }
  double previous = d;
  for (int k = 0; k < 1000; ++k) {
    d = actuator_step(p, d, {20.0 * kDegToRad, dt});
    EXPECT_LE(d - previous, 60.0 * kDegToRad * dt + 1e-15);
    previous = d;
  }
  EXPECT_NEAR(d, 20.0 * kDegToRad, 1e-9);
}

TEST(PlantActuatorTest, PositionLimitHolds) {
  const ActuatorParameters p = surface();
  double d = 0.0;
  for (int k = 0; k < 2000; ++k) {
    d = actuator_step(p, d, {45.0 * kDegToRad, 0.001});
    EXPECT_LE(d, p.limit_rad);
  }
  EXPECT_NEAR(d, p.limit_rad, 1e-12);
  EXPECT_DOUBLE_EQ(actuator_step(p, 40.0 * kDegToRad, {40.0 * kDegToRad, 0.001}), 30.0 * kDegToRad);
}

// Integrates the power state of `engine` at a fixed throttle with RK4.
double spool(const PropulsionModel& engine, double power_pct, double throttle, double seconds, double dt = 1e-4) {
  const auto rate = [&](double p) {
    PropulsionInputs in;
    in.throttle = throttle;
    in.power_pct = p;
    PropulsionOutputs out;
    engine.evaluate(in, out);
    return out.power_rate_pctps;
  };
  const int steps = static_cast<int>(std::lround(seconds / dt));
  for (int i = 0; i < steps; ++i) {
    const double k1 = rate(power_pct);
    const double k2 = rate(power_pct + 0.5 * dt * k1);
    const double k3 = rate(power_pct + 0.5 * dt * k2);
    const double k4 = rate(power_pct + dt * k3);
    power_pct += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return power_pct;
}

TEST(PlantEngineTest, Su30EngineLagIsThePapersFirstOrderLag) {
  // Section 3.2: tau dP/dt + P = 100 throttle; tau from the data file.
  const AircraftModel m = AircraftModel::load("su30mka");
  const auto& engine = dynamic_cast<const LagEngine&>(m.propulsion_model());
  const double tau = engine.parameters().time_constant_s;
  for (double t : {0.1, 0.75, 2.0, 5.0}) {
    EXPECT_NEAR(spool(engine, 20.0, 0.6, t), 60.0 - 40.0 * std::exp(-t / tau), 1e-9) << t;
  }
}

TEST(PlantEngineTest, Su30ThrustFallsWithDensityAndRisesWithMach) {
  const AircraftModel m = AircraftModel::load("su30mka");
  const auto& engine = dynamic_cast<const LagEngine&>(m.propulsion_model());
  const auto thrust = [&](double sigma, double mach) {
    PropulsionInputs in;
    in.power_pct = 100.0;
    in.density_ratio = sigma;
    in.mach = mach;
    PropulsionOutputs out;
    engine.evaluate(in, out);
    return out.thrust_n;
  };
  const double sl = thrust(1.0, 0.0);
  EXPECT_NEAR(thrust(0.6, 0.0), sl * std::pow(0.6, engine.parameters().density_exponent), 1e-6);
  EXPECT_NEAR(thrust(1.0, 0.8), sl * (1.0 + engine.parameters().mach_factor * 0.8), 1e-6);
}

TEST(PlantEngineTest, F16CoreLagBelowMilitaryPower) {
  // POW from 20 % toward TGEAR(0.5) = 32.47 %: RTAU(12.47) = 1/s, so
  // POW(t) = 32.47 - 12.47 exp(-t).
  const AircraftModel m = AircraftModel::load("f16");
  const auto& engine = dynamic_cast<const F16Engine&>(m.propulsion_model());
  const double target = engine.tgear(0.5);
  EXPECT_NEAR(target, 64.94 * 0.5, 1e-12);
  for (double t : {0.5, 1.0, 3.0}) {
    EXPECT_NEAR(spool(engine, 20.0, 0.5, t), target - (target - 20.0) * std::exp(-t), 1e-8) << t;
  }
}

TEST(PlantEngineTest, F16AfterburnerEntryGoesThroughSixtyPercentFirst) {
  // Full throttle from 40 %: below 50 % the core heads for 60 % at
  // RTAU(60 - P) = 1/s, reaching 50 % at t = ln 2; above 50 % it heads for
  // 100 % at 5/s: P(t) = 100 - 50 exp(-5 (t - ln 2)).
  const AircraftModel m = AircraftModel::load("f16");
  const auto& engine = dynamic_cast<const F16Engine&>(m.propulsion_model());
  const double t50 = std::log(2.0);
  EXPECT_NEAR(spool(engine, 40.0, 1.0, 0.5), 60.0 - 20.0 * std::exp(-0.5), 1e-8);
  for (double t : {1.0, 1.5}) {
    EXPECT_NEAR(spool(engine, 40.0, 1.0, t), 100.0 - 50.0 * std::exp(-5.0 * (t - t50)), 2e-3) << t;
  }
}

TEST(PlantEngineTest, F16ThrustTablesAtTheirNodes) {
  // At table nodes the interpolation returns the tabulated value: sea level,
  // Mach 0: idle 1060, military 12680, max 20000 lbf (POW 0, 50, 100).
  const AircraftModel m = AircraftModel::load("f16");
  const auto& engine = dynamic_cast<const F16Engine&>(m.propulsion_model());
  EXPECT_DOUBLE_EQ(engine.thrust_lbf(0.0, 0.0, 0.0), 1060.0);
  EXPECT_DOUBLE_EQ(engine.thrust_lbf(50.0, 0.0, 0.0), 12680.0);
  EXPECT_DOUBLE_EQ(engine.thrust_lbf(100.0, 0.0, 0.0), 20000.0);
  EXPECT_DOUBLE_EQ(engine.thrust_lbf(100.0, 30000.0, 0.6), 9285.0);
}

}  // namespace
}  // namespace spacs::plant
