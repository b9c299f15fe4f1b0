// `aurigasim dataset signs`: a YOLO-format (Ultralytics) dataset of the 12 sign classes
// (stack/signs.hpp), rendered on generated tracks and presets under the five lighting presets,
// plus the paper's augmentation (section 3.3.1, CutMix-style: sign and light crops with alpha
// pasted onto sign-free frames and photos, with flips for flip-safe classes, rotation, shear,
// brightness/contrast, saturation/hue, noise, random erasing filled with noise).
//
//   DIR/images/{train,val,test}/NNNNNN.png   DIR/labels/{train,val,test}/NNNNNN.txt
//   DIR/data.yaml   DIR/manifest.csv   DIR/recipe.yaml
//
// Every range is a key of the recipe (DatasetRecipe, a fields() struct: YAML with unknown keys
// rejected). The same options, recipe and seed give the same bytes (whatever --jobs is).
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace auriga::sim {

/// The rendered part: worlds (a track with signs and lights beside it, one lighting) and the
/// camera poses in them.
struct RenderedRecipe {
  int images_per_world = 20;                 // frames rendered in one world before the next
  double generated_track_fraction = 0.7;     // worlds on generated tracks (the rest: the presets)
  int props_per_world = 14;                  // signs and lights placed along the track
  double light_fraction = 0.25;              // share of the props that are traffic lights (3 of 12 classes)
  double min_spacing_m = 0.7;                // m, along the road between two props
  std::array<double, 2> distance_m = {0.2, 2.5};       // m, camera to the target prop along the lane
  std::array<double, 2> face_height_m = {0.18, 0.22};  // m, sign face centre above the ground (BFMC ~0.20)
  std::array<double, 2> edge_offset_m = {0.04, 0.12};  // m, pole beyond the road's outer edge (right side)
  double sign_yaw_jitter_deg = 12.0;         // deg, a prop's face turned off the road's normal by up to this
  double lateral_jitter_m = 0.07;            // m, camera off the lane centre by up to this
  double heading_jitter_deg = 10.0;          // deg, camera heading off the road's by up to this
  double light_azimuth_jitter_deg = 45.0;    // deg, the preset's sun azimuth turned by up to this
  std::array<double, 2> exposure_gain = {0.85, 1.15};  // the preset's exposure scaled in this range
  double obstacle_p = 0.3;                   // chance per world of a parked box that may hide props
  double turned_away_p = 0.0;                // chance per prop of facing away from the traffic (a sign's
                                             // back, a light's housing without lamps: negatives)
  int pedestrians_per_world = 0;             // pedestrian dolls in and beside the road near the props
                                             // (random clothes, heading, gait): unlabelled distractors
  double lamp_coloured_shirt_p = 0.0;        // chance per doll of a shirt in a lamp's colour (red,
                                             // amber like the closed loop's default doll, green)
  double near_pedestrian_p = 0.0;            // chance per rendered frame that one of the world's dolls
                                             // stands close before the camera, at or across the edge
                                             // of the view (cut by the frame: the crosswalk's doll)
  int parked_boxes_per_world = 0;            // boxes (parked cars, obstacles) anywhere along the road, on
                                             // its shoulders and in the other lane, half of them in a
                                             // sign's colour (red, blue, yellow, green, white): negatives
  std::vector<std::string> lightings;        // lighting presets the worlds cycle through (empty: all five)
};
template <class Ar>
void fields(Ar& ar, RenderedRecipe& c) {
  ar("images_per_world", c.images_per_world, "", 1, 10000, "frames rendered per world (track, props, lighting)");
  ar("generated_track_fraction", c.generated_track_fraction, "", 0, 1, "share of worlds on generated tracks (else presets)");
  ar("props_per_world", c.props_per_world, "", 1, 200, "signs and traffic lights along the track");
  ar("light_fraction", c.light_fraction, "", 0, 1, "share of props that are traffic lights");
  ar("min_spacing_m", c.min_spacing_m, "m", 0.1, 10, "spacing of props along the road");
  ar("distance_m", c.distance_m, "m", 0.05, 20, "camera to the target prop along the lane [min, max]");
  ar("face_height_m", c.face_height_m, "m", 0.05, 1, "sign face centre height [min, max]");
  ar("edge_offset_m", c.edge_offset_m, "m", 0, 1, "pole beyond the road's right edge [min, max]");
  ar("sign_yaw_jitter_deg", c.sign_yaw_jitter_deg, "deg", 0, 60, "face turned off the road normal by up to this");
  ar("lateral_jitter_m", c.lateral_jitter_m, "m", 0, 0.5, "camera off the lane centre by up to this");
  ar("heading_jitter_deg", c.heading_jitter_deg, "deg", 0, 45, "camera heading off the road by up to this");
  ar("light_azimuth_jitter_deg", c.light_azimuth_jitter_deg, "deg", 0, 180, "sun azimuth turned by up to this");
  ar("exposure_gain", c.exposure_gain, "", 0.1, 10, "preset exposure scaled in [min, max]");
  ar("obstacle_p", c.obstacle_p, "", 0, 1, "chance per world of a parked box near the props");
  ar("turned_away_p", c.turned_away_p, "", 0, 1,
     "chance per prop of facing away from the traffic: its back (a sign's grey plate, a light's housing "
     "without lamps) is seen and not labelled");
  ar("pedestrians_per_world", c.pedestrians_per_world, "", 0, 100,
     "pedestrian dolls (the closed loop's figure, random clothes, heading and gait) on and beside the road "
     "before the props: seen, not labelled (a yellow shirt is not a yellow light)");
  ar("lamp_coloured_shirt_p", c.lamp_coloured_shirt_p, "", 0, 1,
     "chance per doll that its shirt takes a lamp's colour (red, amber as the closed loop's default doll, "
     "green; jittered): the hardest negatives for a traffic-light class");
  ar("near_pedestrian_p", c.near_pedestrian_p, "", 0, 1,
     "chance per rendered frame that one of the world's dolls (needs pedestrians_per_world >= 1) stands "
     "0.3-1.5 m before the camera, from mid-view to across the edge of the frame, so that the frame cuts it");
  ar("parked_boxes_per_world", c.parked_boxes_per_world, "", 0, 200,
     "boxes (parked cars, obstacles) along the road on its shoulders and in the other lane, half in a "
     "sign's colour: seen, not labelled (a red box is not a stop sign)");
  ar("lightings", c.lightings, "lighting presets the worlds cycle through (empty: all five)");
}

/// The paper's augmentation (section 3.3.1). Each transform is off at its identity value
/// (0 for the +-ranges, [1, 1] for the gains, p = 0).
struct AugmentRecipe {
  double fraction = 0.5;                     // share of the images made by augmentation (--augment paper)
  std::array<int, 2> objects = {1, 4};       // crops pasted per image [min, max]
  std::array<double, 2> size_px = {14, 150}; // px, height of a pasted crop (log-uniform), at the output size
  double photo_background_p = 0.5;           // with --backgrounds: chance of a photo instead of a rendered frame
  double flip_p = 0.5;                       // horizontal flip, flip-safe classes only
  double rotation_deg = 15.0;                // in-plane rotation in [-r, r]
  double shear_deg = 10.0;                   // horizontal shear in [-s, s]
  double brightness = 40.0;                  // 8-bit levels added in [-b, b]
  std::array<double, 2> contrast = {0.7, 1.3};    // gain about mid-grey
  std::array<double, 2> saturation = {0.6, 1.4};  // HSV saturation gain
  double hue_deg = 8.0;                      // HSV hue shift in [-h, h]
  double noise_p = 0.5;                      // chance of Gaussian noise on the whole image
  std::array<double, 2> noise_sigma = {2.0, 12.0};  // its standard deviation, 8-bit levels
  double erase_p = 0.3;                      // chance per crop of a random erasing
  std::array<double, 2> erase_area = {0.05, 0.3};   // erased share of the crop's box
  double erase_noise_sigma = 20.0;           // fill: noise of this sigma around the erased area's mean colour
};
template <class Ar>
void fields(Ar& ar, AugmentRecipe& c) {
  ar("fraction", c.fraction, "", 0, 1, "share of images made by augmentation");
  ar("objects", c.objects, "", 1, 20, "crops pasted per image [min, max]");
  ar("size_px", c.size_px, "px", 4, 2000, "pasted crop height, log-uniform [min, max]");
  ar("photo_background_p", c.photo_background_p, "", 0, 1, "chance of a --backgrounds photo (else a rendered frame)");
  ar("flip_p", c.flip_p, "", 0, 1, "horizontal flip chance (flip-safe classes only)");
  ar("rotation_deg", c.rotation_deg, "deg", 0, 90, "in-plane rotation in [-r, r]");
  ar("shear_deg", c.shear_deg, "deg", 0, 45, "horizontal shear in [-s, s]");
  ar("brightness", c.brightness, "DN", 0, 255, "levels added in [-b, b]");
  ar("contrast", c.contrast, "", 0.05, 5, "contrast gain [min, max]");
  ar("saturation", c.saturation, "", 0, 5, "saturation gain [min, max]");
  ar("hue_deg", c.hue_deg, "deg", 0, 180, "hue shift in [-h, h]");
  ar("noise_p", c.noise_p, "", 0, 1, "chance of image noise");
  ar("noise_sigma", c.noise_sigma, "DN", 0, 128, "noise standard deviation [min, max]");
  ar("erase_p", c.erase_p, "", 0, 1, "random erasing chance per crop");
  ar("erase_area", c.erase_area, "", 0, 1, "erased share of the crop's box [min, max]");
  ar("erase_noise_sigma", c.erase_noise_sigma, "DN", 0, 128, "erasing fill: noise around the area's mean colour");
}

/// Which boxes go into the label files (all are in the manifest).
struct LabelRecipe {
  int min_box_px = 8;                  // px: a box whose shorter side is smaller is flagged small and not labelled
  double min_visible_fraction = 0.35;  // a face more hidden than this (visible / projected pixels) is flagged
                                       // occluded and not labelled
};
template <class Ar>
void fields(Ar& ar, LabelRecipe& c) {
  ar("min_box_px", c.min_box_px, "px", 0, 1000, "shorter box side under this: flagged small, not labelled");
  ar("min_visible_fraction", c.min_visible_fraction, "", 0, 1,
     "visible share of a face under this: flagged occluded, not labelled");
}

struct DatasetRecipe {
  RenderedRecipe rendered;
  AugmentRecipe augment;
  LabelRecipe labels;
};
template <class Ar>
void fields(Ar& ar, DatasetRecipe& c) {
  ar("rendered", c.rendered, "rendered frames: worlds, props, poses, lighting");
  ar("augment", c.augment, "the paper's augmentation (section 3.3.1)");
  ar("labels", c.labels, "which boxes are written to the label files");
}
/// Throws std::invalid_argument "recipe.section.key = value: rule" (min > max and the like).
void validate(const DatasetRecipe& r);
/// Reads a recipe YAML; errors (ScenarioError) name file:line:column and the key path.
DatasetRecipe load_recipe(const std::string& file);
/// The recipe as YAML, every key with its value.
std::string recipe_yaml(const DatasetRecipe& r);

struct DatasetOptions {
  std::filesystem::path out;
  int images = 100;
  std::uint64_t seed = 1;
  bool augment = true;                          // --augment paper (false: none)
  std::filesystem::path backgrounds;            // folder of photos (optional)
  std::array<double, 3> split = {0.8, 0.1, 0.1};
  int imgsz = 640;                              // px, image width (height 3/4 of it: the camera's 4:3)
  bool force = false;                           // write into a non-empty --out (replacing a previous dataset)
  int jobs = 1;                                 // worker threads (the bytes do not depend on it)
  /// Optional, for tests and tools: called with each rendered image's index, frame and truth
  /// object ids (render::FrameTruth::object_ids), from the worker thread that made it.
  std::function<void(int index, const cv::Mat& frame, const cv::Mat& object_ids)> on_rendered;
};
/// Throws std::invalid_argument naming the option.
void validate(const DatasetOptions& o);

struct DatasetSummary {
  int images = 0, rendered = 0, augmented = 0;
  int boxes = 0, labelled = 0, truncated = 0, small = 0, occluded = 0;
  std::array<int, 12> per_class{};             // labelled boxes per class
  std::array<int, 3> per_split{};              // images per split
  double seconds = 0.0;                        // wall time (not part of any output file)
};

/// Writes the dataset. Bad options, recipe or backgrounds throw std::invalid_argument (a photo
/// that does not decode is named); a non-empty --out without force is refused. `progress`
/// (optional) is called after each image.
DatasetSummary generate_sign_dataset(const DatasetOptions& o, const DatasetRecipe& r,
                                     const std::function<void(int done, int total)>& progress = {});

/// Fig. 9: augmented samples of a seed with their boxes and class names drawn (cols x rows).
cv::Mat augmentation_contact_sheet(const DatasetRecipe& r, std::uint64_t seed, int imgsz,
                                   const std::filesystem::path& backgrounds, int cols = 4, int rows = 3);

}  // namespace auriga::sim
