#include "auriga/sim/eval_signs.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>

namespace auriga::sim {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] void fail(const std::string& field, double value, const std::string& rule) {
  std::string v = std::to_string(value);
  v.erase(v.find_last_not_of('0') + 1);
  if (!v.empty() && v.back() == '.') v.pop_back();
  throw std::invalid_argument(field + " = " + v + ": " + rule);
}

double area(const cv::Rect2d& r) { return r.width > 0 && r.height > 0 ? r.width * r.height : 0.0; }

double intersection(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double w = std::min(a.x + a.width, b.x + b.width) - std::max(a.x, b.x);
  const double h = std::min(a.y + a.height, b.y + b.height) - std::max(a.y, b.y);
  return w > 0 && h > 0 ? w * h : 0.0;
}

// intersection over the detection's own area: COCO's overlap with an iscrowd region
double over_detection(const cv::Rect2d& det, const cv::Rect2d& region) {
  const double a = area(det);
  return a > 0 ? intersection(det, region) / a : 0.0;
}

// detection order: score, then the detection's index (never the container's sort order)
std::vector<int> by_score(const std::vector<SignPrediction>& p) {
  std::vector<int> order(p.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return p[a].score > p[b].score; });
  return order;
}

// the outcome of one detection against the truth of its frame: index of the matched
// non-ignored truth box, -2 on an ignore region, -1 a false positive
int match_one(const SignPrediction& d, const std::vector<SignTruthBox>& truth, std::vector<char>& taken,
              double threshold, bool class_aware) {
  int best = -1;
  double best_iou = threshold;
  for (std::size_t g = 0; g < truth.size(); ++g) {
    const SignTruthBox& t = truth[g];
    if (t.ignore || taken[g] || (class_aware && t.class_id != d.class_id)) continue;
    const double iou = box_iou(d.box, t.box);
    if (iou >= best_iou && (best < 0 || iou > best_iou)) {
      best = static_cast<int>(g);
      best_iou = iou;
    }
  }
  if (best >= 0) {
    taken[static_cast<std::size_t>(best)] = 1;
    return best;
  }
  for (const SignTruthBox& t : truth)
    if (t.ignore && (!class_aware || t.class_id == d.class_id) && over_detection(d.box, t.box) >= threshold) return -2;
  return -1;
}

DistanceStats distance_stats(const std::vector<double>& signed_rel, int truths, int detected) {
  DistanceStats s;
  s.truths = truths;
  s.detected = detected;
  s.with_distance = static_cast<int>(signed_rel.size());
  if (signed_rel.empty()) return s;
  std::vector<double> abs_rel;
  double sum = 0;
  for (double e : signed_rel) {
    abs_rel.push_back(std::abs(e));
    sum += e;
  }
  s.median_rel = percentile(abs_rel, 0.5);
  s.p95_rel = percentile(abs_rel, 0.95);
  s.mean_signed_rel = sum / static_cast<double>(signed_rel.size());
  return s;
}

double ratio(int num, int den) { return den > 0 ? static_cast<double>(num) / den : kNaN; }

}  // namespace

void validate(const SignMetricsConfig& c) {
  if (c.class_count < 1 || c.class_count > 1000) fail("eval.class_count", c.class_count, "must be within [1, 1000]");
  if (!(c.score_threshold >= 0 && c.score_threshold <= 1)) fail("eval.score_threshold", c.score_threshold, "must be within [0, 1]");
  if (!(c.match_iou > 0 && c.match_iou <= 1)) fail("eval.match_iou", c.match_iou, "must be within (0, 1]");
  if (c.distance_bins_m.size() < 2) throw std::invalid_argument("eval.distance_bins_m: needs at least two edges");
  for (std::size_t i = 0; i < c.distance_bins_m.size(); ++i) {
    if (!(c.distance_bins_m[i] >= 0)) fail("eval.distance_bins_m[" + std::to_string(i) + "]", c.distance_bins_m[i], "must be >= 0");
    if (i > 0 && !(c.distance_bins_m[i] > c.distance_bins_m[i - 1]))
      fail("eval.distance_bins_m[" + std::to_string(i) + "]", c.distance_bins_m[i], "edges must increase");
  }
  if (!(c.target_min_m >= 0)) fail("eval.target_min_m", c.target_min_m, "must be >= 0");
  if (!(c.target_max_m > c.target_min_m)) fail("eval.target_max_m", c.target_max_m, "must be greater than eval.target_min_m");
}

