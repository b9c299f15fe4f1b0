// The classic backend: colour proposals, HOG + colour descriptor, random forest, box correction.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>
#include <stdexcept>

#include <opencv2/imgproc.hpp>
#include <opencv2/ml.hpp>
#include <opencv2/objdetect.hpp>

#include "auriga/stack/signs_classic.hpp"
#include "../storage_guard.hpp"
#include "signs_internal.hpp"

namespace auriga::stack {
namespace {

constexpr int kWindow = 32;                  // px, descriptor window
constexpr double kCropScale = 1.4;           // crop side / proposal's longer side
constexpr int kSatMin = 70, kValMin = 40;    // a pixel is paint when this saturated and this bright

const cv::HOGDescriptor& hog() {
  static const cv::HOGDescriptor h(cv::Size(kWindow, kWindow), cv::Size(16, 16), cv::Size(8, 8), cv::Size(8, 8), 9);
  return h;
}

// the hue ranges (OpenCV hue 0..179) of the four paint channels; red wraps around 0
void channel_mask(const cv::Mat& hsv, int channel, cv::Mat& mask) {
  switch (static_cast<PaintChannel>(channel)) {
    case PaintChannel::Red: {
      cv::Mat hi;
      cv::inRange(hsv, cv::Scalar(0, kSatMin, kValMin), cv::Scalar(10, 255, 255), mask);
      cv::inRange(hsv, cv::Scalar(165, kSatMin, kValMin), cv::Scalar(179, 255, 255), hi);
      mask |= hi;
      break;
    }
    case PaintChannel::Yellow:
      cv::inRange(hsv, cv::Scalar(14, kSatMin, kValMin + 40), cv::Scalar(36, 255, 255), mask);
      break;
    case PaintChannel::Green:
      cv::inRange(hsv, cv::Scalar(40, kSatMin, kValMin), cv::Scalar(95, 255, 255), mask);
      break;
    case PaintChannel::Blue:
      cv::inRange(hsv, cv::Scalar(96, kSatMin, kValMin), cv::Scalar(140, 255, 255), mask);
      break;
  }
}

// the frame's pixels of `r`, padded by replication where r leaves the frame
cv::Mat crop_replicate(const cv::Mat& img, const cv::Rect& r) {
  const cv::Rect inside = r & cv::Rect(0, 0, img.cols, img.rows);
  if (inside.empty()) return cv::Mat(std::max(1, r.height), std::max(1, r.width), img.type(), cv::Scalar::all(0));
  cv::Mat out;
  cv::copyMakeBorder(img(inside), out, inside.y - r.y, r.y + r.height - inside.y - inside.height, inside.x - r.x,
                     r.x + r.width - inside.x - inside.width, cv::BORDER_REPLICATE);
  return out;
}

double mean_grey(const cv::Mat& grey, const cv::Rect& r) {
  const cv::Rect inside = r & cv::Rect(0, 0, grey.cols, grey.rows);
  if (inside.area() == 0) return 0.5;
  return cv::mean(grey(inside))[0] / 255.0;
}

double median(std::vector<float> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

[[noreturn]] void bad_model(const std::string& file, const std::string& what) {
  throw std::invalid_argument(file + ": " + what);
}

class ClassicDetector final : public SignDetector {
 public:
  ClassicDetector(ClassicSignModel model, const SignsConfig& c) : model_(std::move(model)), config_(c) {}
  std::vector<SignDetection> detect(const cv::Mat& frame_bgr, Seconds) override {
    return classic_detect(model_, frame_bgr, config_);
  }
  const std::vector<std::string>& class_names() const override { return model_.names; }
  const char* backend() const override { return "classic"; }

 private:
  ClassicSignModel model_;
  SignsConfig config_;
};

}  // namespace

std::vector<ClassicSignProposal> classic_sign_proposals(const cv::Mat& frame, const ClassicSignConfig& c) {
  std::vector<ClassicSignProposal> out;
  if (frame.empty() || frame.type() != CV_8UC3) return out;
  const int r0 = std::clamp(static_cast<int>(std::floor(c.roi_top * frame.rows)), 0, frame.rows);
  const int r1 = std::clamp(static_cast<int>(std::ceil(c.roi_bottom * frame.rows)), r0, frame.rows);
  if (r1 - r0 < 2) return out;
  const cv::Mat roi = frame(cv::Rect(0, r0, frame.cols, r1 - r0));
  cv::Mat small;
  const double s = c.work_scale;
  // a frame a few pixels wide or tall shrinks to nothing (cv::resize asserts on an empty size):
  // it holds no sign
  if (s < 1.0 && (cvRound(roi.cols * s) < 1 || cvRound(roi.rows * s) < 1)) return out;
  if (s < 1.0)
    cv::resize(roi, small, cv::Size(), s, s, cv::INTER_AREA);
  else
    small = roi;
  const double sx = static_cast<double>(roi.cols) / small.cols, sy = static_cast<double>(roi.rows) / small.rows;
  cv::Mat hsv, mask, labels, stats, centroids;
  cv::cvtColor(small, hsv, cv::COLOR_BGR2HSV);
  // closing bridges the thin white or red strokes that cut a sign's paint in two (a highway
  // exit's diagonal, a one-way arrow's shaft)
  static const cv::Mat kernel = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(5, 5));
  for (int ch = 0; ch < kPaintChannels; ++ch) {
    channel_mask(hsv, ch, mask);
    cv::morphologyEx(mask, mask, cv::MORPH_CLOSE, kernel);
    const int n = cv::connectedComponentsWithStats(mask, labels, stats, centroids, 8, CV_32S);
    for (int i = 1; i < n; ++i) {
      const int x = stats.at<int>(i, cv::CC_STAT_LEFT);
      int y = stats.at<int>(i, cv::CC_STAT_TOP);
      const int w = stats.at<int>(i, cv::CC_STAT_WIDTH);
      int h = stats.at<int>(i, cv::CC_STAT_HEIGHT);
      int area = stats.at<int>(i, cv::CC_STAT_AREA);
      if (2 * h >= 3 * w && h >= 6) {  // taller than 1.5 x its width: a face on its pole?
        // a tinted light can give a grey pole the paint's hue: keep the run of rows around the
        // widest one that are at least 45 % as wide (the face), drop the thin rows (the pole)
        std::vector<int> width(static_cast<std::size_t>(h), 0);
        for (int r = 0; r < h; ++r) {
          const int* lab = labels.ptr<int>(y + r);
          for (int k = x; k < x + w; ++k) width[static_cast<std::size_t>(r)] += lab[k] == i;
        }
        const int widest = static_cast<int>(std::max_element(width.begin(), width.end()) - width.begin());
        const int keep = std::max(1, (width[static_cast<std::size_t>(widest)] * 45 + 99) / 100);
        int top = widest, bottom = widest;
        while (top > 0 && width[static_cast<std::size_t>(top - 1)] >= keep) --top;
        while (bottom + 1 < h && width[static_cast<std::size_t>(bottom + 1)] >= keep) ++bottom;
        if (bottom - top + 1 < h) {
          int kept = 0;
          for (int r = top; r <= bottom; ++r) kept += width[static_cast<std::size_t>(r)];
          y += top;
          h = bottom - top + 1;
          area = kept;
        }
      }
      ClassicSignProposal p;
      p.box = cv::Rect(static_cast<int>(std::floor(x * sx)), r0 + static_cast<int>(std::floor(y * sy)),
                       static_cast<int>(std::ceil(w * sx)), static_cast<int>(std::ceil(h * sy)));
      if (std::max(p.box.width, p.box.height) < c.min_box_px) continue;
      const double aspect = static_cast<double>(w) / h;
      if (aspect < 0.2 || aspect > 5.0) continue;
      p.fill = static_cast<float>(area) / static_cast<float>(w * h);
      if (p.fill < 0.15f) continue;
      double sum_s = 0, sum_v = 0;
      for (int r = y; r < y + h; ++r) {
        const int* lab = labels.ptr<int>(r);
        const auto* px = hsv.ptr<cv::Vec3b>(r);
        for (int k = x; k < x + w; ++k)
          if (lab[k] == i) {
            sum_s += px[k][1];
            sum_v += px[k][2];
          }
      }
      p.saturation = static_cast<float>(sum_s / (255.0 * area));
      p.value = static_cast<float>(sum_v / (255.0 * area));
      p.channel = ch;
      out.push_back(p);
    }
  }
  // largest first; ties by position and channel, so the order is a function of the frame
  std::sort(out.begin(), out.end(), [](const ClassicSignProposal& a, const ClassicSignProposal& b) {
    if (a.box.area() != b.box.area()) return a.box.area() > b.box.area();
    if (a.box.y != b.box.y) return a.box.y < b.box.y;
    if (a.box.x != b.box.x) return a.box.x < b.box.x;
    return a.channel < b.channel;
  });
  if (static_cast<int>(out.size()) > c.max_proposals) out.resize(static_cast<std::size_t>(c.max_proposals));
  return out;
}

void classic_sign_features(const cv::Mat& frame, const ClassicSignProposal& p, float* out) {
  const int side = std::max(2, static_cast<int>(std::lround(kCropScale * std::max(p.box.width, p.box.height))));
  const int cx = p.box.x + p.box.width / 2, cy = p.box.y + p.box.height / 2;
  const cv::Mat crop = crop_replicate(frame, cv::Rect(cx - side / 2, cy - side / 2, side, side));
  cv::Mat win, grey, hsv;
  cv::resize(crop, win, cv::Size(kWindow, kWindow), 0, 0, side > kWindow ? cv::INTER_AREA : cv::INTER_LINEAR);
  cv::cvtColor(win, grey, cv::COLOR_BGR2GRAY);
  std::vector<float> h;
  hog().compute(grey, h);
  std::copy(h.begin(), h.end(), out);
  float* o = out + 324;
  // hue histogram of the window's paint pixels
  cv::cvtColor(win, hsv, cv::COLOR_BGR2HSV);
  std::array<float, 12> hist{};
  int paint = 0;
  for (int r = 0; r < hsv.rows; ++r) {
    const auto* px = hsv.ptr<cv::Vec3b>(r);
    for (int k = 0; k < hsv.cols; ++k) {
      if (px[k][1] < kSatMin || px[k][2] < kValMin) continue;
      hist[static_cast<std::size_t>(std::min(11, px[k][0] / 15))] += 1.0f;
      ++paint;
    }
  }
  for (int k = 0; k < 12; ++k) o[k] = paint > 0 ? hist[static_cast<std::size_t>(k)] / paint : 0.0f;
  o += 12;
  for (int k = 0; k < kPaintChannels; ++k) o[k] = k == p.channel ? 1.0f : 0.0f;
  o += kPaintChannels;
  o[0] = static_cast<float>(std::log(static_cast<double>(p.box.width) / std::max(1, p.box.height)));
  o[1] = p.fill;
  o[2] = p.saturation;
  o[3] = p.value;
  o += 2;
  // brightness just above and below: a lamp sits in a dark housing, a sign face on a thin pole
  cv::Mat frame_grey;
  const cv::Rect band(p.box.x, p.box.y - p.box.height, p.box.width, 3 * p.box.height);
  const cv::Mat band_img = crop_replicate(frame, band);
  cv::cvtColor(band_img, frame_grey, cv::COLOR_BGR2GRAY);
  o[2] = static_cast<float>(mean_grey(frame_grey, cv::Rect(0, 0, p.box.width, p.box.height)));
  o[3] = static_cast<float>(mean_grey(frame_grey, cv::Rect(0, 2 * p.box.height, p.box.width, p.box.height)));
}

std::vector<SignDetection> classic_detect(const ClassicSignModel& m, const cv::Mat& frame, const SignsConfig& c) {
  std::vector<SignDetection> dets;
  if (!m.forest || frame.empty() || frame.type() != CV_8UC3) return dets;
  const ClassicSignConfig& pc = c.classic;
  const auto proposals = classic_sign_proposals(frame, pc);
  if (proposals.empty()) return dets;
  cv::Mat features(static_cast<int>(proposals.size()), kClassicFeatureSize, CV_32F);
  for (int i = 0; i < features.rows; ++i) classic_sign_features(frame, proposals[static_cast<std::size_t>(i)], features.ptr<float>(i));
  cv::Mat votes;
  m.forest->getVotes(features, votes, 0);
  // row 0 holds the class labels of the columns
  const int nc = static_cast<int>(m.names.size());
  const int trees = std::max(1, m.forest->getRoots().empty() ? 1 : static_cast<int>(m.forest->getRoots().size()));
  for (int i = 0; i < features.rows; ++i) {
    int best = -1, best_votes = -1;
    for (int k = 0; k < votes.cols; ++k) {
      const int v = votes.at<int>(i + 1, k);
      if (v > best_votes) {
        best_votes = v;
        best = votes.at<int>(0, k);
      }
    }
    if (best < 0 || best >= nc) continue;  // background
    const auto& p = proposals[static_cast<std::size_t>(i)];
    const auto& cor = m.correction[static_cast<std::size_t>(best)];
    const double w = p.box.width * std::exp(cor[2]), h = p.box.height * std::exp(cor[3]);
    const double bx = p.box.x + p.box.width / 2.0 + cor[0] * p.box.width;
    const double by = p.box.y + p.box.height / 2.0 + cor[1] * p.box.height;
    SignDetection d;
    d.class_id = best;
    d.score = static_cast<float>(best_votes) / static_cast<float>(trees);
    d.box = cv::Rect2f(static_cast<float>(bx - w / 2), static_cast<float>(by - h / 2), static_cast<float>(w),
                       static_cast<float>(h));
    dets.push_back(d);
  }
  return suppress_per_class(std::move(dets), static_cast<float>(c.score_threshold), static_cast<float>(c.nms_iou),
                            c.max_detections, static_cast<float>(c.nms_contained), static_cast<float>(c.nms_cross_iou));
}

// ---------------------------------------------------------------------------------------------
// model file
// ---------------------------------------------------------------------------------------------

void save_classic_sign_model(const ClassicSignModel& m, const std::string& file) {
  cv::FileStorage fs(file, cv::FileStorage::WRITE);
  if (!fs.isOpened()) throw std::runtime_error(file + ": cannot write the model");
  fs << "kind" << "auriga_classic_signs";
  fs << "version" << 1;
  fs << "names" << "[";
  for (const auto& n : m.names) fs << n;
  fs << "]";
  fs << "proposals" << "{"
     << "roi_top" << m.proposals.roi_top << "roi_bottom" << m.proposals.roi_bottom << "work_scale"
     << m.proposals.work_scale << "min_box_px" << m.proposals.min_box_px << "max_proposals"
     << m.proposals.max_proposals << "}";
  cv::Mat cor(static_cast<int>(m.correction.size()), 4, CV_32F);
  for (int i = 0; i < cor.rows; ++i)
    for (int k = 0; k < 4; ++k) cor.at<float>(i, k) = m.correction[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)];
  fs << "correction" << cor;
  fs << "forest" << "{";
  m.forest->write(fs);
  fs << "}";
}

