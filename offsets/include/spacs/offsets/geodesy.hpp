// Local flat-Earth NED positions <-> the latitude/longitude of FSUIPC offsets.
//
// FSUIPC's latitude encoding is metres on FS's sphere: raw/2^32 = metres north
// of the equator, with 10,001,750 m from equator to pole. spacs's flat Earth is
// the equirectangular projection of that sphere about an origin: north is exact
// along the meridian, east is scaled by cos(origin latitude). The plant writes
// lat/lon from its NED position with this mapping and the controller inverts it,
// so a round trip is exact to the encoding's resolution.
#pragma once

#include "spacs/offsets/units.hpp"

namespace spacs::offsets {

// Radius of FS's sphere implied by the latitude encoding (m).
inline constexpr double kFsEarthRadiusM = 10001750.0 / (units::kPi / 2.0);

struct GeodeticPosition {
  double latitude_rad;
  double longitude_rad;
};

struct LocalPosition {
  double north_m;
  double east_m;
};

class LocalTangentFrame {
 public:
  explicit LocalTangentFrame(GeodeticPosition origin);

  LocalPosition to_local(GeodeticPosition p) const;
  GeodeticPosition to_geodetic(LocalPosition p) const;
  GeodeticPosition origin() const { return origin_; }

 private:
  GeodeticPosition origin_;
  double east_m_per_rad_;
};

}  // namespace spacs::offsets
