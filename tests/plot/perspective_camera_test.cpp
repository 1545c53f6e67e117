#include "uavplan/plot/perspective_camera.hpp"

#include <gtest/gtest.h>

namespace uavplan::plot {

namespace {
const MapBounds bounds{0.0, 50000.0, 0.0, 30000.0};
}

TEST(PerspectiveCamera, WholeBoxFitsTheViewport) {
  const PerspectiveCamera camera(bounds, 0.0, 2500.0, {}, 100.0, 50.0, 800.0, 600.0);
  for (int k = 0; k < 8; ++k) {
    const Vec3 corner((k & 1) ? 50000.0 : 0.0, (k & 2) ? 30000.0 : 0.0, (k & 4) ? 2500.0 : 0.0);
    const ScreenPoint s = camera.project(corner);
    EXPECT_GE(s.x, 100.0 - 1e-6);
    EXPECT_LE(s.x, 900.0 + 1e-6);
    EXPECT_GE(s.y, 50.0 - 1e-6);
    EXPECT_LE(s.y, 650.0 + 1e-6);
    EXPECT_GT(s.depth, 0.0);
  }
}

TEST(PerspectiveCamera, HigherPointsAppearHigherAndCloser) {
  const PerspectiveCamera camera(bounds, 0.0, 2500.0, {}, 0.0, 0.0, 1000.0, 700.0);
  const ScreenPoint low = camera.project({25000.0, 15000.0, 0.0});
  const ScreenPoint high = camera.project({25000.0, 15000.0, 2000.0});
  EXPECT_LT(high.y, low.y);          // y grows downwards on the image
  EXPECT_LT(high.depth, low.depth);  // the camera looks down
}

TEST(PerspectiveCamera, FarSideOfTheMapIsFartherFromACameraInTheSouthWest) {
  CameraSetup setup;
  setup.azimuth_rad = -2.356;  // from the south-west
  const PerspectiveCamera camera(bounds, 0.0, 2500.0, setup, 0.0, 0.0, 1000.0, 700.0);
  EXPECT_LT(camera.project({0.0, 0.0, 0.0}).depth, camera.project({50000.0, 30000.0, 0.0}).depth);
}

TEST(PerspectiveCamera, AutomaticExaggerationMakesReliefAQuarterOfTheWidth) {
  const PerspectiveCamera camera(bounds, 0.0, 2500.0, {}, 0.0, 0.0, 1000.0, 700.0);
  EXPECT_DOUBLE_EQ(camera.vertical_exaggeration(), 0.25 * 50000.0 / 2500.0);
  CameraSetup fixed;
  fixed.vertical_exaggeration = 2.0;
  EXPECT_DOUBLE_EQ(PerspectiveCamera(bounds, 0.0, 2500.0, fixed, 0.0, 0.0, 10.0, 10.0).vertical_exaggeration(), 2.0);
}

}  // namespace uavplan::plot
