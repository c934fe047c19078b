// The 6-DOF core against analytic solutions: with no aerodynamic or
// propulsive force the aircraft model must conserve what mechanics says it
// conserves. These run the real orchestrator and rk4_step with a null
// aerodynamic model and a null engine.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "spacs/offsets/units.hpp"
#include "spacs/plant/aircraft_model.hpp"

namespace spacs::plant {
namespace {

class NullAero final : public AeroModel {
 public:
  void evaluate(const AeroInputs&, AeroOutputs& out) const noexcept override { out = AeroOutputs{}; }
};

class NullEngine final : public PropulsionModel {
 public:
  void evaluate(const PropulsionInputs&, PropulsionOutputs& out) const noexcept override { out = PropulsionOutputs{}; }
  double steady_power_pct(double) const noexcept override { return 0.0; }
  int engine_count() const noexcept override { return 1; }
};

AircraftModel free_body(const MassProperties& mass, double gravity_mps2) {
  AircraftModel::Parts parts;
  parts.name = "free_body";
  parts.mass = mass;
  parts.gravity_mps2 = gravity_mps2;
  parts.aero = std::make_shared<NullAero>();
  parts.engine = std::make_shared<NullEngine>();
  return AircraftModel(std::move(parts));
}

AircraftState fly(const AircraftModel& m, AircraftState x, double seconds, double dt = 0.001, bool normalize = true) {
  const int steps = static_cast<int>(std::lround(seconds / dt));
  for (int i = 0; i < steps; ++i) x = rk4_step(m, x, Controls{}, Environment{}, dt, normalize);
  return x;
}

MassProperties asymmetric_body() {
  MassProperties m;
  m.mass_kg = 12000.0;
  m.ixx_kgm2 = 25000.0;
  m.iyy_kgm2 = 120000.0;
  m.izz_kgm2 = 140000.0;
  m.ixz_kgm2 = 4000.0;
  return m;
}

double rotational_energy(const MassProperties& m, const Eigen::Vector3d& w) {
  return 0.5 * w.dot(m.inertia_B_kgm2() * w);
}

Eigen::Vector3d angular_momentum_N(const MassProperties& m, const AircraftState& x) {
  return x.body.q_NB * (m.inertia_B_kgm2() * x.body.w_NB_B + m.h_engine_B_kgm2ps);
}

TEST(PlantRigidBodyTest, ZeroForcesConserveEnergyAndAngularMomentum) {
  MassProperties mass = asymmetric_body();
  mass.h_engine_B_kgm2ps = Eigen::Vector3d(2000.0, 0.0, 0.0);  // a spinning rotor does no work
  const AircraftModel m = free_body(mass, 0.0);
  AircraftState x0;
  x0.body.v_NB_B = Eigen::Vector3d(150.0, 4.0, -7.0);
  x0.body.w_NB_B = Eigen::Vector3d(1.2, 0.4, -0.6);
  x0.body.q_NB = Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()));
  const AircraftState x1 = fly(m, x0, 60.0);
  // Energy and inertial angular momentum: constants of torque-free motion.
  const double e0 = rotational_energy(mass, x0.body.w_NB_B);
  EXPECT_NEAR(rotational_energy(mass, x1.body.w_NB_B), e0, 1e-9 * e0);
  const Eigen::Vector3d h0 = angular_momentum_N(mass, x0);
  EXPECT_LT((angular_momentum_N(mass, x1) - h0).norm(), 1e-9 * h0.norm());
  // Linear momentum: the inertial velocity is constant although B tumbles,
  // and the path is a straight line.
  const Eigen::Vector3d v0_N = x0.body.q_NB * x0.body.v_NB_B;
  EXPECT_LT((x1.body.q_NB * x1.body.v_NB_B - v0_N).norm(), 1e-9);
  EXPECT_LT((x1.body.p_NB_N - 60.0 * v0_N).norm(), 1e-7);
  const double ke0 = 0.5 * mass.mass_kg * x0.body.v_NB_B.squaredNorm();
  EXPECT_NEAR(0.5 * mass.mass_kg * x1.body.v_NB_B.squaredNorm(), ke0, 1e-12 * ke0);
}

TEST(PlantRigidBodyTest, TorqueFreePrecessionMatchesTheAnalyticSolution) {
  // Axisymmetric about body z (I1 = Ixx = Iyy, I3 = Izz). Euler's equations give
  //   wx = w_perp cos(lambda t), wy = w_perp sin(lambda t), wz = w3,
  //   lambda = (I3 - I1) w3 / I1,
  // and the body z axis cones about the fixed H at the rate |H| / I1.
  MassProperties mass;
  mass.mass_kg = 1000.0;
  mass.ixx_kgm2 = 2000.0;
  mass.iyy_kgm2 = 2000.0;
  mass.izz_kgm2 = 500.0;
  const AircraftModel m = free_body(mass, 0.0);
  const double w_perp = 0.4;
  const double w3 = 2.0;
  AircraftState x0;
  x0.body.w_NB_B = Eigen::Vector3d(w_perp, 0.0, w3);
  const double lambda = (mass.izz_kgm2 - mass.ixx_kgm2) * w3 / mass.ixx_kgm2;
  const Eigen::Vector3d h_N = angular_momentum_N(mass, x0);
  const double precession = h_N.norm() / mass.ixx_kgm2;
  const Eigen::Vector3d z0_N = x0.body.q_NB * Eigen::Vector3d::UnitZ();
  AircraftState x = x0;
  double flown = 0.0;
  for (double t : {7.3, 30.0, 60.0}) {
    x = fly(m, x, t - flown);
    flown = t;
    EXPECT_NEAR(x.body.w_NB_B.x(), w_perp * std::cos(lambda * t), 1e-9) << t;
    EXPECT_NEAR(x.body.w_NB_B.y(), w_perp * std::sin(lambda * t), 1e-9) << t;
    EXPECT_NEAR(x.body.w_NB_B.z(), w3, 1e-12) << t;
    const Eigen::Vector3d z_expected = Eigen::AngleAxisd(precession * t, h_N.normalized()) * z0_N;
    EXPECT_LT((x.body.q_NB * Eigen::Vector3d::UnitZ() - z_expected).norm(), 1e-8) << t;
  }
}

