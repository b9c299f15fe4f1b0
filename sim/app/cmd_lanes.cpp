// aurigasim lanes: the stack's lane pipeline on real photos or video, with an overlay per frame
// and estimates.csv. aurigasim calibrate: chessboard photos -> OpenCV camera YAML.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <yaml-cpp/yaml.h>

#include "auriga/sim/archive.hpp"
#include "auriga/stack/calibration.hpp"
#include "auriga/stack/debug_view.hpp"
#include "auriga/stack/lane.hpp"
#include "auriga/tracks/io.hpp"
#include "commands.hpp"
#include "png.hpp"

namespace auriga::app {

namespace {

namespace fs = std::filesystem;

struct LanesOptions {
  std::vector<std::string> inputs;
  std::string camera;
  std::string birds_eye;
  std::string config;
  std::string tracker;
  std::string out;
  int max_frames = 0;
  bool no_images = false;
  double ignore_rows_from = -1.0;   // < 0: as the config
  std::string ignore_polygon;       // "u0,v0,u1,v1,..." camera px
  double max_run_m = -1.0;          // < 0: as the config
};

struct CalibrateOptions {
  std::vector<std::string> images;
  std::string board = "9x6";
  double square_m = 0.025;
  std::string out;
};

bool is_video(const fs::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".mp4" || ext == ".avi" || ext == ".mov" || ext == ".mkv" || ext == ".webm" || ext == ".m4v";
}

fs::path make_out_dir(const std::string& cmd, const std::string& out) {
  const fs::path dir(out);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw std::invalid_argument(cmd + ": --out = '" + out + "': cannot create the directory");
  return dir;
}

// A YAML file through the project's parser: syntax errors and duplicate keys name file:line:column.
YAML::Node load_yaml_file(const std::string& file, const std::string& what) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file + ": cannot read " + what);
  std::ostringstream text;
  text << in.rdbuf();
  try {
    return sim::parse_yaml(text.str(), file);
  } catch (const sim::ScenarioError& e) {
    throw std::invalid_argument(e.what());
  }
}


std::vector<double> parse_numbers(const std::string& text, const std::string& what) {
  std::vector<double> v;
  std::string s = text;
  std::replace(s.begin(), s.end(), ',', ' ');
  std::istringstream in(s);
  double x;
  while (in >> x) v.push_back(x);
  if (!in.eof()) throw std::invalid_argument("lanes: --birdseye " + what + " = '" + text + "': expected numbers");
  return v;
}

// --birdseye: a YAML file with the birds_eye fields, or "u0,v0,..,u3,v3;x0,y0,..,x3,y3"
void apply_birds_eye(const std::string& arg, stack::BirdsEyeConfig& be) {
  if (fs::is_regular_file(arg)) {
    YAML::Node root = load_yaml_file(arg, "the bird's-eye file");
    if (root["birds_eye"]) root = root["birds_eye"];
    try {
      sim::YamlReader::read(root, arg, be);
    } catch (const sim::ScenarioError& e) {
      throw std::invalid_argument(e.what());
    }
    return;
  }
  const auto semi = arg.find(';');
  if (semi == std::string::npos)
    throw std::invalid_argument("lanes: --birdseye = '" + arg +
                                "': expected a YAML file or 'u0,v0,...,u3,v3;x0,y0,...,x3,y3' (image px; ground m)");
  be.source = stack::BirdsEyeSource::PointPairs;
  be.image_points_px = parse_numbers(arg.substr(0, semi), "image points");
  be.ground_points_m = parse_numbers(arg.substr(semi + 1), "ground points");
}

