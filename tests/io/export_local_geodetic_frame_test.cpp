#include <gtest/gtest.h>
#include <ogr_spatialref.h>

#include <memory>

#include "uavplan/core/input_error.hpp"
#include "uavplan/geo/local_geodetic_frame.hpp"
#include "uavplan/scenario/scenario.hpp"

namespace uavplan {
namespace {

TEST(LocalGeodeticFrame, OriginMapsToOrigin) {
  const LocalGeodeticFrame frame(GeoOrigin{47.4, 8.5, 500.0});
  const GeodeticPoint g = frame.to_geodetic(Vec3::Zero());
  EXPECT_NEAR(g.latitude_deg, 47.4, 1e-12);
  EXPECT_NEAR(g.longitude_deg, 8.5, 1e-12);
  EXPECT_DOUBLE_EQ(g.altitude_m, 500.0);
}

TEST(LocalGeodeticFrame, NorthAtTheEquatorFollowsTheMeridianRadius) {
  // Meridian radius of curvature at the equator: a (1 - e^2) = 6335439.327 m.
  const LocalGeodeticFrame frame(GeoOrigin{0.0, 0.0, 0.0});
  const GeodeticPoint north = frame.to_geodetic(Vec3(0.0, 1000.0, 0.0));
  EXPECT_NEAR(north.latitude_deg, 1000.0 / 6335439.327 * 180.0 / 3.14159265358979323846, 1e-9);
  EXPECT_NEAR(north.longitude_deg, 0.0, 1e-12);
  // East: the prime vertical radius is a = 6378137 m.
  const GeodeticPoint east = frame.to_geodetic(Vec3(1000.0, 0.0, 0.0));
  EXPECT_NEAR(east.longitude_deg, 1000.0 / 6378137.0 * 180.0 / 3.14159265358979323846, 1e-9);
  EXPECT_NEAR(east.latitude_deg, 0.0, 1e-12);
}

TEST(LocalGeodeticFrame, AltitudeIsOriginAltitudePlusZEvenFarAway) {
  // z is altitude above the datum like terrain heights: no curvature drop is added.
  const LocalGeodeticFrame frame(GeoOrigin{61.1, 6.8, 100.0});
  EXPECT_DOUBLE_EQ(frame.to_geodetic(Vec3(45000.0, -30000.0, 250.0)).altitude_m, 350.0);
}

TEST(LocalGeodeticFrame, RoundTripsWithinMicrometres) {
  const LocalGeodeticFrame frame(GeoOrigin{-33.9, 151.2, 20.0});
  for (const Vec3& p : {Vec3(0, 0, 0), Vec3(1, -1, 5), Vec3(50000, 40000, 1500), Vec3(-80000, 20000, -10),
                        Vec3(123.456, -98765.4, 3000)}) {
    const Vec3 back = frame.to_local(frame.to_geodetic(p));
    EXPECT_NEAR((back - p).norm(), 0.0, 1e-6) << p.transpose();
  }
}

TEST(LocalGeodeticFrame, AgreesWithProjOrthographic) {
  // The GeoTIFF declares proj_string() as its CRS: PROJ must read the same frame.
  const GeoOrigin origin{40.122269, -105.170967, 1543.08};
  const LocalGeodeticFrame frame(origin);
  OGRSpatialReference local;
  ASSERT_EQ(local.importFromProj4(frame.proj_string().c_str()), OGRERR_NONE);
  OGRSpatialReference wgs84;
  wgs84.SetWellKnownGeogCS("WGS84");
  wgs84.SetAxisMappingStrategy(OAMS_TRADITIONAL_GIS_ORDER);
  std::unique_ptr<OGRCoordinateTransformation> to_geographic(OGRCreateCoordinateTransformation(&local, &wgs84));
  ASSERT_NE(to_geographic, nullptr);
  for (const Vec3& p : {Vec3(30000, 20000, 0), Vec3(-45000, 5000, 0), Vec3(1000, -60000, 0)}) {
    double x = p.x(), y = p.y();
    ASSERT_TRUE(to_geographic->Transform(1, &x, &y));
    const GeodeticPoint g = frame.to_geodetic(p);
    EXPECT_NEAR(x, g.longitude_deg, 1e-9);
    EXPECT_NEAR(y, g.latitude_deg, 1e-9);
  }
}

TEST(LocalGeodeticFrame, RejectsImpossibleOrigins) {
  EXPECT_THROW(LocalGeodeticFrame(GeoOrigin{91.0, 0.0, 0.0}), InputError);
  EXPECT_THROW(LocalGeodeticFrame(GeoOrigin{0.0, 181.0, 0.0}), InputError);
  EXPECT_THROW(LocalGeodeticFrame(GeoOrigin{0.0, 0.0, std::numeric_limits<double>::quiet_NaN()}), InputError);
}

TEST(LocalGeodeticFrame, ScenarioWithoutOriginGetsTheDocumentedDefault) {
  Scenario s;
  const GeoOrigin o = origin_or_default(s);
  EXPECT_DOUBLE_EQ(o.latitude_deg, default_geo_origin().latitude_deg);
  EXPECT_DOUBLE_EQ(o.longitude_deg, default_geo_origin().longitude_deg);
  EXPECT_DOUBLE_EQ(o.altitude_m, default_geo_origin().altitude_m);
  s.origin = GeoOrigin{1.0, 2.0, 3.0};
  EXPECT_DOUBLE_EQ(origin_or_default(s).longitude_deg, 2.0);
}

TEST(LocalGeodeticFrame, CopiesConvertTheSame) {
  const LocalGeodeticFrame a(GeoOrigin{10.0, 20.0, 30.0});
  LocalGeodeticFrame b(GeoOrigin{0.0, 0.0, 0.0});
  b = a;
  const LocalGeodeticFrame c(b);
  EXPECT_DOUBLE_EQ(c.to_geodetic(Vec3(500, 600, 7)).latitude_deg, a.to_geodetic(Vec3(500, 600, 7)).latitude_deg);
}

}  // namespace
}  // namespace uavplan