bool is_ignore_box(const cv::Rect& box, cv::Size image, int visible_pixels, int projected_pixels,
                   const SignIgnoreRule& rule) {
  const bool cut = box.x <= 0 || box.y <= 0 || box.x + box.width >= image.width || box.y + box.height >= image.height;
  const bool hidden = projected_pixels > 0 && visible_pixels < rule.min_visible_fraction * projected_pixels;
  const bool small = std::min(box.width, box.height) < rule.min_box_px;
  return cut || hidden || small;
}

double box_iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double i = intersection(a, b);
  if (i <= 0) return 0.0;
  return i / (area(a) + area(b) - i);
}

const std::vector<double>& coco_iou_thresholds() {
  static const std::vector<double> t = [] {
    std::vector<double> v;
    for (int i = 0; i < 10; ++i) v.push_back(0.5 + 0.05 * i);
    return v;
  }();
  return t;
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(pos));
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  const double f = pos - static_cast<double>(lo);
  return v[lo] + f * (v[hi] - v[lo]);
}

double average_precision(const std::vector<SignEvalFrame>& frames, int class_id, double iou_threshold) {
  struct Ranked {
    float score;
    std::size_t frame;
    int index;
  };
  std::vector<Ranked> dets;
  int positives = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    for (const SignTruthBox& t : frames[f].truth) positives += (t.class_id == class_id && !t.ignore);
    const auto& p = frames[f].predictions;
    for (std::size_t i = 0; i < p.size(); ++i)
      if (p[i].class_id == class_id) dets.push_back({p[i].score, f, static_cast<int>(i)});
  }
  if (positives == 0) return kNaN;
  // one ranking over every frame: score, then frame, then index
  std::stable_sort(dets.begin(), dets.end(), [](const Ranked& a, const Ranked& b) { return a.score > b.score; });
  std::vector<std::vector<char>> taken(frames.size());
  for (std::size_t f = 0; f < frames.size(); ++f) taken[f].assign(frames[f].truth.size(), 0);
  std::vector<double> recall, precision;
  int tp = 0, fp = 0;
  for (const Ranked& r : dets) {
    const SignEvalFrame& fr = frames[r.frame];
    const int m = match_one(fr.predictions[static_cast<std::size_t>(r.index)], fr.truth, taken[r.frame], iou_threshold, true);
    if (m == -2) continue;
    (m >= 0 ? tp : fp) += 1;
    recall.push_back(static_cast<double>(tp) / positives);
    precision.push_back(static_cast<double>(tp) / (tp + fp));
  }
  for (std::size_t i = precision.size(); i-- > 1;) precision[i - 1] = std::max(precision[i - 1], precision[i]);
  double sum = 0;
  for (int k = 0; k <= 100; ++k) {
    const double r = k / 100.0;
    const auto it = std::lower_bound(recall.begin(), recall.end(), r);
    if (it != recall.end()) sum += precision[static_cast<std::size_t>(it - recall.begin())];
  }
  return sum / 101.0;
}

SignFrameMatches match_frame(const SignEvalFrame& frame, const SignMetricsConfig& c) {
  SignFrameMatches m;
  m.truth.assign(frame.truth.size(), {});
  m.prediction_to_truth.assign(frame.predictions.size(), -3);
  std::vector<char> taken(frame.truth.size(), 0);
  for (int i : by_score(frame.predictions)) {
    const SignPrediction& d = frame.predictions[static_cast<std::size_t>(i)];
    if (d.score < c.score_threshold) continue;
    const int g = match_one(d, frame.truth, taken, c.match_iou, true);
    m.prediction_to_truth[static_cast<std::size_t>(i)] = g;
    if (g >= 0) {
      m.truth[static_cast<std::size_t>(g)].truth_to_prediction = i;
      m.truth[static_cast<std::size_t>(g)].iou = box_iou(d.box, frame.truth[static_cast<std::size_t>(g)].box);
    }
  }
  return m;
}