stack::LanePipelineConfig load_config(const LanesOptions& o) {
  stack::LanePipelineConfig cfg;
  if (!o.config.empty()) {
    YAML::Node root = load_yaml_file(o.config, "the config file");
    // a whole stack config (stack: lanes: ...), a lanes section, or the lane config itself
    if (root.IsMap() && root["stack"]) root = root["stack"];
    if (root.IsMap() && root["lanes"]) root = root["lanes"];
    try {
      sim::YamlReader::read(root, o.config, cfg);
    } catch (const sim::ScenarioError& e) {
      throw std::invalid_argument(e.what());
    }
  }
  if (!o.camera.empty()) stack::read_camera_yaml(o.camera, cfg.preprocess.camera);
  if (!o.birds_eye.empty()) apply_birds_eye(o.birds_eye, cfg.preprocess.birds_eye);
  if (o.ignore_rows_from >= 0.0) cfg.structures.ignore_rows_from = o.ignore_rows_from;
  if (!o.ignore_polygon.empty()) cfg.structures.ignore_polygon_px = parse_numbers(o.ignore_polygon, "--ignore-polygon");
  if (o.max_run_m >= 0.0) cfg.structures.max_run_m = o.max_run_m;
  if (!o.tracker.empty()) {
    if (o.tracker == "ribbon") cfg.tracker = stack::TrackerKind::Ribbon;
    else if (o.tracker == "sliding_window") cfg.tracker = stack::TrackerKind::SlidingWindow;
    else if (o.tracker == "dbscan") cfg.tracker = stack::TrackerKind::Dbscan;
    else throw std::invalid_argument("lanes: --tracker = '" + o.tracker + "': expected ribbon, sliding_window or dbscan");
  }
  stack::validate(cfg);
  // a point pair under the mask (the bonnet) is a mistake a new user makes: the homography still
  // holds, but the ground near it is never looked at; say so
  const stack::BirdsEyeConfig& be = cfg.preprocess.birds_eye;
  if (be.source == stack::BirdsEyeSource::PointPairs) {
    const double row_limit = cfg.structures.ignore_rows_from * cfg.preprocess.camera.height;
    std::vector<cv::Point2f> polygon;
    for (std::size_t i = 0; i + 1 < cfg.structures.ignore_polygon_px.size(); i += 2)
      polygon.emplace_back(static_cast<float>(cfg.structures.ignore_polygon_px[i]),
                           static_cast<float>(cfg.structures.ignore_polygon_px[i + 1]));
    for (std::size_t i = 0; i + 1 < be.image_points_px.size(); i += 2) {
      const cv::Point2f q(static_cast<float>(be.image_points_px[i]), static_cast<float>(be.image_points_px[i + 1]));
      const bool in_rows = cfg.structures.ignore_rows_from < 1.0 && q.y >= row_limit;
      const bool in_polygon = polygon.size() >= 3 && cv::pointPolygonTest(polygon, q, false) >= 0;
      if (in_rows || in_polygon)
        std::cerr << "lanes: warning: --birdseye point " << i / 2 + 1 << " (" << q.x << ", " << q.y << ") lies in the ignored "
                  << (in_rows ? "rows (from row " + std::to_string(static_cast<int>(row_limit)) + ")" : std::string("polygon"))
                  << ": choose point pairs on road the camera sees, above the bonnet\n";
    }
  }
  return cfg;
}

std::string csv_row(int frame, const std::string& source, const stack::LaneResult& r) {
  const stack::LaneEstimate& e = r.estimate;
  char buf[1024];
  auto poly = [](const stack::LanePolynomial& p, char* out, size_t n) {
    std::snprintf(out, n, "%d,%.6g,%.6g,%.6g,%.6g,%d", p.valid ? 1 : 0, p.c[0], p.c[1], p.c[2], p.frame_rad, p.pixels);
  };
  char l[160], rr[160], pa[160];
  poly(e.left, l, sizeof l);
  poly(e.right, rr, sizeof rr);
  poly(e.path, pa, sizeof pa);
  std::string src = source;
  std::replace(src.begin(), src.end(), ',', '_');
  std::snprintf(buf, sizeof buf, "%d,%s,%s,%d,%.6f,%.6f,%.4f,%.4f,%s,%s,%s\n", frame, src.c_str(), stack::to_string(e.quality),
                e.valid ? 1 : 0, e.distance_error_m, e.angle_error_rad, e.lane_width_m, e.x_eval_m, l, rr, pa);
  return buf;
}

