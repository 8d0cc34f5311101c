// The pinhole model's conventions (cmasim/perception/pinhole.hpp).
#include <gtest/gtest.h>

#include "cmasim/perception/pinhole.hpp"
#include "reference.hpp"

namespace cmasim::perception {
namespace {

using namespace pinhole;

TEST(Pinhole, IntegerCentreConventionMovesThePrincipalPointHalfAPixel) {
  // The Kinect V1's published (319.5, 239.5) is the image centre (320, 240) of a 640 x 480
  // image whose pixel i covers [i, i+1).
  const Intrinsics k = test::kinect_intrinsics();
  EXPECT_EQ(k.cx, 320.0);
  EXPECT_EQ(k.cy, 240.0);
  EXPECT_EQ(k.fx, 575.8157);
  EXPECT_EQ(k.width, 640);
  EXPECT_EQ(k.height, 480);
  // The optical axis passes through the corner shared by pixels (319, 239) and (320, 240).
  const PixelPoint axis = project(k, Eigen::Vector3d(0, 0, 2.1));
  EXPECT_EQ(axis.u, 320.0);
  EXPECT_EQ(axis.v, 240.0);
  EXPECT_EQ(pixel_centre(319, 239).u, 319.5);
}

TEST(Pinhole, KnownPointProjectsWhereTheFormulaSays) {
  const Intrinsics k = test::kinect_intrinsics();
  // 0.3 m right of and 0.2 m above the axis at Z = 2.1 m: u = 320 + 575.8157 * 0.3 / 2.1.
  const PixelPoint p = project(k, Eigen::Vector3d(0.3, -0.2, 2.1));
  EXPECT_NEAR(p.u, 402.2593857, 0.05 / 1000);  // hand-computed to 1e-7 px
  EXPECT_NEAR(p.v, 185.1604095, 0.05 / 1000);
}

TEST(Pinhole, BackProjectionInvertsProjection) {
  const Intrinsics k = test::kinect_intrinsics();
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.3, -0.2, 2.1), Eigen::Vector3d(-1.1, 0.7, 3.9),
                                   Eigen::Vector3d(0, 0, 0.8)}) {
    const PixelPoint q = project(k, p);
    EXPECT_LT((back_project(k, q.u, q.v, p.z()) - p).norm(), 1e-12);
    EXPECT_LT((p.z() * ray_C(k, q.u, q.v) - p).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace cmasim::perception
