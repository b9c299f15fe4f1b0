// Centerline evaluation: closed forms, clothoids against an independent quadrature, wrap and clamp.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "auriga/tracks/road.hpp"

namespace auriga::tracks {
namespace {

constexpr double kPi = std::numbers::pi;

// composite Simpson in long double with 2e5 intervals: error far below 1e-12 m
Eigen::Vector2d reference_clothoid(double x0, double y0, double th0, double k0, double c, double u) {
  const int n = 200000;
  const long double h = static_cast<long double>(u) / n;
  long double sx = 0, sy = 0;
  for (int i = 0; i <= n; ++i) {
    const long double t = h * i;
    const long double th = th0 + k0 * t + 0.5L * c * t * t;
    const long double w = (i == 0 || i == n) ? 1 : (i % 2 ? 4 : 2);
    sx += w * std::cos(th);
    sy += w * std::sin(th);
  }
  return {static_cast<double>(x0 + sx * h / 3), static_cast<double>(y0 + sy * h / 3)};
}

TEST(Centerline, ArcMatchesCircleClosedForm) {
  // quarter circle of radius 2 to the left: from the origin heading east to (2, 2) heading north
  const Centerline cl(Pose2{}, {Segment::arc(kPi, 0.5)}, false);
  const Pose2 end = cl.pose_at(kPi);
  EXPECT_NEAR(end.position_m.x(), 2.0, 1e-12);
  EXPECT_NEAR(end.position_m.y(), 2.0, 1e-12);
  EXPECT_NEAR(end.heading_rad, kPi / 2, 1e-12);
  for (double s : {0.1, 0.7, 1.9, 3.0}) {
    const Eigen::Vector2d p = cl.position_at(s);
    EXPECT_NEAR(p.x(), 2.0 * std::sin(s / 2.0), 1e-12);
    EXPECT_NEAR(p.y(), 2.0 - 2.0 * std::cos(s / 2.0), 1e-12);
    EXPECT_DOUBLE_EQ(cl.curvature_at(s), 0.5);
  }
}

TEST(Centerline, ClothoidMatchesIndependentQuadratureBelowOneNanometre) {
  // a long clothoid turning through several radians, from a non-zero start pose and curvature
  const double k0 = -2.0, k1 = 3.0, len = 2.5;
  const Pose2 start{Eigen::Vector2d(1.0, -2.0), 0.7};
  const Centerline cl(start, {Segment::clothoid(len, k0, k1)}, false);
  const double c = (k1 - k0) / len;
  for (double u : {0.0, 0.013, 0.31, 0.9, 1.234567, 2.0, 2.4999, 2.5}) {
    const Eigen::Vector2d ref = reference_clothoid(1.0, -2.0, 0.7, k0, c, u);
    const Eigen::Vector2d got = cl.position_at(u);
    EXPECT_LT((got - ref).norm(), 1e-9) << "u = " << u;
    EXPECT_NEAR(cl.curvature_at(u), k0 + c * u, 1e-12);
    EXPECT_NEAR(std::remainder(cl.heading_at(u) - (0.7 + k0 * u + 0.5 * c * u * u), 2 * kPi), 0.0, 1e-12);
  }
}

TEST(Centerline, PoseHeadingAndCurvatureContinuousAcrossSegments) {
  const Centerline cl(Pose2{Eigen::Vector2d(0.5, 0.5), 1.0},
                      {Segment::line(1.0), Segment::clothoid(0.4, 0.0, 1.5), Segment::arc(1.2, 1.5),
                       Segment::clothoid(0.3, 1.5, -1.0), Segment::arc(0.8, -1.0), Segment::clothoid(0.4, -1.0, 0.0)},
                      false);
  for (std::size_t i = 1; i < cl.segments().size(); ++i) {
    const double s = cl.segment_start_m(i);
    const double e = 1e-9;
    EXPECT_LT((cl.position_at(s - e) - cl.position_at(s + e)).norm(), 1e-8);
    EXPECT_NEAR(std::remainder(cl.heading_at(s - e) - cl.heading_at(s + e), 2 * kPi), 0.0, 1e-8);
    EXPECT_NEAR(cl.curvature_at(s - e), cl.curvature_at(s + e), 1e-8);
    // the end of segment i-1 evaluated in its own parametrization is the start of segment i
    const CurvePoint a = cl.evaluate(i - 1, cl.segments()[i - 1].length_m);
    const CurvePoint b = cl.evaluate(i, 0.0);
    EXPECT_EQ(a.position_m, b.position_m);
    EXPECT_EQ(a.heading_rad, b.heading_rad);
  }
  EXPECT_DOUBLE_EQ(cl.length_m(), 1.0 + 0.4 + 1.2 + 0.3 + 0.8 + 0.4);
  EXPECT_EQ(cl.segment_at(1.2), 1u);
  EXPECT_EQ(cl.segment_at(0.0), 0u);
}

TEST(Centerline, CircleOfFourArcsClosesAndWraps) {
  const double r = 1.5, q = 0.5 * kPi * r;
  const Centerline cl(Pose2{}, {Segment::arc(q, 1 / r), Segment::arc(q, 1 / r), Segment::arc(q, 1 / r),
                                Segment::arc(q, 1 / r)},
                      true);
  EXPECT_LT(cl.closure_error_m(), 1e-12);
  EXPECT_NEAR(cl.end_point().heading_rad, 2 * kPi, 1e-12);
  const double len = cl.length_m();
  EXPECT_NEAR(cl.normalize_station(len + 0.3), 0.3, 1e-12);
  EXPECT_NEAR(cl.normalize_station(-0.3), len - 0.3, 1e-12);
  EXPECT_EQ(cl.normalize_station(len), 0.0);
  EXPECT_LT((cl.position_at(len + 0.3) - cl.position_at(0.3)).norm(), 1e-12);
}

TEST(Centerline, OpenRouteClampsStations) {
  const Centerline cl(Pose2{}, {Segment::line(2.0), Segment::arc(1.0, -1.0)}, false);
  EXPECT_EQ(cl.normalize_station(-1.0), 0.0);
  EXPECT_EQ(cl.normalize_station(10.0), 3.0);
  EXPECT_EQ(cl.position_at(-5.0), Eigen::Vector2d(0, 0));
  EXPECT_LT((cl.position_at(10.0) - cl.end_point().position_m).norm(), 1e-15);
  EXPECT_GT(cl.closure_error_m(), 1.0);
}

}  // namespace
}  // namespace auriga::tracks