SignMetrics compute_sign_metrics(const std::vector<SignEvalFrame>& frames, const SignMetricsConfig& c) {
  validate(c);
  const int n = c.class_count;
  SignMetrics out;
  out.frames = static_cast<int>(frames.size());
  out.classes.resize(static_cast<std::size_t>(n));
  out.confusion.assign(static_cast<std::size_t>(n + 1), std::vector<int>(static_cast<std::size_t>(n + 1), 0));
  const std::size_t bins = c.distance_bins_m.size() - 1;
  std::vector<std::vector<double>> bin_err(bins);
  std::vector<int> bin_truths(bins, 0), bin_detected(bins, 0);
  std::vector<double> all_err, target_err;
  int all_truths = 0, all_detected = 0, target_truths = 0, target_detected = 0;

  for (const SignEvalFrame& fr : frames) {
    for (const SignTruthBox& t : fr.truth) {
      if (t.class_id < 0 || t.class_id >= n)
        throw std::invalid_argument("eval signs: frame " + std::to_string(fr.frame) + ": truth class " +
                                    std::to_string(t.class_id) + " beyond the " + std::to_string(n) + " classes");
      auto& k = out.classes[static_cast<std::size_t>(t.class_id)];
      (t.ignore ? k.ignored : k.truths) += 1;
    }
    if (fr.sign_free) {
      ++out.sign_free_frames;
      for (const SignPrediction& d : fr.predictions) out.sign_free_detections += d.score >= c.score_threshold;
    }
    // the operating point, class-aware: precision, recall, distance
    const SignFrameMatches m = match_frame(fr, c);
    for (std::size_t i = 0; i < fr.predictions.size(); ++i) {
      const int g = m.prediction_to_truth[i];
      const int cls = fr.predictions[i].class_id;
      if (cls < 0 || cls >= n) continue;  // counted as background in the confusion below
      if (g >= 0) ++out.classes[static_cast<std::size_t>(cls)].tp;
      else if (g == -1) ++out.classes[static_cast<std::size_t>(cls)].fp;
    }
    for (std::size_t g = 0; g < fr.truth.size(); ++g) {
      const SignTruthBox& t = fr.truth[g];
      if (t.ignore) continue;
      const int p = m.truth[g].truth_to_prediction;
      const bool found = p >= 0;
      double err = kNaN;
      if (found) {
        const SignPrediction& d = fr.predictions[static_cast<std::size_t>(p)];
        if (d.has_distance && t.distance_m > 0) err = (d.distance_m - t.distance_m) / t.distance_m;
      }
      ++all_truths;
      all_detected += found;
      if (!std::isnan(err)) all_err.push_back(err);
      if (t.distance_m >= c.target_min_m && t.distance_m < c.target_max_m) {
        ++target_truths;
        target_detected += found;
        if (!std::isnan(err)) target_err.push_back(err);
      }
      for (std::size_t b = 0; b < bins; ++b) {
        if (t.distance_m >= c.distance_bins_m[b] && t.distance_m < c.distance_bins_m[b + 1]) {
          ++bin_truths[b];
          bin_detected[b] += found;
          if (!std::isnan(err)) bin_err[b].push_back(err);
        }
      }
    }
    // the confusion matrix, class-agnostic
    std::vector<char> taken(fr.truth.size(), 0);
    for (int i : by_score(fr.predictions)) {
      const SignPrediction& d = fr.predictions[static_cast<std::size_t>(i)];
      if (d.score < c.score_threshold) continue;
      const int pred = d.class_id >= 0 && d.class_id < n ? d.class_id : n;
      const int g = match_one(d, fr.truth, taken, c.match_iou, false);
      if (g == -2) continue;
      const int truth = g >= 0 ? fr.truth[static_cast<std::size_t>(g)].class_id : n;
      ++out.confusion[static_cast<std::size_t>(truth)][static_cast<std::size_t>(pred)];
    }
    for (std::size_t g = 0; g < fr.truth.size(); ++g)
      if (!fr.truth[g].ignore && !taken[g]) ++out.confusion[static_cast<std::size_t>(fr.truth[g].class_id)][static_cast<std::size_t>(n)];
  }

  double sum50 = 0, sum5095 = 0;
  int with_ap = 0;
  for (int k = 0; k < n; ++k) {
    SignClassMetrics& m = out.classes[static_cast<std::size_t>(k)];
    m.class_id = k;
    m.fn = m.truths - m.tp;
    m.precision = ratio(m.tp, m.tp + m.fp);
    m.recall = ratio(m.tp, m.truths);
    out.tp += m.tp;
    out.fp += m.fp;
    out.fn += m.fn;
    if (m.truths == 0) continue;
    double s = 0;
    for (double t : coco_iou_thresholds()) {
      m.ap_at.push_back(average_precision(frames, k, t));
      s += m.ap_at.back();
    }
    m.ap50 = m.ap_at.front();
    m.ap50_95 = s / static_cast<double>(m.ap_at.size());
    sum50 += m.ap50;
    sum5095 += m.ap50_95;
    ++with_ap;
  }
  if (with_ap > 0) {
    out.map50 = sum50 / with_ap;
    out.map50_95 = sum5095 / with_ap;
  }
  out.precision = ratio(out.tp, out.tp + out.fp);
  out.recall = ratio(out.tp, out.tp + out.fn);
  out.fp_per_sign_free_frame = ratio(out.sign_free_detections, out.sign_free_frames);
  out.distance_all = distance_stats(all_err, all_truths, all_detected);
  out.distance_target = distance_stats(target_err, target_truths, target_detected);
  for (std::size_t b = 0; b < bins; ++b) out.distance_by_bin.push_back(distance_stats(bin_err[b], bin_truths[b], bin_detected[b]));
  return out;
}