namespace {

ClassicSignModel read_classic_sign_model(const cv::FileStorage& fs, const std::string& file);

// cv::ml reads a forest without checking it, and predict() indexes by its numbers (a fuzzed
// cat_var_count made getVotes() crash): the forest must have the shape this trainer writes, all
// features ordered (numbers), the class the only categorical variable, labels 0..names (the last
// is background)
void check_forest_header(const cv::FileNode& f, const std::string& file, int names) {
  auto integer = [&](const char* key) {
    const cv::FileNode n = f[key];
    if (!n.isInt()) bad_model(file, std::string("forest.") + key + ": expected an integer");
    return static_cast<int>(n);
  };
  auto expect = [&](const char* key, int want) {
    const int got = integer(key);
    if (got != want)
      bad_model(file, std::string("forest.") + key + " = " + std::to_string(got) + ": a classic sign forest has " +
                          std::to_string(want));
  };
  expect("is_classifier", 1);
  expect("var_count", kClassicFeatureSize);
  expect("ord_var_count", kClassicFeatureSize);
  expect("var_all", kClassicFeatureSize + 1);
  expect("cat_var_count", 1);
  std::vector<int> var_type;
  f["var_type"] >> var_type;
  bool ok = static_cast<int>(var_type.size()) == kClassicFeatureSize + 1 && var_type.back() == 1;
  for (int i = 0; ok && i < kClassicFeatureSize; ++i) ok = var_type[static_cast<std::size_t>(i)] == 0;
  if (!ok) bad_model(file, "forest.var_type: expected " + std::to_string(kClassicFeatureSize) + " ordered variables, then the class");
  // cv::ml maps each split's feature through var_idx without a bounds check (a var_idx that
  // leaves out a feature a split uses crashed inside read(): found by fuzzing): the trainer
  // writes every feature, in order
  expect("global_var_idx", 1);
  std::vector<int> var_idx;
  f["var_idx"] >> var_idx;
  ok = static_cast<int>(var_idx.size()) == kClassicFeatureSize;
  for (int i = 0; ok && i < kClassicFeatureSize; ++i) ok = var_idx[static_cast<std::size_t>(i)] == i;
  if (!ok) bad_model(file, "forest.var_idx: expected the features 0.." + std::to_string(kClassicFeatureSize - 1) + " in order");
  // categories: none (every feature is ordered): two zero offsets per feature, no category map
  std::vector<int> cat_ofs;
  f["cat_ofs"] >> cat_ofs;
  ok = static_cast<int>(cat_ofs.size()) == 2 * kClassicFeatureSize;
  for (std::size_t i = 0; ok && i < cat_ofs.size(); ++i) ok = cat_ofs[i] == 0;
  if (!ok) bad_model(file, "forest.cat_ofs: expected " + std::to_string(2 * kClassicFeatureSize) + " zeros (no categorical feature)");
  if (!f["cat_map"].empty()) bad_model(file, "forest.cat_map: a classic sign forest has no categorical feature");
  if (!f["missing_subst"].empty() && (!f["missing_subst"].isSeq() || f["missing_subst"].size() > kClassicFeatureSize + 1u))
    bad_model(file, "forest.missing_subst: expected at most " + std::to_string(kClassicFeatureSize + 1) + " numbers");
  // every split of every tree on one of the features (read() checks var <= var_all only, then
  // indexes a table of var_all entries with it)
  const cv::FileNode trees = f["trees"];
  if (!trees.isSeq()) bad_model(file, "forest.trees: expected a list of trees");
  for (const cv::FileNode& tree : trees) {
    if (!tree.isMap() || !tree["nodes"].isSeq()) bad_model(file, "forest.trees: every tree must be a map with its nodes");
    for (const cv::FileNode& node : tree["nodes"]) {
      if (!node.isMap()) bad_model(file, "forest.trees: every node must be a map");
      const cv::FileNode splits = node["splits"];
      if (splits.empty()) continue;
      if (!splits.isSeq()) bad_model(file, "forest.trees: a node's splits must be a list");
      for (const cv::FileNode& sp : splits) {
        const cv::FileNode var = sp.isMap() ? sp["var"] : cv::FileNode();
        if (!var.isInt() || static_cast<int>(var) < 0 || static_cast<int>(var) >= kClassicFeatureSize)
          bad_model(file, "forest.trees: every split must be on one of the features 0.." +
                              std::to_string(kClassicFeatureSize - 1));
      }
    }
  }
  std::vector<int> labels;
  f["class_labels"] >> labels;
  if (labels.empty()) bad_model(file, "forest.class_labels: expected the class labels");
  for (std::size_t i = 0; i < labels.size(); ++i)
    if (labels[i] < 0 || labels[i] > names || (i > 0 && labels[i] <= labels[i - 1]))
      bad_model(file, "forest.class_labels: expected increasing labels in 0.." + std::to_string(names) +
                          " (the names, then background)");
}

// the trees as read: every index in range, children after their parent (no cycles), splits on
// one of the features (all ordered, by the header)
void check_forest_trees(const cv::ml::RTrees& forest, const std::string& file, int classes) {
  const auto& nodes = forest.getNodes();
  const auto& splits = forest.getSplits();
  const int nn = static_cast<int>(nodes.size()), ns = static_cast<int>(splits.size());
  if (forest.getRoots().empty()) bad_model(file, "forest: no trees");
  for (const int r : forest.getRoots())
    if (r < 0 || r >= nn) bad_model(file, "forest: a tree's root is not one of its nodes");
  for (int i = 0; i < nn; ++i) {
    const auto& n = nodes[static_cast<std::size_t>(i)];
    // predict() counts a vote for the leaf's class in a table of `classes` entries
    if (n.classIdx < 0 || n.classIdx >= classes)
      bad_model(file, "forest: node " + std::to_string(i) + " has norm_class_idx " + std::to_string(n.classIdx) +
                          ": expected 0.." + std::to_string(classes - 1));
    if (n.split < 0) continue;
    if (n.split >= ns || n.left <= i || n.left >= nn || n.right <= i || n.right >= nn)
      bad_model(file, "forest: node " + std::to_string(i) + " refers to a split or child that does not exist");
  }
  for (int i = 0; i < ns; ++i) {
    const auto& sp = splits[static_cast<std::size_t>(i)];
    if (sp.varIdx < 0 || sp.varIdx >= kClassicFeatureSize || (sp.next >= 0 && (sp.next <= i || sp.next >= ns)))
      bad_model(file, "forest: split " + std::to_string(i) + " is not a split on one of the features");
  }
}

}  // namespace

