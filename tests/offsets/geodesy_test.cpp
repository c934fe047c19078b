#include "spacs/offsets/geodesy.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace spacs::offsets {
namespace {

constexpr double kDeg = units::kPi / 180.0;

TEST(GeodesyTest, EquatorToPoleIsTheEncodingsDistance) {
  // FSUIPC's latitude encoding: 10,001,750 m from the equator to the pole.
  LocalTangentFrame frame({0.0, 0.0});
  const GeodeticPosition pole = frame.to_geodetic({10001750.0, 0.0});
  EXPECT_NEAR(pole.latitude_rad, 90.0 * kDeg, 1e-12);
}

TEST(GeodesyTest, EastScalesWithCosineOfOriginLatitude) {
  // At 60 deg N, 1 km east is 1000 / (R cos 60) rad of longitude.
  LocalTangentFrame frame({60.0 * kDeg, 10.0 * kDeg});
  const GeodeticPosition p = frame.to_geodetic({0.0, 1000.0});
  EXPECT_NEAR(p.longitude_rad - 10.0 * kDeg, 1000.0 / (kFsEarthRadiusM * 0.5), 1e-15);
}

TEST(GeodesyTest, RoundTripIsExact) {
  LocalTangentFrame frame({36.69 * kDeg, 3.21 * kDeg});
  for (double north : {-5000.0, 0.0, 1234.5, 40000.0}) {
    for (double east : {-3000.0, 0.0, 777.7, 60000.0}) {
      const LocalPosition back = frame.to_local(frame.to_geodetic({north, east}));
      EXPECT_NEAR(back.north_m, north, 1e-6);
      EXPECT_NEAR(back.east_m, east, 1e-6);
    }
  }
}

TEST(GeodesyTest, AntimeridianIsContinuous) {
  LocalTangentFrame frame({0.0, 179.9999 * kDeg});
  const LocalPosition east = frame.to_local({0.0, -179.9999 * kDeg});
  // 0.0002 deg east at the equator, not 359.9998 deg west.
  EXPECT_NEAR(east.east_m, 0.0002 * kDeg * kFsEarthRadiusM, 1e-3);
}

}  // namespace
}  // namespace spacs::offsets
