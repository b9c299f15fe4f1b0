// The sign-detection harness (`aurigasim eval signs`): held-out frames rendered with their truth
// boxes, each run through one or more detectors, scored by eval_signs.hpp, written as CSV,
// markdown and gnuplot charts; with two detectors, the paper's Fig. 10B (predicted against true
// distance, detection rate per distance bin, under each lighting).
//
// Held-out frames: the roads are generated from seeds in [2^62, 2^63) that no dataset uses
// (`aurigasim dataset signs` draws its roads from the presets and from generator seeds below
// 10^9; docs/signs.md), the signs are placed by the harness's own stream, and every pose is
// rendered under every lighting asked for, so lightings compare on the same poses.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "auriga/render/camera.hpp"
#include "auriga/sim/eval_signs.hpp"
#include "auriga/sim/scenario.hpp"
#include "auriga/stack/signs.hpp"

namespace auriga::sim {

/// Generator seeds of the evaluation roads are in [2^62, 2^63): road t of an evaluation with
/// seed S is generated with sign_eval_track_seed(S, t, 0), or with attempt 1, 2, ... 7 when the
/// generator cannot satisfy that seed.
inline constexpr std::uint64_t kSignEvalTrackSeedBase = 1ull << 62;
/// 2^62 + ((S * 1024 + t) * 8 + attempt) mod 2^62.
std::uint64_t sign_eval_track_seed(std::uint64_t seed, int track, std::uint64_t attempt);

/// What the harness renders.
struct SignEvalSetup {
  std::uint64_t seed = 1;              // poses, placements and roads derive from it
  int poses = 200;                     // poses, each rendered under every lighting
  double sign_free_fraction = 0.2;     // share of the poses on the same roads without any sign
  int tracks = 4;                      // generated roads the poses are spread over
  std::vector<std::string> lightings = {"nominal", "dim", "bright", "low_sun_glare", "coloured"};
  double min_distance_m = 0.2;         // m, planned distance from the camera to the sign looked at
  double max_distance_m = 2.5;
  double lateral_jitter_m = 0.06;      // m, uniform +- around the driving lane's centre
  double heading_jitter_deg = 8.0;     // deg, uniform +- around the road's heading
  double sign_spacing_m = 3.5;         // m between signs along a road (+- 0.3 m)
  double sign_offset_m = 0.06;         // m beyond the road's right edge (the face centre)
  double sign_height_m = 0.20;         // m, face centre above the ground
  SignIgnoreRule ignore;
  SignMetricsConfig metrics;
};
/// Throws std::invalid_argument naming the field.
void validate(const SignEvalSetup& s);

/// One planned frame.
struct SignEvalPose {
  std::uint64_t frame = 0;             // index over every frame
  std::size_t pose = 0;                // index of the pose (shared by its lightings)
  std::string lighting;
  int track = 0;                       // road index
  std::uint64_t track_seed = 0;        // its generator seed
  bool sign_free = false;
  double station_m = 0.0;              // camera's station on the road's centerline
  double lateral_m = 0.0;              // vehicle origin left of the driving lane's centre
  double heading_deg = 0.0;            // relative to the road, left positive
  int target_prop = -1;                // the sign the pose looks at (-1: none)
  render::VehiclePose vehicle;
};

/// The evaluation's roads, signs, poses and renderers. Frames are planned at construction
/// (deterministic in the setup and the scenario's camera); rendering them one by one in order
/// reuses one renderer per (lighting, road, signs or not).
class SignEvalScenes {
 public:
  /// `base` gives the camera, renderer settings and generator settings. Throws
  /// std::invalid_argument on a bad setup, tracks::GenerationError when a road cannot be made.
  SignEvalScenes(const Scenario& base, const SignEvalSetup& setup);
  ~SignEvalScenes();
  SignEvalScenes(const SignEvalScenes&) = delete;
  SignEvalScenes& operator=(const SignEvalScenes&) = delete;

  const SignEvalSetup& setup() const;
  const std::vector<SignEvalPose>& plan() const;
  /// The props (signs) of road `track`.
  const std::vector<tracks::Prop>& props(int track) const;

  struct Frame {
    cv::Mat image;                     // BGR8, the camera frame
    SignEvalFrame truth;               // frame, lighting, sign_free and truth boxes (no predictions)
  };
  /// Renders planned frame `i`: the image and its truth boxes, ignore rule applied.
  Frame render(std::size_t i);
  /// Truth of planned frame `i` alone (no image).
  SignEvalFrame truth(std::size_t i);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A detector under evaluation.
struct SignEvalModel {
  std::string name;                               // label in outputs ("A", "plain", ...)
  stack::SignDetector* detector = nullptr;        // not owned
  const stack::SignDistanceModel* distance = nullptr;  // not owned; null: no distances
};

/// One detector's results over every planned frame.
struct SignEvalRun {
  std::string name;
  std::string backend;
  std::vector<SignEvalFrame> frames;   // truth and predictions (class ids in stack::SignClass)
  std::vector<double> detect_ms;       // per frame: wall time of detect() (+ distance), not deterministic
  /// The frames of the first `kSignEvalExamplePoses` poses with signs under every lighting, half
  /// size, truth boxes green (ignore boxes grey), detections at the operating point red, with
  /// their class: the contact sheet examples.png.
  std::vector<cv::Mat> examples;
  std::vector<std::uint64_t> example_frames;
};
inline constexpr std::size_t kSignEvalExamplePoses = 3;

/// Progress: frames done, frames in all.
using SignEvalProgress = std::function<void(std::size_t, std::size_t)>;

/// The detector's class index -> stack::SignClass id, by name. Throws std::invalid_argument
/// naming `model_name` and the first name that is not one of the 12 classes.
std::vector<int> map_detector_classes(const std::vector<std::string>& names, const std::string& model_name);

/// Renders every planned frame once and runs every model on it (in order, detect() with
/// stamp = frame index / 30 s). Throws std::invalid_argument for a model whose class names are
/// not the sign classes.
std::vector<SignEvalRun> evaluate_signs(SignEvalScenes& scenes, const std::vector<SignEvalModel>& models,
                                        const SignEvalProgress& progress = {});

/// frames.csv: one row per truth box and per detection.
std::string sign_frames_csv(const SignEvalRun& run, const std::vector<SignEvalPose>& plan, const SignMetricsConfig& c);

/// Writes frames.csv, summary.md, summary.csv, confusion.csv, by_lighting.csv,
/// by_distance.csv, ap_by_lighting.csv, timing.csv, the charts ap_by_lighting.png and
/// distance.png (with their .gp) and the contact sheet examples.png into `dir`; returns the files written. Everything is
/// deterministic but timing.csv and the ms_per_frame column of summary.csv / summary.md.
std::vector<std::filesystem::path> write_sign_eval(const SignEvalRun& run, const std::vector<SignEvalPose>& plan,
                                                   const SignEvalSetup& setup, const std::filesystem::path& dir);

/// Fig. 10B for two (or more) runs on the same frames: fig10b.png (+ fig10b.gp and the data
/// fig10b_points.csv, fig10b_rate.csv) in `dir`: per lighting, predicted against true distance
/// of every matched detection with a distance, and the detection rate per distance bin.
std::vector<std::filesystem::path> write_sign_comparison(const std::vector<SignEvalRun>& runs,
                                                         const SignEvalSetup& setup, const std::filesystem::path& dir);

}  // namespace auriga::sim