ClassicSignModel load_classic_sign_model(const std::string& file) {
  {
    std::ifstream probe(file);
    if (!probe) bad_model(file, "cannot open the sign model");
  }
  cv::FileStorage fs;
  try {
    if (!detail::open_storage_for_read(file, fs)) bad_model(file, "not an OpenCV YAML file");
  } catch (const cv::Exception& e) {
    bad_model(file, std::string("not an OpenCV YAML file (") + e.msg + ")");
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    // OpenCV's parser lets std::length_error out on some malformed keys (found by fuzzing)
    bad_model(file, std::string("not an OpenCV YAML file (") + e.what() + ")");
  }
  // OpenCV asserts (cv::Exception) on a node of the wrong kind (a key looked up in a list, a
  // matrix whose data does not match its rows x cols): every such file is bad input (found by fuzzing)
  try {
    return read_classic_sign_model(fs, file);
  } catch (const cv::Exception& e) {
    bad_model(file, std::string("not a classic sign model OpenCV can read (") + e.msg + ")");
  }
}

namespace {

ClassicSignModel read_classic_sign_model(const cv::FileStorage& fs, const std::string& file) {
  if (!fs.root().isMap()) bad_model(file, "expected a map with kind: auriga_classic_signs at the top");
  const cv::FileNode kind = fs["kind"];
  if (kind.empty() || !kind.isString() || static_cast<std::string>(kind) != "auriga_classic_signs")
    bad_model(file, "kind: expected auriga_classic_signs (is this a classic sign model? a .onnx goes with "
                    "signs.backend yolo_onnx)");
  ClassicSignModel m;
  const cv::FileNode names = fs["names"];
  if (!names.isSeq() || names.size() == 0) bad_model(file, "names: expected a list of class names");
  for (const auto& n : names) {
    if (!n.isString()) bad_model(file, "names: every entry must be a string");
    m.names.push_back(static_cast<std::string>(n));
  }
  const cv::FileNode p = fs["proposals"];
  if (!p.isMap()) bad_model(file, "proposals: expected a map");
  p["roi_top"] >> m.proposals.roi_top;
  p["roi_bottom"] >> m.proposals.roi_bottom;
  p["work_scale"] >> m.proposals.work_scale;
  p["min_box_px"] >> m.proposals.min_box_px;
  p["max_proposals"] >> m.proposals.max_proposals;
  // the detector runs with these (work_scale 0 made cv::resize assert in detect(), which must not
  // throw: found by fuzzing), so they are held to the ranges of signs.classic
  const ClassicSignConfig& q = m.proposals;
  auto range = [&](const char* key, double v, double lo, double hi) {
    if (!(v >= lo && v <= hi))
      bad_model(file, std::string("proposals.") + key + " = " + std::to_string(v) + ": expected " + std::to_string(lo) +
                          " to " + std::to_string(hi));
  };
  range("roi_top", q.roi_top, 0.0, 1.0);
  range("roi_bottom", q.roi_bottom, 0.0, 1.0);
  if (q.roi_bottom <= q.roi_top) bad_model(file, "proposals.roi_bottom: must be greater than proposals.roi_top");
  range("work_scale", q.work_scale, 0.1, 1.0);
  range("min_box_px", q.min_box_px, 1, 1000);
  range("max_proposals", q.max_proposals, 1, 1000);
  cv::Mat cor;
  {
    // the declared size first: OpenCV allocates rows x cols before it reads the data (`rows: z2`
    // ran out of memory: found by fuzzing)
    const cv::FileNode n = fs["correction"];
    const std::string want = "correction: expected a " + std::to_string(m.names.size()) + "x4 float matrix (one row per name)";
    if (!n.isMap() || !n["rows"].isInt() || !n["cols"].isInt() || !n["data"].isSeq()) bad_model(file, want);
    if (static_cast<int>(n["rows"]) != static_cast<int>(m.names.size()) || static_cast<int>(n["cols"]) != 4 ||
        n["data"].size() != 4 * m.names.size())
      bad_model(file, want);
    n >> cor;
  }
  if (cor.rows != static_cast<int>(m.names.size()) || cor.cols != 4 || cor.type() != CV_32F)
    bad_model(file, "correction: expected a " + std::to_string(m.names.size()) + "x4 float matrix (one row per name)");
  for (int i = 0; i < cor.rows; ++i) {
    for (int j = 0; j < 4; ++j)
      if (!(std::abs(cor.at<float>(i, j)) <= 10.0f))  // e^10: no box is corrected by more
        bad_model(file, "correction: row " + std::to_string(i) + " has a value that is not finite or beyond +-10");
    m.correction.push_back({cor.at<float>(i, 0), cor.at<float>(i, 1), cor.at<float>(i, 2), cor.at<float>(i, 3)});
  }
  const cv::FileNode forest = fs["forest"];
  if (!forest.isMap()) bad_model(file, "forest: expected the trained random forest");
  check_forest_header(forest, file, static_cast<int>(m.names.size()));
  try {
    m.forest = cv::ml::RTrees::create();
    m.forest->read(forest);
  } catch (const cv::Exception& e) {
    bad_model(file, std::string("forest: unreadable (") + e.msg + ")");
  }
  if (!m.forest->isTrained() || !m.forest->isClassifier()) bad_model(file, "forest: not a trained classifier");
  if (m.forest->getVarCount() != kClassicFeatureSize)
    bad_model(file, "forest: expects " + std::to_string(m.forest->getVarCount()) + " features, this build computes " +
                        std::to_string(kClassicFeatureSize));
  check_forest_trees(*m.forest, file, static_cast<int>(forest["class_labels"].size()));
  return m;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// training
// ---------------------------------------------------------------------------------------------

ClassicSignTrainer::ClassicSignTrainer(std::vector<std::string> names, const ClassicTrainConfig& config)
    : names_(std::move(names)), config_(config), offsets_(names_.size()) {
  report_.per_class.assign(names_.size(), 0);
}

void ClassicSignTrainer::add_image(const cv::Mat& frame, const std::vector<LabelledBox>& boxes) {
  ++report_.images;
  const auto proposals = classic_sign_proposals(frame, config_.proposals);
  // each proposal's box: the truth box whose centre test and area ratio it passes (largest first)
  std::vector<int> match(proposals.size(), -1);
  std::vector<int> best(boxes.size(), -1);
  for (std::size_t i = 0; i < proposals.size(); ++i) {
    const auto& p = proposals[i];
    const cv::Point2f c(p.box.x + p.box.width / 2.0f, p.box.y + p.box.height / 2.0f);
    for (std::size_t b = 0; b < boxes.size(); ++b) {
      const auto& t = boxes[b].box;
      if (!t.contains(c)) continue;
      const double ratio = static_cast<double>(p.box.area()) / std::max(1.0f, t.area());
      if (ratio < config_.match_min_area || ratio > config_.match_max_area) continue;
      match[i] = static_cast<int>(b);
      auto weight = [&](int k) {
        const auto& q = proposals[static_cast<std::size_t>(k)];
        return q.box.area() * q.value;
      };
      if (!boxes[b].ignore && (best[b] < 0 || weight(static_cast<int>(i)) > weight(best[b]))) best[b] = static_cast<int>(i);
      break;
    }
  }
  for (const auto& b : boxes)
    if (!b.ignore) ++report_.truth_boxes;
  std::vector<float> f(kClassicFeatureSize);
  for (std::size_t i = 0; i < proposals.size(); ++i) {
    const auto& p = proposals[i];
    if (match[i] >= 0) {
      const auto& t = boxes[static_cast<std::size_t>(match[i])];
      if (t.ignore || t.class_id < 0 || t.class_id >= static_cast<int>(names_.size())) {
        ++report_.ignored_proposals;
        continue;
      }
      if (best[static_cast<std::size_t>(match[i])] != static_cast<int>(i)) {
        // a second region inside a labelled object: background, not a misplaced duplicate
        classic_sign_features(frame, p, f.data());
        negative_features_.insert(negative_features_.end(), f.begin(), f.end());
        hard_negatives_.push_back(static_cast<int>(negative_features_.size() / kClassicFeatureSize) - 1);
        continue;
      }
      classic_sign_features(frame, p, f.data());
      positive_features_.insert(positive_features_.end(), f.begin(), f.end());
      positive_labels_.push_back(t.class_id);
      ++report_.per_class[static_cast<std::size_t>(t.class_id)];
      ++report_.boxes_with_proposal;
      const float pcx = p.box.x + p.box.width / 2.0f, pcy = p.box.y + p.box.height / 2.0f;
      offsets_[static_cast<std::size_t>(t.class_id)].push_back(
          {(t.box.x + t.box.width / 2 - pcx) / p.box.width, (t.box.y + t.box.height / 2 - pcy) / p.box.height,
           std::log(t.box.width / p.box.width), std::log(t.box.height / p.box.height)});
    } else {
      classic_sign_features(frame, p, f.data());
      negative_features_.insert(negative_features_.end(), f.begin(), f.end());
    }
  }
}

ClassicSignModel ClassicSignTrainer::train(ClassicTrainReport* report) {
  const int np = static_cast<int>(positive_labels_.size());
  if (np == 0) throw std::invalid_argument("training: no proposal matched a labelled box (no positive sample)");
  const int nn_all = static_cast<int>(negative_features_.size() / kClassicFeatureSize);
  const int nn = std::min(nn_all, static_cast<int>(std::ceil(config_.max_negatives_per_positive * np)));
  cv::Mat samples_all(np + nn, kClassicFeatureSize, CV_32F);
  cv::Mat labels_all(np + nn, 1, CV_32S);
  cv::Mat samples = samples_all, labels = labels_all;
  for (int i = 0; i < np; ++i) {
    std::copy_n(positive_features_.data() + static_cast<std::size_t>(i) * kClassicFeatureSize, kClassicFeatureSize,
                samples.ptr<float>(i));
    labels.at<int>(i) = positive_labels_[static_cast<std::size_t>(i)];
  }
  // background samples: every second region inside an object, then the rest evenly spaced
  // over everything seen (deterministic)
  std::vector<int> picked = hard_negatives_;
  if (static_cast<int>(picked.size()) > nn) picked.resize(static_cast<std::size_t>(nn));
  std::vector<char> is_hard(static_cast<std::size_t>(nn_all), 0);
  for (int h : picked) is_hard[static_cast<std::size_t>(h)] = 1;
  const int rest = nn - static_cast<int>(picked.size());
  std::vector<int> easy;
  for (int k = 0; k < nn_all; ++k)
    if (!is_hard[static_cast<std::size_t>(k)]) easy.push_back(k);
  for (int j = 0; j < rest && !easy.empty(); ++j)
    picked.push_back(easy[static_cast<std::size_t>(static_cast<long long>(j) * static_cast<long long>(easy.size()) / rest)]);
  const int nn_used = static_cast<int>(picked.size());
  samples = samples_all.rowRange(0, np + nn_used);
  labels = labels_all.rowRange(0, np + nn_used);
  for (int j = 0; j < nn_used; ++j) {
    std::copy_n(negative_features_.data() + static_cast<std::size_t>(picked[static_cast<std::size_t>(j)]) * kClassicFeatureSize,
                kClassicFeatureSize, samples.ptr<float>(np + j));
    labels.at<int>(np + j) = static_cast<int>(names_.size());
  }
  ClassicSignModel m;
  m.names = names_;
  m.proposals = config_.proposals;
  m.forest = cv::ml::RTrees::create();
  m.forest->setMaxDepth(config_.max_depth);
  m.forest->setMinSampleCount(config_.min_sample_count);
  m.forest->setCalculateVarImportance(false);
  m.forest->setActiveVarCount(0);
  m.forest->setTermCriteria(cv::TermCriteria(cv::TermCriteria::MAX_ITER, config_.trees, 0));
  cv::Mat var_type(kClassicFeatureSize + 1, 1, CV_8U, cv::Scalar(cv::ml::VAR_ORDERED));
  var_type.at<uchar>(kClassicFeatureSize) = cv::ml::VAR_CATEGORICAL;
  m.forest->train(cv::ml::TrainData::create(samples, cv::ml::ROW_SAMPLE, labels, cv::noArray(), cv::noArray(),
                                            cv::noArray(), var_type));
  m.correction.assign(names_.size(), {0, 0, 0, 0});
  for (std::size_t c = 0; c < names_.size(); ++c) {
    for (int k = 0; k < 4; ++k) {
      std::vector<float> v;
      v.reserve(offsets_[c].size());
      for (const auto& o : offsets_[c]) v.push_back(o[static_cast<std::size_t>(k)]);
      m.correction[c][static_cast<std::size_t>(k)] = static_cast<float>(median(std::move(v)));
    }
  }
  report_.positives = np;
  report_.negatives = nn_used;
  cv::Mat pred;
  m.forest->predict(samples, pred);
  int right = 0;
  for (int i = 0; i < samples.rows; ++i) right += static_cast<int>(std::lround(pred.at<float>(i))) == labels.at<int>(i);
  report_.train_accuracy = static_cast<double>(right) / samples.rows;
  if (report) *report = report_;
  return m;
}

namespace detail {

std::unique_ptr<SignDetector> make_classic_detector(const SignsConfig& c) {
  ClassicSignModel m = load_classic_sign_model(c.model);
  SignsConfig cc = c;
  // the proposal stage the model was trained with, unless the config narrows the band itself
  cc.classic.work_scale = m.proposals.work_scale;
  return std::make_unique<ClassicDetector>(std::move(m), cc);
}

}  // namespace detail
}  // namespace auriga::stack