// ---------------------------------------------------------------------------------------------
// closed loop
// ---------------------------------------------------------------------------------------------

void validate(const SignEventConfig& c) {
  if (!(c.window_near_m >= 0)) fail("signs.events.window_near_m", c.window_near_m, "must be >= 0");
  if (!(c.window_far_m > c.window_near_m)) fail("signs.events.window_far_m", c.window_far_m, "must be greater than window_near_m");
  if (!(c.attribution_max_m >= c.window_far_m))
    fail("signs.events.attribution_max_m", c.attribution_max_m, "must be >= window_far_m");
  if (!(c.association_rel > 0)) fail("signs.events.association_rel", c.association_rel, "must be > 0");
  if (!(c.false_event_gap_s >= 0)) fail("signs.events.false_event_gap_s", c.false_event_gap_s, "must be >= 0");
}

double sign_view_distance(const GroundCamera& cam, double x_m, double y_m, double yaw_rad, double half_width_m,
                          double max_distance_m) {
  const double dx = x_m - cam.x_m, dy = y_m - cam.y_m;
  const double fwd = std::cos(cam.yaw_rad) * dx + std::sin(cam.yaw_rad) * dy;
  const double left = -std::sin(cam.yaw_rad) * dx + std::cos(cam.yaw_rad) * dy;
  const double d = std::hypot(dx, dy);
  const bool facing = std::cos(yaw_rad) * -dx + std::sin(yaw_rad) * -dy > 0.0;
  const double half_view = cam.half_fov_rad + std::atan2(half_width_m, std::max(d, 1e-9));
  if (!facing || !(d <= max_distance_m) || fwd <= 0.0 || std::abs(std::atan2(left, fwd)) > half_view)
    return std::numeric_limits<double>::quiet_NaN();
  return d;
}

