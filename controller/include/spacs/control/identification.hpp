// Aerodynamic identification (paper section 3.2.2, eqs. 25-29 and its
// algorithm): the force and moment coefficients of a flight from its sensed
// accelerations (eqs. 25-26), the appendix regressors of each axis (eq. 27),
// and their solution by total least squares through the SVD of [A | Y]
// (eqs. 28-29) or by recursive least squares (section 4.2).
//
// TLSE: theta = -V12 V22^-1 from [A|Y] = U S V^T; no solution when V22 is
// singular (the paper's "the problem has no solution"), not unique when
// sigma_n = sigma_n+1. Columns are scaled to unit norm first (TLS assumes
// errors of equal size in every column; the scaling is undone after).
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "spacs/control/design_model.hpp"

namespace spacs::control {

struct TlsResult {
  Eigen::MatrixXd theta;            // n x d
  Eigen::VectorXd singular_values;  // of [A|Y], descending
  bool solvable = false;            // V22 non-singular
  bool unique = false;              // sigma_n > sigma_n+1
  std::string message;              // "no solution: V22 is singular (...)" etc.
};

// Total least squares of A theta = Y (A: m x n, Y: m x d, m >= n + d).
// `singular_tolerance` bounds the smallest singular value of V22 (relative).
TlsResult total_least_squares(const Eigen::MatrixXd& a, const Eigen::MatrixXd& y, bool scale_columns = true,
                              double singular_tolerance = 1e-10);

// Ordinary least squares through RLS with forgetting factor 1 (the paper's
// RLS of section 4.2 run over the whole record); returns n x d.
Eigen::MatrixXd recursive_least_squares(const Eigen::MatrixXd& a, const Eigen::MatrixXd& y,
                                        double initial_covariance = 1e6);

// One sample of a flight for the identification (SI, body axes).
struct FlightSample {
  double airspeed_mps = 0, alpha_rad = 0, beta_rad = 0, alpha_dot_radps = 0, density_kgpm3 = 0;
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero(), w_dot_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_NB_B = Eigen::Vector3d::Zero();  // inertial acceleration of the c.g. in B
  Eigen::Vector3d euler_rad = Eigen::Vector3d::Zero();
  SurfaceArray surfaces_rad{};
  double thrust_n = 0;
};

// Coefficients Cx..Cn of a sample (eqs. 25-26): aerodynamic force = m (a - g_B) - thrust
// along x; moments from the Euler equations with the design model's inertia.
std::array<double, 6> measured_coefficients(const FlightSample& s, const DesignModel& model);

// The regression of one axis with the appendix structure (keys as in the
// aircraft data file: "zero", "alpha", "alpha2", "q", "elevator", ...). Only the
// terms that the mirror symmetry and the thrust model leave non-zero are
// regressed (the data file's notes say why the others vanish).
struct AxisRegression {
  std::string axis;               // "cx" ... "cn"
  std::vector<std::string> keys;  // one per column
  Eigen::MatrixXd a;
  Eigen::VectorXd y;
};

std::array<AxisRegression, 6> build_regressions(const std::vector<FlightSample>& samples, const DesignModel& model);

struct IdentifiedTerm {
  std::string axis, key;
  double value = 0, nominal = 0;
};

struct IdentificationResult {
  std::vector<IdentifiedTerm> terms;
  std::vector<std::string> messages;  // per axis: solvable / unique / sample count
  bool ok = true;
};

enum class IdentificationMethod { kTlse, kRls };

// Identifies every axis; samples past `max_alpha_rad` (the post-stall blend,
// where the appendix polynomial no longer holds) are left out.
IdentificationResult identify(const std::vector<FlightSample>& samples, const DesignModel& model,
                              IdentificationMethod method, double max_alpha_rad);

// Reads a spacs-controller telemetry CSV into samples (alpha-dot by central differences).
std::vector<FlightSample> read_telemetry_samples(const std::filesystem::path& csv, int every = 1);

// Writes a copy of the aircraft data file `nominal_file` with the identified
// coefficients replacing the "aero" values, and a note saying where they came from.
void write_identified_aircraft(const std::filesystem::path& nominal_file, const IdentificationResult& r,
                               const std::filesystem::path& out_file, const std::string& provenance);

}  // namespace spacs::control
