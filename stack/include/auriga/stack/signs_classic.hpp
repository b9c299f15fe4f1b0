// The classic sign detector: its stages, its model and its trainer (OpenCV only, so a robot team
// can retrain it from its own labelled photos without the simulator).
//
//   1. proposals: the frame's band where signs can be (ClassicSignConfig::roi_*), scaled by
//      work_scale, to HSV; one mask per paint colour (red, blue, yellow, green: saturated and
//      not dark) closed by 5x5; every connected component of plausible size and aspect ratio is
//      a proposal with its colour channel. A lit traffic-light lamp is a saturated bright blob of
//      its colour, so it is a proposal of that channel like a sign's paint.
//   2. descriptor: a square crop of the frame around the proposal (1.4x its longer side),
//      32x32 grey HOG (cells 8 px, blocks 16 px, stride 8, 9 bins: 324 values), a hue histogram
//      of its saturated pixels (12 bins), the channel (one-hot), the proposal's aspect ratio and
//      fill, its region's mean saturation and brightness, and the brightness just above and
//      below it (a lamp's housing is dark around it).
//   3. classifier: a random forest (cv::ml::RTrees) over the 12 classes plus a background
//      class; the score of a detection is the fraction of trees that voted for its class.
//      Training: each labelled box's positive is its brightest large proposal (area x mean
//      brightness); the other proposals inside it (an unlit lamp, a fragment of the paint) are
//      background, so they are not reported as a second, misplaced detection.
//   4. box: the proposal box corrected per class by the median offset and scale between the
//      proposals and the truth boxes they were trained on (paint inside a white border, a lamp
//      inside its housing), then per-class NMS.
#pragma once

#include <array>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/ml.hpp>

#include "auriga/stack/signs.hpp"

namespace auriga::stack {

/// Colour channels of the proposals.
enum class PaintChannel : int { Red = 0, Blue, Yellow, Green };
inline constexpr int kPaintChannels = 4;

/// One proposal: a connected colour region, in frame pixels.
struct ClassicSignProposal {
  cv::Rect box;
  int channel = 0;       // PaintChannel
  float fill = 0.0f;     // fraction of the box that is the region
  float saturation = 0.0f;  // mean HSV saturation of the region's pixels, 0..1
  float value = 0.0f;       // mean HSV value (brightness) of the region's pixels, 0..1: a lit lamp is
                            // bright, the unlit ones beside it are the same hue, darker
};

/// Stage 1 on a BGR8 frame. Deterministic; largest regions first, at most c.max_proposals.
std::vector<ClassicSignProposal> classic_sign_proposals(const cv::Mat& frame_bgr, const ClassicSignConfig& c);
/// Stage 2: the descriptor of one proposal (kClassicFeatureSize values).
void classic_sign_features(const cv::Mat& frame_bgr, const ClassicSignProposal& p, float* out);
inline constexpr int kClassicFeatureSize = 324 + 12 + kPaintChannels + 2 + 2 + 2;

/// A trained classic model.
struct ClassicSignModel {
  std::vector<std::string> names;                // class names; the forest's class names.size() is background
  cv::Ptr<cv::ml::RTrees> forest;                 // trained on classic_sign_features
  /// Per class: dx, dy (box centre shift in proposal widths / heights), log width and log
  /// height scale from the proposal box to the sign's box.
  std::vector<std::array<float, 4>> correction;
  ClassicSignConfig proposals;                    // the proposal settings it was trained with
};
/// Writes the model (OpenCV YAML or XML by the file's extension). Throws on a write failure.
void save_classic_sign_model(const ClassicSignModel& m, const std::string& file);
/// Reads it. Throws std::invalid_argument naming the file: missing, unreadable, not a classic
/// sign model, names and forest disagreeing.
ClassicSignModel load_classic_sign_model(const std::string& file);

/// Applies a model to a frame (what the `classic` backend does): every proposal classified,
/// boxes corrected, per-class NMS with the config's thresholds.
std::vector<SignDetection> classic_detect(const ClassicSignModel& m, const cv::Mat& frame_bgr,
                                          const SignsConfig& c);

/// Training settings.
struct ClassicTrainConfig {
  ClassicSignConfig proposals;   // proposal stage used for training (and stored in the model)
  int trees = 120;               // forest size
  int max_depth = 18;            // tree depth
  int min_sample_count = 2;      // smallest node
  double max_negatives_per_positive = 3.0;  // background proposals kept (evenly spaced), per positive
  double match_min_area = 0.03;  // a proposal matches a truth box when its centre is inside it and
  double match_max_area = 1.6;   // its area is within [min, max] x the box's area
};

/// One labelled box of a training image.
struct LabelledBox {
  int class_id = 0;
  cv::Rect2f box;                // px
  bool ignore = false;           // truncated or too small: neither positive nor background
};

/// What training saw.
struct ClassicTrainReport {
  int images = 0;
  int truth_boxes = 0;           // boxes not ignored
  int boxes_with_proposal = 0;   // of those, boxes that had a matching proposal (the recall bound)
  int positives = 0;
  int negatives = 0;             // background samples kept
  int ignored_proposals = 0;     // matched to a box but not its best proposal, or to an ignored box
  double train_accuracy = 0.0;   // on the kept samples
  std::vector<int> per_class;    // positives per class
};

/// Collects samples image by image (nothing but the descriptors is kept), then trains.
class ClassicSignTrainer {
 public:
  ClassicSignTrainer(std::vector<std::string> names, const ClassicTrainConfig& config);
  void add_image(const cv::Mat& frame_bgr, const std::vector<LabelledBox>& boxes);
  /// Trains the forest and the box corrections. Throws std::invalid_argument when no positive
  /// sample was seen.
  ClassicSignModel train(ClassicTrainReport* report = nullptr);

 private:
  std::vector<std::string> names_;
  ClassicTrainConfig config_;
  std::vector<float> positive_features_;
  std::vector<int> positive_labels_;
  std::vector<float> negative_features_;
  std::vector<int> hard_negatives_;   // indices of the second regions inside labelled objects
  std::vector<std::vector<std::array<float, 4>>> offsets_;  // per class
  ClassicTrainReport report_;
};

}  // namespace auriga::stack
