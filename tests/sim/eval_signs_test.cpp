// The sign metrics on hand-made cases whose answers are known by hand (COCO rules).
#include "auriga/sim/eval_signs.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace auriga::sim {
namespace {

SignTruthBox truth(int cls, double x, double y, double w = 40, double h = 40, double dist = 1.0) {
  SignTruthBox t;
  t.class_id = cls;
  t.box = {x, y, w, h};
  t.distance_m = dist;
  return t;
}

SignPrediction det(int cls, float score, double x, double y, double w = 40, double h = 40) {
  SignPrediction p;
  p.class_id = cls;
  p.score = score;
  p.box = {x, y, w, h};
  return p;
}

SignMetricsConfig three_classes() {
  SignMetricsConfig c;
  c.class_count = 3;
  return c;
}

TEST(SignMetrics, PerfectDetectorHasApOneAtEveryThreshold) {
  std::vector<SignEvalFrame> frames(3);
  frames[0].truth = {truth(0, 10, 10), truth(1, 100, 10)};
  frames[0].predictions = {det(0, 0.9f, 10, 10), det(1, 0.8f, 100, 10)};
  frames[1].truth = {truth(2, 50, 60)};
  frames[1].predictions = {det(2, 0.7f, 50, 60)};
  frames[2].sign_free = true;
  const SignMetrics m = compute_sign_metrics(frames, three_classes());
  EXPECT_DOUBLE_EQ(m.map50, 1.0);
  EXPECT_DOUBLE_EQ(m.map50_95, 1.0);
  for (const auto& k : m.classes) {
    EXPECT_DOUBLE_EQ(k.ap50, 1.0);
    EXPECT_DOUBLE_EQ(k.precision, 1.0);
    EXPECT_DOUBLE_EQ(k.recall, 1.0);
  }
  EXPECT_EQ(m.sign_free_frames, 1);
  EXPECT_DOUBLE_EQ(m.fp_per_sign_free_frame, 0.0);
}

// two boxes, three detections, the false one ranked first: precision 0, 1/2, 2/3 at recall
// 0, 1/2, 1; made non-increasing it is 2/3 everywhere, so AP = 2/3
TEST(SignMetrics, FalsePositiveRankedFirstGivesTwoThirds) {
  std::vector<SignEvalFrame> frames(1);
  frames[0].truth = {truth(0, 10, 10), truth(0, 200, 10)};
  frames[0].predictions = {det(0, 0.9f, 400, 300), det(0, 0.8f, 10, 10), det(0, 0.7f, 200, 10)};
  EXPECT_NEAR(average_precision(frames, 0, 0.5), 2.0 / 3.0, 1e-12);
}

// the false one ranked second: precision 1 up to recall 1/2 (51 of the 101 points), then 2/3
TEST(SignMetrics, FalsePositiveRankedSecondGivesKnownAp) {
  std::vector<SignEvalFrame> frames(1);
  frames[0].truth = {truth(0, 10, 10), truth(0, 200, 10)};
  frames[0].predictions = {det(0, 0.9f, 10, 10), det(0, 0.8f, 400, 300), det(0, 0.7f, 200, 10)};
  EXPECT_NEAR(average_precision(frames, 0, 0.5), (51.0 + 50.0 * 2.0 / 3.0) / 101.0, 1e-12);
}

// frames ranked together: the false positive of one frame outranks the hit of another
TEST(SignMetrics, RankingSpansFrames) {
  std::vector<SignEvalFrame> frames(2);
  frames[0].truth = {truth(0, 10, 10)};
  frames[0].predictions = {det(0, 0.5f, 10, 10)};
  frames[1].predictions = {det(0, 0.9f, 10, 10)};
  EXPECT_NEAR(average_precision(frames, 0, 0.5), 0.5, 1e-12);
}

// a 100 px box against one shifted by 16 px: IoU 84/116 = 0.724, a hit at the five thresholds
// 0.50..0.70 and a miss at 0.75..0.95, so AP@0.5 = 1 and mAP@0.5:0.95 = 0.5
TEST(SignMetrics, ShiftedBoxGivesHalfTheCocoMap) {
  std::vector<SignEvalFrame> frames(1);
  frames[0].truth = {truth(0, 100, 100, 100, 100)};
  frames[0].predictions = {det(0, 0.9f, 116, 100, 100, 100)};
  EXPECT_NEAR(box_iou(frames[0].truth[0].box, frames[0].predictions[0].box), 84.0 / 116.0, 1e-12);
  SignMetricsConfig c;
  c.class_count = 1;
  const SignMetrics m = compute_sign_metrics(frames, c);
  EXPECT_DOUBLE_EQ(m.classes[0].ap50, 1.0);
  EXPECT_DOUBLE_EQ(m.map50_95, 0.5);
  ASSERT_EQ(m.classes[0].ap_at.size(), 10u);
  EXPECT_DOUBLE_EQ(m.classes[0].ap_at[4], 1.0);  // 0.70
  EXPECT_DOUBLE_EQ(m.classes[0].ap_at[5], 0.0);  // 0.75
}

// a class without truth has no AP and stays out of the mean; a missed class counts as 0
TEST(SignMetrics, ClassWithoutTruthIsLeftOutOfTheMean) {
  std::vector<SignEvalFrame> frames(1);
  frames[0].truth = {truth(0, 10, 10), truth(1, 100, 10)};
  frames[0].predictions = {det(0, 0.9f, 10, 10), det(2, 0.9f, 200, 200)};
  const SignMetrics m = compute_sign_metrics(frames, three_classes());
  EXPECT_DOUBLE_EQ(m.classes[0].ap50, 1.0);
  EXPECT_DOUBLE_EQ(m.classes[1].ap50, 0.0);
  EXPECT_TRUE(std::isnan(m.classes[2].ap50));
  EXPECT_DOUBLE_EQ(m.map50, 0.5);
  EXPECT_EQ(m.classes[2].fp, 1);
}

// a duplicate detection of one box is a false positive (each truth matches once)
TEST(SignMetrics, DuplicateDetectionIsFalsePositive) {
  std::vector<SignEvalFrame> frames(1);
  frames[0].truth = {truth(0, 10, 10)};
  frames[0].predictions = {det(0, 0.9f, 10, 10), det(0, 0.8f, 12, 10)};
  SignMetricsConfig c;
  c.class_count = 1;
  const SignMetrics m = compute_sign_metrics(frames, c);
  EXPECT_EQ(m.tp, 1);
  EXPECT_EQ(m.fp, 1);
  EXPECT_DOUBLE_EQ(m.precision, 0.5);
  EXPECT_DOUBLE_EQ(m.recall, 1.0);
  EXPECT_DOUBLE_EQ(m.classes[0].ap50, 1.0);  // the false one comes after full recall
}

// an ignore box is neither a miss nor, when found, a false positive; a detection covering it
// by its own area (COCO's crowd rule) is dropped even when the IoU is small
TEST(SignMetrics, IgnoreBoxesAreNeitherMissesNorFalsePositives) {
  std::vector<SignEvalFrame> frames(1);
  SignTruthBox cut = truth(0, 0, 10, 30, 60);
  cut.ignore = true;
  frames[0].truth = {cut, truth(0, 200, 10)};
  frames[0].predictions = {det(0, 0.95f, 5, 20, 10, 10), det(0, 0.9f, 200, 10)};
  SignMetricsConfig c;
  c.class_count = 1;
  const SignMetrics m = compute_sign_metrics(frames, c);
  EXPECT_EQ(m.classes[0].truths, 1);
  EXPECT_EQ(m.classes[0].ignored, 1);
  EXPECT_EQ(m.tp, 1);
  EXPECT_EQ(m.fp, 0);
  EXPECT_EQ(m.fn, 0);
  EXPECT_DOUBLE_EQ(m.classes[0].ap50, 1.0);
  const SignFrameMatches fm = match_frame(frames[0], c);
  EXPECT_EQ(fm.prediction_to_truth[0], -2);
  EXPECT_EQ(fm.prediction_to_truth[1], 1);
}

TEST(SignMetrics, IgnoreRuleMarksCutHiddenAndSmallBoxes) {
  const cv::Size img(640, 480);
  const SignIgnoreRule rule;
  EXPECT_FALSE(is_ignore_box({100, 100, 20, 20}, img, 400, 400, rule));
  EXPECT_TRUE(is_ignore_box({0, 100, 20, 20}, img, 400, 400, rule));     // left edge
  EXPECT_TRUE(is_ignore_box({620, 100, 20, 20}, img, 400, 400, rule));   // right edge
  EXPECT_TRUE(is_ignore_box({100, 100, 20, 20}, img, 120, 400, rule));   // 30 % visible
  EXPECT_FALSE(is_ignore_box({100, 100, 20, 20}, img, 150, 400, rule));  // 38 % visible
  EXPECT_TRUE(is_ignore_box({100, 100, 7, 20}, img, 140, 140, rule));    // 7 px wide: under 8 px
  EXPECT_FALSE(is_ignore_box({100, 100, 8, 8}, img, 64, 64, rule));
}

// the confusion matrix: rows truth (+ background), columns predicted (+ missed)
TEST(SignMetrics, ConfusionCountsSwapsMissesAndBackground) {
  std::vector<SignEvalFrame> frames(2);
  frames[0].truth = {truth(0, 10, 10), truth(1, 100, 10), truth(2, 200, 10)};
  frames[0].predictions = {det(0, 0.9f, 10, 10), det(2, 0.9f, 100, 10), det(1, 0.9f, 400, 400),
                           det(0, 0.2f, 200, 10)};  // under the operating threshold: not counted
  frames[1].truth = {truth(1, 10, 10)};
  frames[1].predictions = {det(1, 0.6f, 10, 10)};
  const SignMetrics m = compute_sign_metrics(frames, three_classes());
  ASSERT_EQ(m.confusion.size(), 4u);
  EXPECT_EQ(m.confusion[0][0], 1);
  EXPECT_EQ(m.confusion[1][2], 1);  // a parking read as priority, say
  EXPECT_EQ(m.confusion[1][1], 1);
  EXPECT_EQ(m.confusion[2][3], 1);  // missed
  EXPECT_EQ(m.confusion[3][1], 1);  // on the background
  int total = 0;
  for (const auto& row : m.confusion)
    for (int v : row) total += v;
  EXPECT_EQ(total, 5);
  // class-aware operating point: the swap is a false positive of 2 and a miss of 1
  EXPECT_EQ(m.classes[1].tp, 1);
  EXPECT_EQ(m.classes[1].fn, 1);
  EXPECT_EQ(m.classes[1].fp, 1);
  EXPECT_EQ(m.classes[2].fp, 1);
  EXPECT_EQ(m.classes[2].fn, 1);
}

TEST(SignMetrics, FalsePositivesPerSignFreeFrameCountOnlyAboveThreshold) {
  std::vector<SignEvalFrame> frames(4);
  for (auto& f : frames) f.sign_free = true;
  frames[0].predictions = {det(0, 0.9f, 10, 10), det(1, 0.6f, 100, 10)};
  frames[1].predictions = {det(0, 0.3f, 10, 10)};
  const SignMetrics m = compute_sign_metrics(frames, three_classes());
  EXPECT_EQ(m.sign_free_frames, 4);
  EXPECT_EQ(m.sign_free_detections, 2);
  EXPECT_DOUBLE_EQ(m.fp_per_sign_free_frame, 0.5);
}

TEST(SignMetrics, DistanceErrorIsRelativeAndBinnedByTruth) {
  std::vector<SignEvalFrame> frames(1);
  const double d_true[] = {0.4, 0.4, 1.0, 1.0, 1.0};
  const double d_pred[] = {0.42, 0.36, 1.1, 1.0, 0.0};
  for (int i = 0; i < 5; ++i) {
    frames[0].truth.push_back(truth(0, 60.0 * i, 10, 40, 40, d_true[i]));
    SignPrediction p = det(0, 0.9f, 60.0 * i, 10);
    p.has_distance = i < 4;
    p.distance_m = d_pred[i];
    frames[0].predictions.push_back(p);
  }
  frames[0].truth.push_back(truth(0, 400, 300, 40, 40, 2.2));  // never found
  SignMetricsConfig c;
  c.class_count = 1;
  c.distance_bins_m = {0.2, 0.5, 1.5, 2.5};
  const SignMetrics m = compute_sign_metrics(frames, c);
  ASSERT_EQ(m.distance_by_bin.size(), 3u);
  // bin 0: errors 0.05 and 0.10
  EXPECT_EQ(m.distance_by_bin[0].truths, 2);
  EXPECT_NEAR(m.distance_by_bin[0].median_rel, 0.075, 1e-12);
  EXPECT_NEAR(m.distance_by_bin[0].p95_rel, 0.05 + 0.95 * 0.05, 1e-12);
  EXPECT_NEAR(m.distance_by_bin[0].mean_signed_rel, -0.025, 1e-12);
  // bin 1: errors 0.1, 0 (the third detection has no distance)
  EXPECT_EQ(m.distance_by_bin[1].truths, 3);
  EXPECT_EQ(m.distance_by_bin[1].detected, 3);
  EXPECT_EQ(m.distance_by_bin[1].with_distance, 2);
  EXPECT_NEAR(m.distance_by_bin[1].median_rel, 0.05, 1e-12);
  EXPECT_EQ(m.distance_by_bin[2].truths, 1);
  EXPECT_EQ(m.distance_by_bin[2].detected, 0);
  EXPECT_TRUE(std::isnan(m.distance_by_bin[2].median_rel));
  EXPECT_EQ(m.distance_target.truths, 5);  // 0.3-1.5 m
  EXPECT_EQ(m.distance_all.with_distance, 4);
}

TEST(SignMetrics, PercentileInterpolatesLikeNumpy) {
  EXPECT_DOUBLE_EQ(percentile({1, 2, 3, 4}, 0.5), 2.5);
  EXPECT_DOUBLE_EQ(percentile({4, 1, 3, 2}, 0.95), 3.85);
  EXPECT_DOUBLE_EQ(percentile({7}, 0.95), 7);
  EXPECT_TRUE(std::isnan(percentile({}, 0.5)));
}

TEST(SignMetrics, ConfigValidationNamesTheField) {
  SignMetricsConfig c;
  c.distance_bins_m = {0.5, 0.3};
  try {
    validate(c);
    FAIL() << "decreasing bins accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("eval.distance_bins_m[1]"), std::string::npos) << e.what();
  }
  c = {};
  c.score_threshold = 1.5;
  EXPECT_THROW(validate(c), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------
// closed-loop sign events
// ---------------------------------------------------------------------------------------------

// the car approaches each sign at 0.5 m/s from 3 m to 0 (ticks of 0.1 s)
std::vector<SignTick> approach(int id, int cls, double t0, std::vector<SignTick> ticks = {}) {
  for (int k = 0; k <= 60; ++k) {
    SignTick t;
    t.t_s = t0 + 0.1 * k;
    t.truth.push_back({id, cls, 3.0 - 0.05 * k});
    ticks.push_back(t);
  }
  return ticks;
}

void observe(std::vector<SignTick>& ticks, double t_s, int cls, double dist) {
  for (auto& t : ticks)
    if (std::abs(t.t_s - t_s) < 1e-9) {
      t.observed.push_back({cls, dist > 0, dist});
      return;
    }
  FAIL() << "no tick at " << t_s;
}

// why: a 6 cm sign half out of the frame 0.5 m away is still seen (session 12: three of the
// YOLO model's closed-loop "false events" were such signs, observed at their true distance)
TEST(SignView, AFaceCountsWhileAnyOfItIsInTheFieldOfView) {
  const double half_fov = 31.0 * M_PI / 180.0;
  const GroundCamera cam{.x_m = 0, .y_m = 0, .yaw_rad = 0, .half_fov_rad = half_fov};
  auto at = [&](double d, double bearing_deg, double face_yaw = M_PI) {
    const double b = bearing_deg * M_PI / 180.0;
    return sign_view_distance(cam, d * std::cos(b), d * std::sin(b), face_yaw, 0.03, 6.0);
  };
  EXPECT_NEAR(at(2.0, 20.0), 2.0, 1e-12);
  // 3 deg past the edge: at 0.5 m the face (3.4 deg each side) still reaches into the view,
  // at 2 m (0.9 deg) it does not
  EXPECT_NEAR(at(0.5, -34.0), 0.5, 1e-12);
  EXPECT_TRUE(std::isnan(at(2.0, -34.0)));
  EXPECT_TRUE(std::isnan(at(0.5, 40.0)));
  // its back (facing away from the camera), beyond the distance, behind the camera
  EXPECT_TRUE(std::isnan(at(2.0, 0.0, 0.0)));
  EXPECT_TRUE(std::isnan(at(6.5, 0.0)));
  EXPECT_TRUE(std::isnan(at(0.5, 179.0, 0.0)));
  // seen edge-on but still turned to the camera (89 deg): in view
  EXPECT_NEAR(at(1.0, 0.0, M_PI - 89.0 * M_PI / 180.0), 1.0, 1e-12);
}

TEST(SignEvents, SignObservedInsideTheWindowIsDetected) {
  auto ticks = approach(7, 0, 0.0);
  observe(ticks, 2.0, 0, 2.1);   // true 2.0 m: outside the window, attributed
  observe(ticks, 4.0, 0, 0.95);  // true 1.0 m: the first detection, 5 % off
  observe(ticks, 4.5, 0, 0.8);
  const SignEventMetrics m = sign_event_metrics(ticks);
  EXPECT_EQ(m.events, 1);
  EXPECT_EQ(m.detected, 1);
  EXPECT_DOUBLE_EQ(m.recall, 1.0);
  EXPECT_DOUBLE_EQ(m.precision, 1.0);
  EXPECT_EQ(m.attributed, 3);
  ASSERT_EQ(m.list.size(), 1u);
  EXPECT_NEAR(m.list[0].first_true_m, 1.0, 1e-9);
  EXPECT_NEAR(m.list[0].first_t_s, 4.0, 1e-9);
  EXPECT_NEAR(m.first_error_median_rel, 0.05, 1e-9);
  EXPECT_NEAR(m.list[0].t_enter_s, 3.0, 1e-9);  // 1.5 m ahead
}

TEST(SignEvents, SignSeenOnlyFarAwayOrTooLateIsMissed) {
  auto ticks = approach(1, 2, 0.0);
  ticks = approach(2, 3, 10.0, ticks);
  observe(ticks, 1.0, 2, 2.5);   // sign 1 seen at 2.5 m only
  observe(ticks, 15.6, 3, 0.2);  // sign 2 at 0.2 m: past the window
  const SignEventMetrics m = sign_event_metrics(ticks);
  EXPECT_EQ(m.events, 2);
  EXPECT_EQ(m.detected, 0);
  EXPECT_DOUBLE_EQ(m.recall, 0.0);
  EXPECT_EQ(m.false_events, 0);
  EXPECT_EQ(m.attributed, 2);
  EXPECT_TRUE(std::isnan(m.first_error_median_rel));
}

TEST(SignEvents, WrongClassAndNoSignAreFalseEventsClusteredInTime) {
  auto ticks = approach(1, 0, 0.0);
  observe(ticks, 4.0, 0, 1.0);   // right
  observe(ticks, 4.1, 5, 0.95);  // wrong class: false
  observe(ticks, 4.2, 5, 0.9);   // the same false event (0.1 s later)
  observe(ticks, 5.0, 5, 0.5);   // a second false event (0.8 s later)
  observe(ticks, 5.1, 0, 2.9);   // right class, distance far from the truth (0.45 m): false
  const SignEventMetrics m = sign_event_metrics(ticks);
  EXPECT_EQ(m.detected, 1);
  EXPECT_EQ(m.false_events, 3);
  EXPECT_DOUBLE_EQ(m.precision, 1.0 / 4.0);
  // each false event's first observation, and the nearest true sign of its class (none: NaN)
  ASSERT_EQ(m.false_list.size(), 3u);
  EXPECT_DOUBLE_EQ(m.false_list[0].t_s, 4.1);
  EXPECT_EQ(m.false_list[0].class_id, 5);
  EXPECT_DOUBLE_EQ(m.false_list[0].distance_m, 0.95);
  EXPECT_TRUE(std::isnan(m.false_list[0].nearest_true_m));
  EXPECT_DOUBLE_EQ(m.false_list[1].t_s, 5.0);
  EXPECT_EQ(m.false_list[2].class_id, 0);
  EXPECT_DOUBLE_EQ(m.false_list[2].distance_m, 2.9);
  EXPECT_NEAR(m.false_list[2].nearest_true_m, 3.0 - 0.05 * 51, 1e-12);
}

TEST(SignEvents, EachLapIsANewEvent) {
  auto ticks = approach(4, 1, 0.0);
  ticks = approach(4, 1, 10.0, ticks);  // the same sign on the next lap
  observe(ticks, 13.2, 1, 1.4);         // detected on the second lap only
  const SignEventMetrics m = sign_event_metrics(ticks);
  EXPECT_EQ(m.events, 2);
  EXPECT_EQ(m.detected, 1);
  EXPECT_DOUBLE_EQ(m.recall, 0.5);
  ASSERT_EQ(m.list.size(), 2u);
  EXPECT_FALSE(m.list[0].detected);
  EXPECT_TRUE(m.list[1].detected);
}

TEST(SignEvents, RunEndingInsideTheWindowCountsOnlyWhenDetected) {
  std::vector<SignTick> ticks;
  for (int k = 0; k < 10; ++k) {
    SignTick t;
    t.t_s = 0.1 * k;
    t.truth.push_back({1, 0, 1.4 - 0.05 * k});
    t.truth.push_back({2, 4, 1.3 - 0.05 * k});
    ticks.push_back(t);
  }
  ticks[5].observed.push_back({4, false, 0.0});  // no distance: nearest sign of its class
  const SignEventMetrics m = sign_event_metrics(ticks);
  EXPECT_EQ(m.events, 1);
  EXPECT_EQ(m.detected, 1);
  EXPECT_EQ(m.list[0].id, 2);
  EXPECT_TRUE(std::isnan(m.list[0].first_observed_m));
}

}  // namespace
}  // namespace auriga::sim