void run_lanes(const LanesOptions& o) {
  if (o.inputs.empty()) throw std::invalid_argument("lanes: give images or one video");
  const stack::LanePipelineConfig cfg = load_config(o);
  const fs::path dir = make_out_dir("lanes", o.out);
  stack::LanePipeline pipeline(cfg);
  // the frame itself warped to the bird's-eye view: checks a camera file or point pairs by eye
  stack::Preprocessor warper(cfg.preprocess);
  std::string csv =
      "frame,source,quality,valid,distance_error_m,angle_error_rad,lane_width_m,x_eval_m,"
      "left_valid,left_c0,left_c1,left_c2,left_frame_rad,left_pixels,"
      "right_valid,right_c0,right_c1,right_c2,right_frame_rad,right_pixels,"
      "path_valid,path_c0,path_c1,path_c2,path_frame_rad,path_pixels\n";
  int frame = 0, valid = 0;
  auto handle = [&](const cv::Mat& img, const std::string& source) {
    const stack::LaneResult& r = pipeline.process(img);
    csv += csv_row(frame, source, r);
    valid += r.estimate.valid;
    if (!o.no_images) {
      char name[64];
      std::snprintf(name, sizeof name, "overlay_%05d.png", frame);
      write_png(dir / name, stack::draw_camera_overlay(img, pipeline));
      std::snprintf(name, sizeof name, "birdseye_%05d.png", frame);
      write_png(dir / name, stack::draw_birds_eye_debug(pipeline));
      cv::Mat raw = img, warped;
      if (raw.size() != warper.image_size()) cv::resize(img, raw, warper.image_size(), 0, 0, cv::INTER_AREA);
      if (warper.accepts(raw)) {
        warper.warp_raw(raw, warped);
        cv::resize(warped, warped, {}, 4, 4, cv::INTER_NEAREST);
        std::snprintf(name, sizeof name, "warped_%05d.png", frame);
        write_png(dir / name, warped);
      }
    }
    ++frame;
  };
  const bool video = o.inputs.size() == 1 && is_video(o.inputs.front());
  if (video) {
    cv::VideoCapture cap(o.inputs.front());
    if (!cap.isOpened()) throw std::invalid_argument("lanes: " + o.inputs.front() + ": cannot open the video");
    cv::Mat img;
    while ((o.max_frames <= 0 || frame < o.max_frames) && cap.read(img)) handle(img, o.inputs.front() + "#" + std::to_string(frame));
  } else {
    for (const std::string& f : o.inputs) {
      if (o.max_frames > 0 && frame >= o.max_frames) break;
      if (is_video(f)) throw std::invalid_argument("lanes: " + f + ": give one video alone, not mixed with images");
      const cv::Mat img = cv::imread(f, cv::IMREAD_COLOR);
      if (img.empty()) throw std::invalid_argument("lanes: " + f + ": cannot read the image");
      handle(img, f);
    }
  }
  tracks::write_file_atomic(dir / "estimates.csv", csv);
  std::cout << "lanes: " << frame << " frames, " << valid << " with a lane estimate (tracker "
            << (cfg.tracker == stack::TrackerKind::Ribbon ? "ribbon"
                : cfg.tracker == stack::TrackerKind::SlidingWindow ? "sliding_window" : "dbscan")
            << ")\nwrote " << (dir / "estimates.csv").string()
            << (o.no_images ? "" : " and per frame overlay_N.png, birdseye_N.png, warped_N.png") << "\n";
}

