// Reading an Ultralytics YOLO-format detection dataset: data.yaml (path, train / val / test,
// names) and one label file per image (`class cx cy w h`, normalized to [0, 1]). The sign
// trainer and the evaluation read ours and any a user labelled on real photos.
#pragma once

#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace auriga::sim {

/// Bad dataset input: the message names the file (and line) and what was expected.
class DatasetError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// One labelled box, normalized by the image size.
struct YoloBox {
  int class_id = 0;
  double cx = 0, cy = 0, w = 0, h = 0;
};

/// An image and its label file (which may be missing: an image without objects).
struct YoloItem {
  std::filesystem::path image;
  std::filesystem::path label;
};

struct YoloDataset {
  std::filesystem::path data_yaml;                      // the file read
  std::filesystem::path root;                           // `path` resolved
  std::vector<std::string> names;                       // class names by id
  std::map<std::string, std::vector<YoloItem>> splits;  // "train", "val", "test": images sorted by path
};

/// Reads `data.yaml` (or DIR/data.yaml). `names` may be a list or a {id: name} map with ids
/// 0..n-1; splits are directories (or lists of them) relative to `path`; labels are found by
/// the Ultralytics rule (the last `images` folder of the image's path replaced by `labels`,
/// extension .txt). Throws DatasetError.
YoloDataset load_yolo_dataset(const std::filesystem::path& dir_or_yaml);

/// Parses one label file's text; `source` names it in errors ("file:line: ..."). Class ids must
/// be in [0, class_count), coordinates in [0, 1], sizes > 0. Blank lines are skipped.
std::vector<YoloBox> parse_yolo_labels(const std::string& text, const std::string& source, int class_count);
/// Reads a label file; a missing file is an image without objects.
std::vector<YoloBox> read_yolo_labels(const std::filesystem::path& file, int class_count);

}  // namespace auriga::sim
