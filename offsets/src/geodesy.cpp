#include "spacs/offsets/geodesy.hpp"

#include <cmath>

namespace spacs::offsets {
namespace {
// Longitude difference reduced to [-pi, pi), so that flights across the
// antimeridian stay continuous.
double wrap_pi(double angle_rad) {
  angle_rad = std::fmod(angle_rad + units::kPi, 2.0 * units::kPi);
  if (angle_rad < 0) angle_rad += 2.0 * units::kPi;
  return angle_rad - units::kPi;
}
}  // namespace

LocalTangentFrame::LocalTangentFrame(GeodeticPosition origin)
    : origin_(origin), east_m_per_rad_(kFsEarthRadiusM * std::cos(origin.latitude_rad)) {}

LocalPosition LocalTangentFrame::to_local(GeodeticPosition p) const {
  return {(p.latitude_rad - origin_.latitude_rad) * kFsEarthRadiusM,
          wrap_pi(p.longitude_rad - origin_.longitude_rad) * east_m_per_rad_};
}

GeodeticPosition LocalTangentFrame::to_geodetic(LocalPosition p) const {
  return {origin_.latitude_rad + p.north_m / kFsEarthRadiusM,
          wrap_pi(origin_.longitude_rad + p.east_m / east_m_per_rad_)};
}

}  // namespace spacs::offsets