void run_calibrate(const CalibrateOptions& o) {
  int cols = 0, rows = 0;
  char x = 0;
  std::istringstream in(o.board);
  if (!(in >> cols >> x >> rows) || x != 'x' || !in.eof())
    throw std::invalid_argument("calibrate: --board = '" + o.board + "': expected COLSxROWS of inner corners, e.g. 9x6");
  // the output's folder first: a bad --out must not cost the whole calibration
  if (fs::path(o.out).has_parent_path()) make_out_dir("calibrate", fs::path(o.out).parent_path().string());
  std::vector<cv::Mat> images;
  for (const std::string& f : o.images) {
    cv::Mat img = cv::imread(f, cv::IMREAD_COLOR);
    if (img.empty()) throw std::invalid_argument("calibrate: " + f + ": cannot read the image");
    images.push_back(img);
  }
  if (images.empty()) throw std::invalid_argument("calibrate: no images given");
  // photos a pixel or two larger (JPEG padding) are cropped to the common size
  int w = images.front().cols, h = images.front().rows;
  for (const cv::Mat& m : images) {
    w = std::min(w, m.cols);
    h = std::min(h, m.rows);
  }
  for (size_t i = 0; i < images.size(); ++i) {
    cv::Mat& m = images[i];
    if (m.cols == w && m.rows == h) continue;
    if (m.cols - w > 2 || m.rows - h > 2)
      throw std::invalid_argument("calibrate: " + o.images[i] + " is " + std::to_string(m.cols) + "x" + std::to_string(m.rows) +
                                  ": all images must have one size (" + std::to_string(w) + "x" + std::to_string(h) + ")");
    std::cerr << "calibrate: " << o.images[i] << ": cropped " << m.cols << "x" << m.rows << " to " << w << "x" << h << "\n";
    m = m(cv::Rect(0, 0, w, h)).clone();
  }
  const stack::CalibrationConfig cc{.board_cols = cols, .board_rows = rows, .square_m = o.square_m};
  const stack::CalibrationResult r = stack::calibrate_camera(images, cc);
  for (size_t i = 0; i < r.found.size(); ++i)
    if (!r.found[i]) std::cerr << "calibrate: board not found in " << o.images[i] << "\n";

  cv::FileStorage fsw(".yaml", cv::FileStorage::WRITE | cv::FileStorage::MEMORY);
  const cv::Mat k = (cv::Mat_<double>(3, 3) << r.camera.fx, 0, r.camera.cx, 0, r.camera.fy, r.camera.cy, 0, 0, 1);
  fsw << "image_width" << r.camera.width << "image_height" << r.camera.height;
  fsw << "board_width" << cols << "board_height" << rows << "square_size" << o.square_m;
  fsw << "nr_of_frames" << r.images_used;
  fsw << "camera_matrix" << k;
  fsw << "distortion_coefficients" << cv::Mat(r.camera.distortion, true).reshape(1, 1);
  fsw << "avg_reprojection_error" << r.rms_px;
  tracks::write_file_atomic(o.out, fsw.releaseAndGetString());
  std::printf("calibrate: board found in %d of %zu images; RMS reprojection error %.3f px\n"
              "fx %.2f  fy %.2f  cx %.2f  cy %.2f  k1 %.4f\nwrote %s\n",
              r.images_used, images.size(), r.rms_px, r.camera.fx, r.camera.fy, r.camera.cx, r.camera.cy,
              r.camera.distortion.empty() ? 0.0 : r.camera.distortion[0], o.out.c_str());
}

}  // namespace

void register_lanes(CLI::App& app) {
  auto lo = std::make_shared<LanesOptions>();
  CLI::App* lanes = app.add_subcommand(
      "lanes", "run the stack's lane pipeline on photos or a video; write an overlay per frame and estimates.csv");
  lanes->add_option("inputs", lo->inputs, "images, or one video file")->required();
  lanes->add_option("--camera", lo->camera, "OpenCV camera YAML (e.g. from aurigasim calibrate)")->check(CLI::ExistingFile);
  lanes->add_option("--birdseye", lo->birds_eye,
                    "bird's-eye YAML (birds_eye fields) or 'u0,v0,..,u3,v3;x0,y0,..,x3,y3' (undistorted px; ground m)");
  lanes->add_option("--config", lo->config, "stack YAML (stack.lanes, lanes, or the lane config itself)")
      ->check(CLI::ExistingFile);
  lanes->add_option("--tracker", lo->tracker, "override: ribbon, sliding_window or dbscan");
  lanes->add_option("--ignore-rows-from", lo->ignore_rows_from,
                    "ignore the image rows below this fraction of its height (a bonnet in view), 0..1");
  lanes->add_option("--ignore-polygon", lo->ignore_polygon, "ignore a region of the image: 'u0,v0,u1,v1,...' (px, >= 3 points)");
  lanes->add_option("--max-run", lo->max_run_m,
                    "clear white runs across the bird's-eye view longer than this (m; a hood edge; 0 = off)");
  lanes->add_option("--max-frames", lo->max_frames, "stop after this many frames (0: all)");
  lanes->add_flag("--no-images", lo->no_images, "write estimates.csv only");
  lanes->add_option("--out", lo->out, "output directory")->required();
  lanes->callback([lo]() { run_lanes(*lo); });

  auto co = std::make_shared<CalibrateOptions>();
  CLI::App* cal = app.add_subcommand("calibrate", "calibrate a camera from chessboard photos; write OpenCV camera YAML");
  cal->add_option("images", co->images, "chessboard photos")->check(CLI::ExistingFile);
  cal->add_option("--board", co->board, "inner corners, COLSxROWS")->capture_default_str();
  cal->add_option("--square", co->square_m, "square side (m)")->capture_default_str();
  cal->add_option("--out", co->out, "camera YAML to write (required)");
  cal->callback([co, cal]() {
    if (!cal->get_subcommands().empty()) return;  // calibrate sign-distance
    if (co->out.empty()) throw std::invalid_argument("calibrate: --out is required");
    run_calibrate(*co);
  });
}

}  // namespace auriga::app