SignEventMetrics sign_event_metrics(const std::vector<SignTick>& ticks, const SignEventConfig& c) {
  validate(c);
  struct Pass {
    SignEvent ev;
    bool entered = false;
  };
  std::map<int, Pass> open;            // by sign id
  std::map<int, double> last_false_t;  // by class
  SignEventMetrics out;
  int seen_passes = 0;
  std::vector<double> err_rel, err_m;

  auto close = [&](Pass& p, bool complete) {
    seen_passes += p.ev.seen;
    if (!p.entered) return;
    if (!complete && !p.ev.detected) return;
    ++out.events;
    out.detected += p.ev.detected;
    out.list.push_back(p.ev);
  };
  auto in_window = [&](double d) { return d >= c.window_near_m && d <= c.window_far_m; };

  for (const SignTick& tick : ticks) {
    // passes: open on entering the window (or on a first observation), close on leaving it
    std::vector<int> present;
    for (const SignTickTruth& t : tick.truth) {
      present.push_back(t.id);
      auto it = open.find(t.id);
      if (t.distance_ahead_m < c.window_near_m || (t.distance_ahead_m > c.window_far_m && it != open.end() && it->second.entered)) {
        if (it != open.end()) {
          close(it->second, true);
          open.erase(it);
        }
        continue;
      }
      if (in_window(t.distance_ahead_m)) {
        Pass& p = open[t.id];
        p.ev.id = t.id;
        p.ev.class_id = t.class_id;
        if (!p.entered) {
          p.entered = true;
          p.ev.t_enter_s = tick.t_s;
        }
      }
    }
    for (auto it = open.begin(); it != open.end();) {
      if (std::find(present.begin(), present.end(), it->first) == present.end()) {
        close(it->second, true);
        it = open.erase(it);
      } else {
        ++it;
      }
    }
    // observations
    for (const SignTickObservation& o : tick.observed) {
      ++out.observations;
      const SignTickTruth* best = nullptr;
      double best_key = 0;
      for (const SignTickTruth& t : tick.truth) {
        if (t.class_id != o.class_id || !(t.distance_ahead_m > 0) || t.distance_ahead_m > c.attribution_max_m) continue;
        double key = t.distance_ahead_m;
        if (o.has_distance) {
          key = std::abs(o.distance_m - t.distance_ahead_m);
          if (key > c.association_rel * t.distance_ahead_m) continue;
        }
        if (!best || key < best_key || (key == best_key && t.id < best->id)) {
          best = &t;
          best_key = key;
        }
      }
      if (!best) {
        auto lf = last_false_t.find(o.class_id);
        if (lf == last_false_t.end() || tick.t_s - lf->second >= c.false_event_gap_s) {
          ++out.false_events;
          SignFalseEvent f;
          f.t_s = tick.t_s;
          f.class_id = o.class_id;
          if (o.has_distance) f.distance_m = o.distance_m;
          const double ref = o.has_distance ? o.distance_m : 0.0;  // nearest to the observed distance
          for (const SignTickTruth& t : tick.truth)
            if (t.class_id == o.class_id && t.distance_ahead_m > 0 &&
                (std::isnan(f.nearest_true_m) || std::abs(t.distance_ahead_m - ref) < std::abs(f.nearest_true_m - ref)))
              f.nearest_true_m = t.distance_ahead_m;
          out.false_list.push_back(f);
        }
        last_false_t[o.class_id] = tick.t_s;
        continue;
      }
      ++out.attributed;
      // nearer than the window: its pass is closed already (and counted)
      if (best->distance_ahead_m < c.window_near_m) continue;
      Pass& p = open[best->id];
      p.ev.id = best->id;
      p.ev.class_id = best->class_id;
      p.ev.seen = true;
      if (in_window(best->distance_ahead_m) && !p.ev.detected) {
        p.ev.detected = true;
        p.ev.first_t_s = tick.t_s;
        p.ev.first_true_m = best->distance_ahead_m;
        if (o.has_distance) {
          p.ev.first_observed_m = o.distance_m;
          err_m.push_back(std::abs(o.distance_m - best->distance_ahead_m));
          err_rel.push_back(err_m.back() / best->distance_ahead_m);
        }
      }
    }
  }
  for (auto& [id, p] : open) close(p, false);
  std::stable_sort(out.list.begin(), out.list.end(),
                   [](const SignEvent& a, const SignEvent& b) { return a.t_enter_s < b.t_enter_s; });
  out.recall = ratio(out.detected, out.events);
  out.precision = ratio(seen_passes, seen_passes + out.false_events);
  out.first_error_median_rel = percentile(err_rel, 0.5);
  out.first_error_p95_rel = percentile(err_rel, 0.95);
  out.first_error_median_m = percentile(err_m, 0.5);
  return out;
}

}  // namespace auriga::sim
