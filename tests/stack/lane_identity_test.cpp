// Lane identity across frames (stack/src/lane_identity.cpp and its use in fit_lanes): the
// markings remembered from earlier frames, carried through the car's motion, tell which marking
// a lone one is where a single frame cannot.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "auriga/stack/lane.hpp"
#include "lane_synth.hpp"

namespace auriga::stack {
namespace {

constexpr double kHalf = 0.185;  // half the lane width, centre to centre (0.37 m)

BirdsEye geometry(double half_width_m = 0.5) {
  PreprocessConfig c;
  c.birds_eye.y_half_width_m = half_width_m;
  return Preprocessor(c).birds_eye();
}


// pixels of the marking `lateral_m` left of the lane centre on a turn of lane-centre radius
// `radius_m` (> 0 left, 0 straight), seen by a car on the lane centre heading along the road
LaneTrack marking(const BirdsEye& g, double radius_m, double lateral_m, double x_to = 10.0) {
  LaneTrack t;
  t.found = true;
  for (int r = 0; r < g.rows(); ++r) {
    const double x = g.x_of_row(r);
    if (x > x_to) continue;
    double y = lateral_m;
    if (radius_m != 0.0) {
      const double rm = radius_m - lateral_m;  // the marking's own radius (signed)
      if (x >= std::abs(rm)) continue;
      y = radius_m - (rm > 0 ? 1.0 : -1.0) * std::sqrt(rm * rm - x * x);
    }
    const int c = static_cast<int>(std::lround(g.col_of_y(y)));
    if (c >= 0 && c < g.cols()) t.pixels.emplace_back(c, r);
  }
  return t;
}

LaneIdentityConfig identity() { return LaneIdentityConfig{.enabled = true}; }

// the estimate a correctly labelled lone marking gives (what the identity must restore; the
// biased translation itself is off by a few centimetres on a tight turn)
LaneEstimate labelled(const BirdsEye& g, double radius_m, double lateral_m) {
  LaneTracks t;
  (lateral_m > 0 ? t.left : t.right) = marking(g, radius_m, lateral_m, 1.0);
  return fit_lanes(t, g, FitConfig{});
}

// the frame with both markings that the prediction starts from
MarkingPrediction seen(const BirdsEye& g, double radius_m) {
  LaneTracks both;
  both.left = marking(g, radius_m, kHalf, 1.0);
  both.right = marking(g, radius_m, -kHalf, 1.0);
  const LaneEstimate e = fit_lanes(both, g, FitConfig{});
  EXPECT_EQ(e.quality, LaneQuality::BothLanes);
  MarkingPrediction p;
  remember(p, e, identity());
  EXPECT_TRUE(p.left.valid && p.right.valid);
  return p;
}

// driving `distance_m` along a turn of radius R on the lane centre
LaneMotion along(double radius_m, double distance_m) {
  return {.valid = true, .distance_m = distance_m, .heading_rad = radius_m != 0.0 ? distance_m / radius_m : 0.0};
}

// On a 0.7 m left turn the one marking in view is the right one, but the tracker labels it left
// (the single-lane failure: a 37 cm jump of the distance estimate). The markings
// predicted from the frame before put it where the right marking belongs: the biased
// translation goes the right way and the error stays near zero.
TEST(LaneIdentity, OneVisibleMarkingKeepsItsIdentityThroughATurn) {
  const BirdsEye g = geometry();
  const double r = 0.7;
  MarkingPrediction p = seen(g, r);
  propagate(p, along(r, 0.05), identity());
  LaneTracks lone;
  lone.left = marking(g, r, -kHalf, 1.0);  // the right marking, labelled left
  const LaneEstimate alone = fit_lanes(lone, g, FitConfig{});
  ASSERT_EQ(alone.quality, LaneQuality::LeftOnly);
  const LaneEstimate truth = labelled(g, r, -kHalf);
  EXPECT_GT(std::abs(alone.distance_error_m - truth.distance_error_m), 0.3);  // on its own: a lane off
  const LaneIdentityConfig id = identity();
  const LaneEstimate e = fit_lanes(lone, g, FitConfig{}, &p, &id);
  EXPECT_TRUE(e.predicted);
  ASSERT_EQ(e.quality, LaneQuality::RightOnly);
  EXPECT_EQ(e.relabelled, 1);
  EXPECT_NEAR(e.distance_error_m, truth.distance_error_m, 1e-9);
  EXPECT_NEAR(e.distance_error_m, 0.0, 0.08);
  // the right way round nothing changes
  LaneTracks right;
  right.right = marking(g, r, -kHalf, 1.0);
  const LaneEstimate k = fit_lanes(right, g, FitConfig{}, &p, &id);
  EXPECT_EQ(k.quality, LaneQuality::RightOnly);
  EXPECT_EQ(k.relabelled, 0);
}

// Through a dashed gap (frames with no marking at all) the prediction is carried on by the
// motion alone; the first marking after the gap gets its identity from it.
TEST(LaneIdentity, IdentityIsKeptThroughADashedGap) {
  const BirdsEye g = geometry();
  const double r = 0.9;
  const LaneIdentityConfig id = identity();
  MarkingPrediction p = seen(g, r);
  for (int k = 0; k < 4; ++k) {
    propagate(p, along(r, 0.04), id);
    const LaneEstimate none = fit_lanes(LaneTracks{}, g, FitConfig{}, &p, &id);
    EXPECT_EQ(none.quality, LaneQuality::NoLane);
    remember(p, none, id);  // nothing fitted: the memory stays
  }
  ASSERT_TRUE(p.left.valid && p.right.valid);
  propagate(p, along(r, 0.04), id);
  LaneTracks lone;
  lone.right = marking(g, r, kHalf, 1.0);  // the left marking, labelled right
  const LaneEstimate e = fit_lanes(lone, g, FitConfig{}, &p, &id);
  ASSERT_EQ(e.quality, LaneQuality::LeftOnly);
  EXPECT_NEAR(e.distance_error_m, labelled(g, r, kHalf).distance_error_m, 1e-9);
  // beyond max_travel_m without a fit the memory is gone and the frame stands on its own
  for (int k = 0; k < 30; ++k) propagate(p, along(r, 0.04), id);
  EXPECT_FALSE(p.left.valid || p.right.valid);
  EXPECT_EQ(fit_lanes(lone, g, FitConfig{}, &p, &id).quality, LaneQuality::RightOnly);
}

// A dropped frame: the motion of two frame intervals arrives at once and the prediction is
// carried over both, on left and right turns and on a straight.
TEST(LaneIdentity, IdentityIsKeptThroughADroppedFrame) {
  const BirdsEye g = geometry();
  const LaneIdentityConfig id = identity();
  for (double r : {0.7, -0.7, 0.0}) {
    SCOPED_TRACE(r);
    MarkingPrediction p = seen(g, r);
    propagate(p, along(r, 2 * 0.033), id);  // two frames at 0.5 m/s, 30 Hz
    LaneTracks lone;
    lone.left = marking(g, r, -kHalf, 1.0);
    const LaneEstimate e = fit_lanes(lone, g, FitConfig{}, &p, &id);
    ASSERT_EQ(e.quality, LaneQuality::RightOnly);
    EXPECT_NEAR(e.distance_error_m, labelled(g, r, -kHalf).distance_error_m, 1e-9);
  }
  // unknown motion drops the prediction
  MarkingPrediction p = seen(g, 0.0);
  propagate(p, LaneMotion{}, id);
  EXPECT_FALSE(p.any());
}

// The road's edge one lane beyond the left marking is read a lane inward; a marking that is no
// marking of the road near the prediction (half a lane off) keeps the frame's own label.
TEST(LaneIdentity, AMarkingALaneBeyondIsReadInwardAndAnUnexplainedOneKeepsItsLabel) {
  const BirdsEye g = geometry(0.8);  // the road's edge in view
  const LaneIdentityConfig id = identity();
  MarkingPrediction p = seen(g, 0.0);
  propagate(p, along(0.0, 0.05), id);
  LaneTracks edge;
  edge.left = marking(g, 0.0, 3 * kHalf, 1.0);
  const LaneEstimate e = fit_lanes(edge, g, FitConfig{}, &p, &id);
  ASSERT_EQ(e.quality, LaneQuality::LeftOnly);
  EXPECT_EQ(e.left.lanes_shifted, -1);
  EXPECT_NEAR(e.distance_error_m, 0.0, 0.02);
  LaneTracks odd;
  odd.right = marking(g, 0.0, 0.0, 1.0);
  const LaneEstimate o = fit_lanes(odd, g, FitConfig{}, &p, &id);
  EXPECT_EQ(o.quality, LaneQuality::RightOnly);
  EXPECT_EQ(o.relabelled, 0);
}

// One frame that contradicts a fresh prediction (a marking half a lane off: no marking of the
// road) keeps its label for that frame but does not replace the memory, so the next frame is
// still judged against the road's real markings.
TEST(LaneIdentity, AFrameThatContradictsThePredictionDoesNotReplaceIt) {
  const BirdsEye g = geometry();
  const LaneIdentityConfig id = identity();
  MarkingPrediction p = seen(g, 0.0);
  propagate(p, along(0.0, 0.05), id);
  LaneTracks odd;
  odd.right = marking(g, 0.0, 0.0, 1.0);
  const LaneEstimate o = fit_lanes(odd, g, FitConfig{}, &p, &id);
  ASSERT_TRUE(o.valid);
  EXPECT_FALSE(o.right_matched);
  remember(p, o, id);
  ASSERT_TRUE(p.right.valid);
  EXPECT_NEAR(signed_distance(p.right.points, {0.6, 0.0}), 0.185, 0.01);  // still the right marking
  // a matched fit refreshes it
  LaneTracks right;
  right.right = marking(g, 0.0, -kHalf + 0.02, 1.0);
  const LaneEstimate k = fit_lanes(right, g, FitConfig{}, &p, &id);
  EXPECT_TRUE(k.right_matched);
  remember(p, k, id);
  EXPECT_NEAR(signed_distance(p.right.points, {0.6, 0.0}), 0.165, 0.01);
}

TEST(LaneIdentity, SignedDistanceIsLeftPositiveAndExtendsTheEnds) {
  const std::vector<cv::Point2d> line{{0.0, 0.0}, {1.0, 0.0}};
  EXPECT_NEAR(signed_distance(line, {0.5, 0.2}), 0.2, 1e-12);
  EXPECT_NEAR(signed_distance(line, {0.5, -0.3}), -0.3, 1e-12);
  EXPECT_NEAR(signed_distance(line, {3.0, 0.1}), 0.1, 1e-12);   // beyond the far end
  EXPECT_NEAR(signed_distance(line, {-2.0, -0.1}), -0.1, 1e-12);  // before the near end
  EXPECT_TRUE(std::isnan(signed_distance({{0.0, 0.0}}, {0.0, 0.0})));
}

TEST(LaneIdentity, BadConfigIsRejectedWithTheField) {
  LanePipelineConfig c;
  c.identity.gate_m = 0.0;
  try {
    LanePipeline p(c);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("identity.gate_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace auriga::stack