TEST(PlantRigidBodyTest, QuaternionNormHoldsWithoutRenormalisation) {
  // q' = 1/2 q (x) w is norm-preserving; RK4 keeps |q| = 1 to round-off for a
  // fast tumble over 60 s without the renormalisation the sim loop applies.
  const AircraftModel m = free_body(asymmetric_body(), 0.0);
  AircraftState x;
  x.body.w_NB_B = Eigen::Vector3d(3.0, -1.5, 2.0);
  x = fly(m, x, 60.0, 0.001, false);
  EXPECT_NEAR(x.body.q_NB.coeffs().norm(), 1.0, 1e-10);
}

TEST(PlantRigidBodyTest, FreeFallIsAParabolaWhateverTheBodyDoes) {
  // p(t) = p0 + v0 t + g t^2 / 2 in N, even while B tumbles (gravity enters B
  // through R_NB, the velocity through w x v): RK4 is exact on a quadratic.
  const double g = 9.80665;
  const AircraftModel m = free_body(asymmetric_body(), g);
  AircraftState x0;
  x0.body.p_NB_N = Eigen::Vector3d(0.0, 0.0, -3000.0);
  x0.body.w_NB_B = Eigen::Vector3d(0.5, 1.0, -0.3);
  x0.body.v_NB_B = Eigen::Vector3d(50.0, 0.0, 0.0);
  const Eigen::Vector3d v0_N = x0.body.q_NB * x0.body.v_NB_B;
  const double t = 10.0;
  const AircraftState x1 = fly(m, x0, t);
  const Eigen::Vector3d expected = x0.body.p_NB_N + v0_N * t + Eigen::Vector3d(0.0, 0.0, 0.5 * g * t * t);
  EXPECT_LT((x1.body.p_NB_N - expected).norm(), 1e-7);
  EXPECT_LT((x1.body.q_NB * x1.body.v_NB_B - (v0_N + Eigen::Vector3d(0.0, 0.0, g * t))).norm(), 1e-9);
}

TEST(PlantRigidBodyTest, MomentConstantsInvertTheInertiaTensor) {
  // c3, c4, c7, c9 are the entries of I^-1 (Stevens & Lewis): check against Eigen's inverse.
  const MassProperties mass = asymmetric_body();
  const MomentConstants c = MomentConstants::from_inertia(mass);
  const Eigen::Matrix3d inv = mass.inertia_B_kgm2().inverse();
  EXPECT_NEAR(c.c3, inv(0, 0), 1e-18);
  EXPECT_NEAR(c.c4, inv(0, 2), 1e-18);
  EXPECT_NEAR(c.c7, inv(1, 1), 1e-18);
  EXPECT_NEAR(c.c9, inv(2, 2), 1e-18);
  // And the whole c-form equals I^-1 (M - w x I w) for any w, M.
  const Eigen::Vector3d w(0.7, -0.2, 0.4);
  const Eigen::Vector3d moment(1000.0, -3000.0, 500.0);
  const Eigen::Vector3d expected = inv * (moment - w.cross(mass.inertia_B_kgm2() * w));
  EXPECT_LT((angular_acceleration_B(c, w, moment, Eigen::Vector3d::Zero()) - expected).norm(), 1e-15);
}

TEST(PlantRigidBodyTest, EulerAnglesRoundTrip) {
  for (double phi : {-3.0, -1.0, 0.0, 0.5, 2.9}) {
    for (double theta : {-1.5, -0.3, 0.0, 1.2}) {
      for (double psi : {-3.1, 0.0, 1.0, 3.0}) {
        const EulerAngles e = euler_from_quaternion(quaternion_from_euler({phi, theta, psi}));
        EXPECT_NEAR(e.phi_rad, phi, 1e-12);
        EXPECT_NEAR(e.theta_rad, theta, 1e-12);
        EXPECT_NEAR(e.psi_rad, psi, 1e-12);
      }
    }
  }
  // Nose up by 10 deg: the body x axis points up (negative N z).
  const Eigen::Quaterniond q = quaternion_from_euler({0.0, 10.0 * units::kDegToRad, 0.0});
  EXPECT_LT((q * Eigen::Vector3d::UnitX()).z(), 0.0);
  // Right wing down: the body y axis points down.
  EXPECT_GT((quaternion_from_euler({0.3, 0.0, 0.0}) * Eigen::Vector3d::UnitY()).z(), 0.0);
}

}  // namespace
}  // namespace spacs::plant
