// Preprocessing of camera frames for lane tracking (paper section 3.1, Fig. 6): undistortion,
// binarization robust to lighting, and the warp to a metric bird's-eye view of the ground.
//
// Frames. The vehicle frame is REP-103: x forward, y left, z up, on the ground plane, origin at the
// point below the vehicle reference (the camera's ground point when the mount offsets are zero).
// Camera internals use OpenCV's convention (x right, y down, z along the optical axis).
//
// The bird's-eye image covers the ground rectangle x in [x_min_m, x_max_m], y in
// [-y_half_width_m, +y_half_width_m] at `m_per_px`: row 0 is the far edge (x_max_m), the bottom row is
// the near edge (x_min_m); column 0 is the left edge (+y_half_width_m), so the image looks like the
// road seen from above with the car driving up the image. `BirdsEye` converts pixels to metres.
//
// Binarization (the choice and why). The road is dark, glossy slate with white 2 cm markings; the
// light changes both the overall level and, through specular glare, makes large smooth bright blobs.
// A global threshold fails on both. We binarize the HLS lightness L with two cues, combined by AND:
//  1. a local threshold against the local background: background = morphological opening of L with a
//     square of side `background_window_m` (about 2.5x a marking width), i.e. the brightness the
//     neighbourhood has once structures narrower than the window are removed; a pixel is a marking
//     candidate if L - background > `contrast_min` and L > `lightness_min`. This is an adaptive
//     threshold (it follows the local level, so dim and bright frames behave alike) that is also
//     width-selective: a glare blob wider than the window survives the opening, so its interior
//     and its rim have L - background ~ 0 and are rejected, where a mean-based adaptive threshold
//     lets the bright rim of every blob through;
//  2. a gradient cue: the Sobel magnitude of L (|gx| + |gy|, divided by 4, so about the lightness step
//     across a sharp edge) must exceed `gradient_min` within `gradient_reach_m` of the pixel. Painted
//     markings have sharp edges; soft light gradients and defocused reflections do not.
// Both cues are evaluated in the bird's-eye image by default (`order = fused`): the window sizes are
// then in metres and the same everywhere, where in the perspective image a marking is 10x wider at
// the bottom than at the top; it is also ~25x fewer pixels. `order = paper` runs the paper's Fig. 6
// order (undistort, binarize the full frame, warp the binary image) for comparison.
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace auriga::stack {

/// Where the camera sits on the vehicle. Yaw and roll are zero (the camera looks straight ahead).
struct MountPose {
  double height_m = 0.20;      // optical centre above the ground
  double pitch_rad = 0.2618;   // downward tilt of the optical axis (15 deg), positive looks down
  double x_m = 0.0;            // optical centre ahead of the vehicle-frame origin
  double y_m = 0.0;            // optical centre left of the vehicle-frame origin
};

/// Pinhole intrinsics with OpenCV's distortion model, and the mount pose.
/// Defaults: the BFMC car's camera (640x480, horizontal FOV 1.0856 rad, 0.2 m high, 15 deg down).
struct CameraModel {
  int width = 640;                 // px, image size the intrinsics belong to
  int height = 480;                // px
  double fx = 530.2;               // px, focal length (320 / tan(1.0856 / 2))
  double fy = 530.2;               // px
  double cx = 319.5;               // px, principal point
  double cy = 239.5;               // px
  /// OpenCV order k1, k2, p1, p2[, k3[, k4, k5, k6]]; empty or zeros: no distortion.
  std::vector<double> distortion;
  MountPose mount;                 // pose on the vehicle
};

/// How the bird's-eye view is built.
enum class BirdsEyeSource {
  CameraModel,   // ground-plane homography from the intrinsics and the mount pose
  PointPairs     // homography from four image points and their ground positions
};

/// The metric bird's-eye region (the region of interest) and its source.
struct BirdsEyeConfig {
  BirdsEyeSource source = BirdsEyeSource::CameraModel;
  double m_per_px = 0.01;          // m/px, ground resolution of the bird's-eye image
  double x_min_m = 0.30;           // m, nearest ground distance shown (bottom row)
  double x_max_m = 1.50;           // m, farthest ground distance shown (top row)
  double y_half_width_m = 0.50;    // m, half width shown on each side of the vehicle x axis
  /// PointPairs only: four points u0,v0,...,u3,v3 in the undistorted image (px)...
  std::vector<double> image_points_px;
  /// ...and their ground positions x0,y0,...,x3,y3 in the vehicle frame (m).
  std::vector<double> ground_points_m;
};

/// Order of the preprocessing stages (see the file comment).
enum class PreprocessOrder {
  Fused,   // one remap raw -> bird's-eye (undistortion folded in), then binarize in bird's-eye
  Paper    // undistort the full frame, binarize it, then warp the binary image (Fig. 6)
};

/// Binarization thresholds (see the file comment). Lightness in 0..255.
struct BinarizeConfig {
  double background_window_m = 0.05;  // m, side of the opening square (> marking width)
  double contrast_min = 30.0;         // lightness levels above the local background
  double lightness_min = 60.0;        // lightness levels, absolute floor
  double gradient_min = 25.0;         // lightness levels, Sobel magnitude / 4
  double gradient_reach_m = 0.015;    // m, how far from a strong edge a marking pixel may be
  bool use_gradient = true;           // false: the local threshold alone
  /// > 0: matte paint inside specular glare, darker than the mirror-like mat around it, is a
  /// marking too: closing(L) - L above this and at most `glare_contrast_max` where closing(L) >
  /// `glare_background_min` (a shallow valley narrower than the window in a bright neighbourhood;
  /// dark objects on a bright floor are deeper). 0: bright markings only (the paper).
  double glare_contrast_min = 0.0;
  double glare_contrast_max = 60.0;     // deeper valleys are dark things, not paint
  double glare_background_min = 200.0;  // lightness the neighbourhood needs for the dark cue
  /// m, how deep the binary image is cleared along the side of the camera's view in the fused
  /// order (at least the border pixel, which the warp blends with the outside). 0.04 is session
  /// 8's 4 cm (2 px + `gradient_reach_m`), which cleared a curve entry's inner marking running
  /// along the side; the paper order always keeps that.
  double view_border_m = 0.01;
};

/// Everything the preprocessing needs.
struct PreprocessConfig {
  CameraModel camera;
  BirdsEyeConfig birds_eye;
  BinarizeConfig binarize;
  PreprocessOrder order = PreprocessOrder::Fused;
};

/// The bird's-eye geometry: pixel <-> vehicle-frame metres, and the ground homography.
class BirdsEye {
 public:
  BirdsEye() = default;
  /// `ground_to_image`: homography from ground (x, y, 1) in metres to undistorted image pixels.
  BirdsEye(const BirdsEyeConfig& config, const cv::Matx33d& ground_to_image);

  int cols() const { return cols_; }
  int rows() const { return rows_; }
  cv::Size size() const { return {cols_, rows_}; }
  double m_per_px() const { return m_per_px_; }
  double x_min_m() const { return x_min_m_; }
  double x_max_m() const { return x_max_m_; }
  double y_half_width_m() const { return y_half_width_m_; }

  /// Vehicle-frame forward distance of the centre of row `row` (fractional rows allowed).
  double x_of_row(double row) const { return x_max_m_ - (row + 0.5) * m_per_px_; }
  /// Vehicle-frame lateral position (left positive) of the centre of column `col`.
  double y_of_col(double col) const { return y_half_width_m_ - (col + 0.5) * m_per_px_; }
  double row_of_x(double x_m) const { return (x_max_m_ - x_m) / m_per_px_ - 0.5; }
  double col_of_y(double y_m) const { return (y_half_width_m_ - y_m) / m_per_px_ - 0.5; }
  /// Column of the vehicle x axis (y = 0), fractional.
  double centre_col() const { return col_of_y(0.0); }
  /// Forward distance of the bottom row: where the distance error is evaluated.
  double x_bottom_m() const { return x_of_row(rows_ - 1); }

  /// Ground (x, y) in metres to undistorted image pixels; false if behind the camera.
  bool ground_to_image(double x_m, double y_m, cv::Point2d& px) const;
  /// Bird's-eye pixel (col, row) to undistorted image pixels.
  cv::Matx33d birds_eye_to_image() const { return bev_to_image_; }
  cv::Matx33d ground_to_image_homography() const { return ground_to_image_; }

 private:
  int cols_ = 0, rows_ = 0;
  double m_per_px_ = 0.01, x_min_m_ = 0.0, x_max_m_ = 0.0, y_half_width_m_ = 0.0;
  cv::Matx33d ground_to_image_ = cv::Matx33d::eye();
  cv::Matx33d bev_to_image_ = cv::Matx33d::eye();
};

/// Camera-model ground homography (ground x, y, 1 in metres -> undistorted pixels).
cv::Matx33d ground_homography(const CameraModel& camera);

/// Preprocessing with everything precomputed at construction (remap tables, masks, kernels).
/// Construction validates the config and throws std::invalid_argument on bad values; the per-frame
/// methods never throw for 8-bit 1- or 3-channel input of the configured size (check `accepts`).
/// Not thread-safe: the per-frame methods reuse internal buffers.
class Preprocessor {
 public:
  explicit Preprocessor(const PreprocessConfig& config);

  const PreprocessConfig& config() const { return config_; }
  const BirdsEye& birds_eye() const { return birds_eye_; }
  /// 255 where the bird's-eye pixel sees the ground inside the camera image, else 0.
  const cv::Mat& valid_mask() const { return valid_mask_; }
  /// The valid mask eroded past the view border: where the binary image can hold paint.
  const cv::Mat& binary_mask() const { return binary_mask_; }
  /// Image size the remap tables are built for.
  cv::Size image_size() const { return {config_.camera.width, config_.camera.height}; }
  /// True if `frame` can be processed: 8-bit, 1 or 3 channels, the configured size.
  bool accepts(const cv::Mat& frame) const;

  /// Undistorted full frame (same intrinsics), through precomputed maps.
  void undistort(const cv::Mat& raw, cv::Mat& out);
  /// Binary (0/255) image of marking candidates; `px_per_m` is the image scale used to convert
  /// the metric window sizes (the bird's-eye scale, or `image_px_per_m()` for full frames).
  /// `outside` (optional, 8-bit, the image's size): 255 where the image holds no view (the
  /// bird's-eye pixels beyond the camera's image), left out of the background morphology.
  void binarize(const cv::Mat& image, double px_per_m, cv::Mat& out, const cv::Mat& outside = cv::Mat());
  /// Undistorted (full) image -> bird's-eye image (bilinear; nearest for binary input if `binary`).
  void warp(const cv::Mat& undistorted, cv::Mat& out, bool binary = false);
  /// Raw (distorted) frame -> bird's-eye image in one remap (undistortion folded in).
  void warp_raw(const cv::Mat& raw, cv::Mat& out);
  /// Full pipeline of the configured order: raw frame -> binary bird's-eye image.
  void run(const cv::Mat& raw, cv::Mat& binary_birds_eye);
  /// Ground (x, y) in the vehicle frame to raw (distorted) image pixels; false if behind the camera.
  bool ground_to_raw(double x_m, double y_m, cv::Point2d& px) const;
  /// Approximate full-frame scale at the middle of the bird's-eye region, px per metre.
  double image_px_per_m() const { return image_px_per_m_; }

 private:
  PreprocessConfig config_;
  BirdsEye birds_eye_;
  cv::Mat undistort_map1_, undistort_map2_;
  cv::Mat warp_map1_, warp_map2_;        // undistorted image -> bird's-eye
  cv::Mat fused_map1_, fused_map2_;      // raw image -> bird's-eye
  cv::Mat valid_mask_, binary_mask_;     // binary_mask_: valid mask eroded past the view border
  cv::Mat outside_mask_;                 // 255 where the bird's-eye pixel sees no image
  double image_px_per_m_ = 1.0;
  // scratch
  cv::Mat hls_, light_, background_, contrast_, gx_, gy_, grad_, gate_, tmp_, undist_, binfull_, closed_, dark_;
  cv::Mat kernel_cache_;
  int kernel_cache_side_ = -1;
};

/// Throws std::invalid_argument "section.field = value: rule" on bad values.
void validate(const MountPose& c);
void validate(const CameraModel& c);
void validate(const BirdsEyeConfig& c);
void validate(const BinarizeConfig& c);
void validate(const PreprocessConfig& c);

template <class Ar> void fields(Ar& ar, MountPose& c) {
  ar("height_m", c.height_m, "m", 0.01, 5.0, "optical centre above the ground");
  ar("pitch_rad", c.pitch_rad, "rad", -0.2, 1.5, "downward tilt of the optical axis");
  ar("x_m", c.x_m, "m", -2.0, 2.0, "optical centre ahead of the vehicle-frame origin");
  ar("y_m", c.y_m, "m", -1.0, 1.0, "optical centre left of the vehicle-frame origin");
}

template <class Ar> void fields(Ar& ar, CameraModel& c) {
  ar("width", c.width, "px", 1, 16384, "image width the intrinsics belong to");
  ar("height", c.height, "px", 1, 16384, "image height the intrinsics belong to");
  ar("fx", c.fx, "px", 1.0, 1e5, "focal length along x");
  ar("fy", c.fy, "px", 1.0, 1e5, "focal length along y");
  ar("cx", c.cx, "px", -1e4, 2e4, "principal point x");
  ar("cy", c.cy, "px", -1e4, 2e4, "principal point y");
  ar("distortion", c.distortion, "", -100.0, 100.0, "OpenCV k1, k2, p1, p2[, k3...]");
  ar("mount", c.mount, "pose of the camera on the vehicle");
}

template <class Ar> void fields(Ar& ar, BirdsEyeConfig& c) {
  ar.choice("source", c.source,
            {{"camera_model", BirdsEyeSource::CameraModel}, {"point_pairs", BirdsEyeSource::PointPairs}},
            "homography from the camera model or from four point pairs");
  ar("m_per_px", c.m_per_px, "m", 0.001, 0.1, "ground resolution of the bird's-eye image");
  ar("x_min_m", c.x_min_m, "m", 0.0, 10.0, "nearest ground distance shown (bottom row)");
  ar("x_max_m", c.x_max_m, "m", 0.01, 20.0, "farthest ground distance shown (top row)");
  ar("y_half_width_m", c.y_half_width_m, "m", 0.01, 10.0, "half width shown each side");
  ar("image_points_px", c.image_points_px, "px", -1e5, 1e5, "point_pairs: u0,v0,..,u3,v3 (undistorted)");
  ar("ground_points_m", c.ground_points_m, "m", -100.0, 100.0, "point_pairs: x0,y0,..,x3,y3 (vehicle frame)");
}

template <class Ar> void fields(Ar& ar, BinarizeConfig& c) {
  ar("background_window_m", c.background_window_m, "m", 0.001, 1.0, "side of the opening square");
  ar("contrast_min", c.contrast_min, "", 0.0, 255.0, "lightness above the local background");
  ar("lightness_min", c.lightness_min, "", 0.0, 255.0, "absolute lightness floor");
  ar("gradient_min", c.gradient_min, "", 0.0, 1020.0, "Sobel magnitude / 4 near a marking pixel");
  ar("gradient_reach_m", c.gradient_reach_m, "m", 0.0, 0.2, "distance to a strong edge");
  ar("use_gradient", c.use_gradient, "", 0, 1, "combine the gradient cue");
  ar("glare_contrast_min", c.glare_contrast_min, "", 0.0, 255.0,
     "dark paint in glare: lightness below the closing (0: off)");
  ar("glare_contrast_max", c.glare_contrast_max, "", 0.0, 255.0, "dark paint in glare: deepest valley taken");
  ar("glare_background_min", c.glare_background_min, "", 0.0, 255.0, "closing's lightness needed for the dark cue");
  ar("view_border_m", c.view_border_m, "m", 0.0, 0.2,
     "fused order: depth cleared along the side of the camera's view (at least 1 px; 0.04 = session 8's 4 cm)");
}

template <class Ar> void fields(Ar& ar, PreprocessConfig& c) {
  ar("camera", c.camera, "camera intrinsics and mount");
  ar("birds_eye", c.birds_eye, "bird's-eye region and homography");
  ar("binarize", c.binarize, "binarization thresholds");
  ar.choice("order", c.order, {{"fused", PreprocessOrder::Fused}, {"paper", PreprocessOrder::Paper}},
            "fused: warp then binarize in bird's-eye; paper: undistort, binarize, warp");
}

}  // namespace auriga::stack
