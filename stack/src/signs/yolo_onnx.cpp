// The yolo_onnx backend: YOLOv8-style detection models through cv::dnn (CPU by default).
//
// Two output layouts, told apart by the output shapes of one forward pass at load time:
//  - decoded, the Ultralytics YOLOv8 detection export: one output [1, 4 + nc, N] (or its
//    transpose [1, N, 4 + nc]): per anchor the box centre x, y, width and height in input
//    pixels, then nc class scores in 0..1; no objectness.
//  - heads, a graph that ends at the head maps (what OpenCV 4.6 imports): one output per stride,
//    [1, 4 R + nc, H, W]: per cell 4 sides (left, top, right, bottom) x R distribution bins, then
//    nc class logits; stride = input height / H. R > 1: the bins are the DFL logits (softmax, then
//    the expected bin); R = 1: the distances themselves (a graph that ends after the DFL). The
//    anchor decode (cell centre -+ distance x stride) is done here, on the cells whose best class
//    passes the score threshold only.
// The frame is letterboxed (aspect kept, grey 114 padding, centred, as Ultralytics does) to the
// model's input size, read from the ONNX file's graph input. A model whose ONNX metadata holds
// `auriga_roi` = "TOP,BOTTOM" (fractions of the frame height, scripts/train-signs --roi) sees only
// those frame rows (the band where signs can be): rows [floor(TOP H + 0.5), floor(BOTTOM H + 0.5)).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <opencv2/dnn.hpp>
#include <opencv2/imgproc.hpp>

#include "../check.hpp"
#include "signs_internal.hpp"

namespace auriga::stack::detail {

namespace {

[[noreturn]] void bad(const std::string& file, const std::string& what) {
  throw std::invalid_argument(file + ": " + what);
}

std::string shape_text(const cv::Mat& m) {
  std::ostringstream s;
  s << "[";
  for (int i = 0; i < m.dims; ++i) s << (i ? ", " : "") << m.size[i];
  s << "]";
  return s.str();
}

// ---------------------------------------------------------------------------------------------
// ONNX header: the graph input's shape and the metadata, from the protobuf wire format (only
// the few fields needed; cv::dnn does not expose the input shape of a model it has not run)
// ---------------------------------------------------------------------------------------------

struct Wire {
  const unsigned char* p;
  const unsigned char* end;
  bool ok = true;

  bool more() const { return ok && p < end; }
  std::uint64_t varint() {
    std::uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      if (p >= end) { ok = false; return 0; }
      const unsigned char b = *p++;
      v |= static_cast<std::uint64_t>(b & 0x7f) << shift;
      if (!(b & 0x80)) return v;
    }
    ok = false;
    return 0;
  }
  // the next field: its number, wire type and (for length-delimited ones) the bytes
  bool next(int& field, int& type, Wire& sub) {
    if (!more()) return false;
    const std::uint64_t key = varint();
    field = static_cast<int>(key >> 3);
    type = static_cast<int>(key & 7);
    switch (type) {
      case 0: sub = {p, p}; varint_value = varint(); break;
      case 1: if (end - p < 8) { ok = false; return false; } p += 8; break;
      case 5: if (end - p < 4) { ok = false; return false; } p += 4; break;
      case 2: {
        const std::uint64_t n = varint();
        if (!ok || n > static_cast<std::uint64_t>(end - p)) { ok = false; return false; }
        sub = {p, p + n};
        p += n;
        break;
      }
      default: ok = false; return false;
    }
    return ok;
  }
  std::string str() const { return std::string(reinterpret_cast<const char*>(p), static_cast<std::size_t>(end - p)); }
  std::uint64_t varint_value = 0;
};

struct OnnxHeader {
  bool parsed = false;
  std::vector<long long> input_dims;   // of the first graph input that is not an initializer; 0 = symbolic
  std::string input_name;
  std::vector<std::pair<std::string, std::string>> metadata;
};

OnnxHeader read_onnx_header(const std::vector<unsigned char>& bytes) {
  OnnxHeader h;
  Wire model{bytes.data(), bytes.data() + bytes.size()};
  int f = 0, t = 0;
  Wire sub{nullptr, nullptr};
  Wire graph{nullptr, nullptr};
  bool have_graph = false;
  while (model.next(f, t, sub)) {
    if (f == 7 && t == 2) { graph = sub; have_graph = true; }
    if (f == 14 && t == 2) {
      std::string key, value;
      int g = 0, u = 0;
      Wire kv{nullptr, nullptr};
      while (sub.next(g, u, kv)) {
        if (g == 1 && u == 2) key = kv.str();
        if (g == 2 && u == 2) value = kv.str();
      }
      h.metadata.emplace_back(key, value);
    }
  }
  if (!model.ok || !have_graph) return h;
  std::vector<std::string> initializers;
  std::vector<std::pair<std::string, std::vector<long long>>> inputs;
  while (graph.next(f, t, sub)) {
    if (f == 5 && t == 2) {  // TensorProto: name = 8
      int g = 0, u = 0;
      Wire x{nullptr, nullptr};
      while (sub.next(g, u, x))
        if (g == 8 && u == 2) initializers.push_back(x.str());
    } else if (f == 11 && t == 2) {  // ValueInfoProto: name = 1, type = 2
      std::string name;
      std::vector<long long> dims;
      int g = 0, u = 0;
      Wire x{nullptr, nullptr};
      while (sub.next(g, u, x)) {
        if (g == 1 && u == 2) name = x.str();
        if (g != 2 || u != 2) continue;
        int a = 0, b = 0;
        Wire tensor{nullptr, nullptr};
        while (x.next(a, b, tensor)) {  // TypeProto.tensor_type = 1
          if (a != 1 || b != 2) continue;
          Wire shape{nullptr, nullptr};
          while (tensor.next(a, b, shape)) {  // Tensor.shape = 2
            if (a != 2 || b != 2) continue;
            Wire dim{nullptr, nullptr};
            while (shape.next(a, b, dim)) {  // TensorShapeProto.dim = 1
              if (a != 1 || b != 2) continue;
              long long v = 0;
              Wire d{nullptr, nullptr};
              while (dim.next(a, b, d))
                if (a == 1 && b == 0) v = static_cast<long long>(dim.varint_value);
              dims.push_back(v);
            }
          }
        }
      }
      inputs.emplace_back(name, dims);
    }
  }
  if (!graph.ok) return h;
  for (const auto& [name, dims] : inputs) {
    if (std::find(initializers.begin(), initializers.end(), name) != initializers.end()) continue;
    h.input_name = name;
    h.input_dims = dims;
    break;
  }
  h.parsed = true;
  return h;
}

// ---------------------------------------------------------------------------------------------
// class names: the `names` key of an Ultralytics YAML (a list, or a {index: name} map, in block
// or flow style); the YAML subset those files use, nothing more (the stack has no YAML library)
// ---------------------------------------------------------------------------------------------

struct NamesSource {
  std::string file;   // for messages
  std::vector<std::string> lines;
};

[[noreturn]] void bad_at(const NamesSource& s, std::size_t line, std::size_t col, const std::string& what) {
  std::ostringstream m;
  m << s.file << ":" << line + 1 << ":" << col + 1 << ": " << what;
  throw std::invalid_argument(m.str());
}

// the line without its comment (a # outside quotes that starts the line or follows a blank)
std::string strip_comment(const std::string& l) {
  char quote = 0;
  for (std::size_t i = 0; i < l.size(); ++i) {
    const char ch = l[i];
    if (quote) {
      if (ch == quote) quote = 0;
    } else if (ch == '\'' || ch == '"') {
      quote = ch;
    } else if (ch == '#' && (i == 0 || l[i - 1] == ' ' || l[i - 1] == '\t')) {
      return l.substr(0, i);
    }
  }
  return l;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

std::size_t indent_of(const std::string& l) {
  std::size_t i = 0;
  while (i < l.size() && l[i] == ' ') ++i;
  return i;
}

// a scalar: 'quoted', "quoted" or plain
std::string unquote(const NamesSource& s, std::size_t line, std::size_t col, const std::string& raw) {
  const std::string v = trim(raw);
  if (v.size() >= 2 && (v.front() == '\'' || v.front() == '"')) {
    if (v.back() != v.front()) bad_at(s, line, col, "unterminated quoted name " + v);
    return v.substr(1, v.size() - 2);
  }
  if (!v.empty() && (v.front() == '\'' || v.front() == '"')) bad_at(s, line, col, "unterminated quoted name " + v);
  return v;
}

// splits a flow collection's inside at top-level commas (quotes respected)
std::vector<std::string> split_flow(const std::string& inner) {
  std::vector<std::string> parts;
  std::string cur;
  char quote = 0;
  for (const char ch : inner) {
    if (quote) {
      if (ch == quote) quote = 0;
      cur += ch;
    } else if (ch == '\'' || ch == '"') {
      quote = ch;
      cur += ch;
    } else if (ch == ',') {
      parts.push_back(cur);
      cur.clear();
    } else {
      cur += ch;
    }
  }
  if (!trim(cur).empty() || !parts.empty()) parts.push_back(cur);
  // a trailing comma leaves an empty last part
  if (!parts.empty() && trim(parts.back()).empty()) parts.pop_back();
  return parts;
}

int parse_index(const NamesSource& s, std::size_t line, std::size_t col, const std::string& key) {
  const std::string k = trim(key);
  if (k.empty() || k.size() > 6 || !std::all_of(k.begin(), k.end(), [](char ch) { return ch >= '0' && ch <= '9'; }))
    bad_at(s, line, col, "names: expected a class index (0, 1, ...) as the key, got '" + k + "'");
  return std::stoi(k);
}

void put_indexed(const NamesSource& s, std::size_t line, std::size_t col, std::vector<std::string>& names,
                 std::vector<bool>& set, int index, const std::string& name) {
  if (index >= static_cast<int>(names.size())) {
    names.resize(static_cast<std::size_t>(index) + 1);
    set.resize(static_cast<std::size_t>(index) + 1, false);
  }
  if (set[static_cast<std::size_t>(index)]) bad_at(s, line, col, "names: class index " + std::to_string(index) + " given twice");
  names[static_cast<std::size_t>(index)] = name;
  set[static_cast<std::size_t>(index)] = true;
}

void check_names(const NamesSource& s, std::size_t line, const std::vector<std::string>& names, const std::vector<bool>& set) {
  for (std::size_t i = 0; i < set.size(); ++i)
    if (!set[i]) bad_at(s, line, 0, "names: class index " + std::to_string(i) + " missing (expected indices 0.." +
                                        std::to_string(set.size() - 1) + ")");
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i].empty()) bad_at(s, line, 0, "names: class " + std::to_string(i) + " has an empty name");
  if (names.empty()) bad_at(s, line, 0, "names: expected at least one class name");
}

// a flow list [a, b] or flow map {0: a, 1: b}, starting at lines[line][col] (may span lines)
std::vector<std::string> parse_flow(const NamesSource& s, std::size_t line, std::size_t col) {
  const char open = s.lines[line][col];
  const char close = open == '[' ? ']' : '}';
  std::string text;
  std::size_t l = line, c = col + 1;
  bool closed = false;
  char quote = 0;
  for (; l < s.lines.size() && !closed; ++l, c = 0) {
    const std::string cur = quote ? s.lines[l] : strip_comment(s.lines[l]);
    for (; c < cur.size(); ++c) {
      const char ch = cur[c];
      if (quote) {
        if (ch == quote) quote = 0;
      } else if (ch == '\'' || ch == '"') {
        quote = ch;
      } else if (ch == close) {
        closed = true;
        if (!trim(cur.substr(c + 1)).empty()) bad_at(s, l, c + 1, "names: unexpected text after the closing bracket");
        break;
      } else if (ch == '[' || ch == '{') {
        bad_at(s, l, c, "names: nested collections are not class names");
      }
      text += ch;
    }
    if (!closed) text += ' ';
  }
  if (!closed) bad_at(s, line, col, std::string("names: '") + open + "' is never closed by '" + close + "'");
  std::vector<std::string> names;
  std::vector<bool> set;
  for (const std::string& part : split_flow(text)) {
    if (open == '[') {
      put_indexed(s, line, col, names, set, static_cast<int>(names.size()), unquote(s, line, col, part));
    } else {
      const auto colon = part.find(':');
      if (colon == std::string::npos) bad_at(s, line, col, "names: expected 'index: name' in the map, got '" + trim(part) + "'");
      put_indexed(s, line, col, names, set, parse_index(s, line, col, part.substr(0, colon)),
                  unquote(s, line, col, part.substr(colon + 1)));
    }
  }
  check_names(s, line, names, set);
  return names;
}

std::vector<std::string> parse_names(const NamesSource& s) {
  std::size_t key_line = s.lines.size();
  std::size_t key_col = 0;
  long long nc = -1;
  std::size_t nc_line = 0;
  for (std::size_t i = 0; i < s.lines.size(); ++i) {
    const std::string l = strip_comment(s.lines[i]);
    if (trim(l).empty() || indent_of(l) != 0) continue;
    if (l.rfind("names:", 0) == 0) {
      if (key_line != s.lines.size()) bad_at(s, i, 0, "names: given twice");
      key_line = i;
      key_col = 6;
    } else if (l.rfind("nc:", 0) == 0) {
      const std::string v = trim(l.substr(3));
      try {
        std::size_t used = 0;
        nc = std::stoll(v, &used);
        if (used != v.size() || nc < 1) throw std::invalid_argument(v);
      } catch (const std::exception&) {
        bad_at(s, i, 3, "nc: expected a positive class count, got '" + v + "'");
      }
      nc_line = i;
    }
  }
  if (key_line == s.lines.size()) bad_at(s, 0, 0, "no top-level 'names:' key (expected an Ultralytics names list or {index: name} map)");
  std::vector<std::string> names;
  const std::string head = strip_comment(s.lines[key_line]);
  const std::string rest = trim(head.substr(key_col));
  if (!rest.empty()) {
    const std::size_t at = head.find_first_not_of(' ', key_col);
    if (rest.front() != '[' && rest.front() != '{')
      bad_at(s, key_line, at, "names: expected a list ([a, b] or '- a' lines) or a map ({0: a} or '0: a' lines)");
    names = parse_flow(s, key_line, at);
  } else {
    // block style: the indented lines below, all '- name' or all 'index: name'
    std::vector<bool> set;
    int style = 0;  // 1 list, 2 map
    std::size_t i = key_line + 1;
    for (; i < s.lines.size(); ++i) {
      const std::string l = strip_comment(s.lines[i]);
      if (trim(l).empty()) continue;
      const std::size_t ind = indent_of(l);
      if (ind == 0 && l[0] != '-') break;
      const std::string item = trim(l);
      if (item.rfind("- ", 0) == 0 || item == "-") {
        if (style == 2) bad_at(s, i, ind, "names: a list item among map entries");
        style = 1;
        put_indexed(s, i, ind, names, set, static_cast<int>(names.size()), unquote(s, i, ind + 2, item.substr(1)));
      } else {
        if (ind == 0) break;
        const auto colon = item.find(':');
        if (colon == std::string::npos) bad_at(s, i, ind, "names: expected '- name' or 'index: name'");
        if (style == 1) bad_at(s, i, ind, "names: a map entry among list items");
        style = 2;
        put_indexed(s, i, ind, names, set, parse_index(s, i, ind, item.substr(0, colon)),
                    unquote(s, i, ind + colon + 1, item.substr(colon + 1)));
      }
    }
    if (style == 0) bad_at(s, key_line, key_col, "names: expected class names below (none given)");
    check_names(s, key_line, names, set);
  }
  if (nc >= 0 && nc != static_cast<long long>(names.size()))
    bad_at(s, nc_line, 4, "nc: " + std::to_string(nc) + " does not match the " + std::to_string(names.size()) +
                              " names given");
  return names;
}

NamesSource read_names_source(const std::string& file) {
  std::ifstream in(file);
  if (!in) bad(file, "cannot open the class names file (expected an Ultralytics names YAML or data.yaml)");
  NamesSource s{file, {}};
  std::string l;
  while (std::getline(in, l)) {
    if (!l.empty() && l.back() == '\r') l.pop_back();
    if (l.find('\t') != std::string::npos && trim(l).size() && l.find_first_not_of('\t') > 0)
      bad_at(s, s.lines.size(), 0, "tab indentation is not YAML");
    s.lines.push_back(l);
  }
  return s;
}

// ---------------------------------------------------------------------------------------------
// the detector
// ---------------------------------------------------------------------------------------------

struct Level {
  std::string output;  // name of the cv::dnn output
  int h = 0, w = 0;
  float stride = 0;
};

enum class Layout { Decoded, DecodedTransposed, Heads };

cv::dnn::Backend dnn_backend_of(const std::string& s) {
  return s == "cuda" ? cv::dnn::DNN_BACKEND_CUDA : cv::dnn::DNN_BACKEND_OPENCV;
}
cv::dnn::Target dnn_target_of(const std::string& s) {
  if (s == "cuda") return cv::dnn::DNN_TARGET_CUDA;
  if (s == "cuda_fp16") return cv::dnn::DNN_TARGET_CUDA_FP16;
  return cv::dnn::DNN_TARGET_CPU;
}

class YoloOnnxDetector final : public SignDetector {
 public:
  explicit YoloOnnxDetector(const SignsConfig& c)
      : model_(c.model),
        score_threshold_(static_cast<float>(c.score_threshold)),
        nms_iou_(static_cast<float>(c.nms_iou)),
        nms_contained_(static_cast<float>(c.nms_contained)),
        nms_cross_iou_(static_cast<float>(c.nms_cross_iou)),
        max_detections_(c.max_detections) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::is_regular_file(model_, ec)) bad(model_, "cannot open the model (expected an ONNX file)");
    std::vector<unsigned char> bytes;
    {
      std::ifstream in(model_, std::ios::binary);
      if (!in) bad(model_, "cannot open the model (expected an ONNX file)");
      bytes.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    const OnnxHeader header = read_onnx_header(bytes);
    if (!header.parsed) bad(model_, "not an ONNX model (its protobuf does not parse)");
    input_size(c, header);
    read_roi(header);
    load_names(c, header);
    try {
      net_ = cv::dnn::readNetFromONNX(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    } catch (const cv::Exception& e) {
      bad(model_, "cv::dnn " CV_VERSION " cannot import this ONNX model: " + e.msg +
                      " (export with opset 12, static shapes, no in-graph decode: see docs/signs.md)");
    }
    if (net_.empty()) bad(model_, "cv::dnn " CV_VERSION " imported an empty network");
    net_.setPreferableBackend(dnn_backend_of(c.yolo.dnn_backend));
    net_.setPreferableTarget(dnn_target_of(c.yolo.dnn_target));
    outputs_ = net_.getUnconnectedOutLayersNames();
    letterboxed_ = cv::Mat(in_h_, in_w_, CV_8UC3, cv::Scalar::all(114));
    // one pass on a blank input: tells the layout, and a model cv::dnn cannot run fails here
    std::vector<cv::Mat> outs;
    try {
      cv::dnn::blobFromImage(letterboxed_, blob_, 1.0 / 255.0, cv::Size(), cv::Scalar(), true, false, CV_32F);
      net_.setInput(blob_);
      net_.forward(outs, outputs_);
    } catch (const cv::Exception& e) {
      bad(model_, "cv::dnn " CV_VERSION " cannot run this model on a " + std::to_string(in_w_) + "x" +
                      std::to_string(in_h_) + " input: " + e.msg);
    }
    detect_layout(outs);
  }

  std::vector<SignDetection> detect(const cv::Mat& frame, Seconds) override {
    if (frame.empty() || frame.type() != CV_8UC3) return {};
    std::vector<SignDetection> dets;
    try {
      // the model's band of rows, then letterbox: scale to fit, centred on grey
      const int y0 = std::clamp(static_cast<int>(std::floor(roi_top_ * frame.rows + 0.5)), 0, frame.rows - 1);
      const int y1 = std::clamp(static_cast<int>(std::floor(roi_bottom_ * frame.rows + 0.5)), y0 + 1, frame.rows);
      const cv::Mat band = frame.rowRange(y0, y1);
      const double r = std::min(static_cast<double>(in_w_) / band.cols, static_cast<double>(in_h_) / band.rows);
      const int nw = std::clamp(static_cast<int>(std::lround(band.cols * r)), 1, in_w_);
      const int nh = std::clamp(static_cast<int>(std::lround(band.rows * r)), 1, in_h_);
      const int px = (in_w_ - nw) / 2, py = (in_h_ - nh) / 2;
      if (nw != last_w_ || nh != last_h_) {
        letterboxed_.setTo(cv::Scalar::all(114));
        last_w_ = nw;
        last_h_ = nh;
      }
      cv::Mat roi = letterboxed_(cv::Rect(px, py, nw, nh));
      if (nw == band.cols && nh == band.rows)
        band.copyTo(roi);
      else
        cv::resize(band, roi, roi.size(), 0, 0, cv::INTER_LINEAR);
      cv::dnn::blobFromImage(letterboxed_, blob_, 1.0 / 255.0, cv::Size(), cv::Scalar(), true, false, CV_32F);
      net_.setInput(blob_);
      net_.forward(outs_, outputs_);
      if (layout_ == Layout::Heads)
        decode_heads(dets);
      else
        decode_decoded(dets);
      // back to the frame, clipped
      const float inv = static_cast<float>(1.0 / r);
      const cv::Rect2f frame_box(0, 0, static_cast<float>(frame.cols), static_cast<float>(frame.rows));
      for (auto& d : dets) {
        cv::Rect2f b((d.box.x - px) * inv, (d.box.y - py) * inv + static_cast<float>(y0), d.box.width * inv,
                     d.box.height * inv);
        d.box = b & frame_box;
      }
      dets.erase(std::remove_if(dets.begin(), dets.end(), [](const SignDetection& d) { return d.box.area() <= 0; }),
                 dets.end());
    } catch (const cv::Exception&) {
      return {};
    }
    return suppress_per_class(std::move(dets), score_threshold_, nms_iou_, max_detections_, nms_contained_, nms_cross_iou_);
  }

  const std::vector<std::string>& class_names() const override { return names_; }
  const char* backend() const override { return "yolo_onnx"; }

 private:
  void input_size(const SignsConfig& c, const OnnxHeader& h) {
    long long mh = 0, mw = 0;
    if (h.input_dims.size() == 4) {
      if (h.input_dims[1] != 0 && h.input_dims[1] != 3)
        bad(model_, "graph input '" + h.input_name + "' has " + std::to_string(h.input_dims[1]) +
                        " channels: expected a [1, 3, H, W] RGB image input");
      mh = h.input_dims[2];
      mw = h.input_dims[3];
    } else if (!h.input_dims.empty()) {
      bad(model_, "graph input '" + h.input_name + "' has " + std::to_string(h.input_dims.size()) +
                      " dimensions: expected a [1, 3, H, W] image input");
    }
    const int want = c.yolo.input_size;
    if (mh > 0 && mw > 0) {
      if (want != 0 && (want != mh || want != mw))
        bad(model_, "the model's input is " + std::to_string(mw) + "x" + std::to_string(mh) +
                        " (static), signs.yolo.input_size = " + std::to_string(want) + ": set it to 0 or export at that size");
      in_w_ = static_cast<int>(mw);
      in_h_ = static_cast<int>(mh);
    } else {
      if (want == 0)
        bad(model_, "the model's input size is not fixed in the file: set signs.yolo.input_size (px) or export with a static shape");
      in_w_ = in_h_ = want;
    }
    if (in_w_ > 4096 || in_h_ > 4096) bad(model_, "input " + std::to_string(in_w_) + "x" + std::to_string(in_h_) + " larger than 4096");
  }

  void read_roi(const OnnxHeader& h) {
    for (const auto& [key, value] : h.metadata) {
      if (key != "auriga_roi") continue;
      std::istringstream in(value);
      double top = -1, bottom = -1;
      char comma = 0;
      in >> top >> comma >> bottom;
      if (!in || comma != ',' || !(in >> std::ws).eof() || !(top >= 0 && top < bottom && bottom <= 1))
        bad(model_, "metadata auriga_roi = '" + value + "': expected 'TOP,BOTTOM', fractions of the frame height with 0 <= TOP < BOTTOM <= 1");
      roi_top_ = top;
      roi_bottom_ = bottom;
    }
  }

  void load_names(const SignsConfig& c, const OnnxHeader& h) {
    namespace fs = std::filesystem;
    if (!c.yolo.names.empty()) {
      names_file_ = c.yolo.names;
      names_ = parse_names(read_names_source(names_file_));
      return;
    }
    const std::string sidecar = fs::path(model_).replace_extension(".yaml").string();
    std::error_code ec;
    if (fs::is_regular_file(sidecar, ec)) {
      names_file_ = sidecar;
      names_ = parse_names(read_names_source(names_file_));
      return;
    }
    // an Ultralytics export carries its names in the ONNX metadata ({0: 'a', 1: 'b'})
    for (const auto& [key, value] : h.metadata) {
      if (key != "names") continue;
      names_file_ = model_ + " (metadata 'names')";
      names_ = parse_names(NamesSource{names_file_, {"names: " + value}});
      return;
    }
    bad(model_, "no class names: expected " + sidecar + " (an Ultralytics names YAML) or signs.yolo.names");
  }

  [[noreturn]] void bad_count(const std::string& shape, int model_nc, const std::string& layout) const {
    bad(model_, "output " + shape + " (" + layout + ") has " + std::to_string(model_nc) + " classes, but " + names_file_ +
                    " names " + std::to_string(names_.size()) + ": expected the same count");
  }

  void detect_layout(const std::vector<cv::Mat>& outs) {
    const int nc = static_cast<int>(names_.size());
    const std::string expected =
        ": expected one [1, 4 + nc, N] output (Ultralytics YOLOv8 export) or one [1, 4 R + nc, H, W] head map per stride";
    if (outs.size() == 1 && outs[0].dims == 3) {
      const cv::Mat& o = outs[0];
      if (o.size[0] != 1) bad(model_, "output " + shape_text(o) + " has a batch of " + std::to_string(o.size[0]) + expected);
      if (o.size[1] == 4 + nc) {
        layout_ = Layout::Decoded;
        anchors_ = o.size[2];
      } else if (o.size[2] == 4 + nc) {
        layout_ = Layout::DecodedTransposed;
        anchors_ = o.size[1];
      } else {
        const int channels = std::min(o.size[1], o.size[2]);
        if (channels <= 4) bad(model_, "output " + shape_text(o) + expected);
        bad_count(shape_text(o), channels - 4, "Ultralytics [1, 4 + nc, N]");
      }
      return;
    }
    if (outs.empty()) bad(model_, "no outputs" + expected);
    int channels = -1;
    for (std::size_t i = 0; i < outs.size(); ++i) {
      const cv::Mat& o = outs[i];
      if (o.dims != 4 || o.size[0] != 1) bad(model_, "output '" + outputs_[i] + "' " + shape_text(o) + expected);
      if (channels >= 0 && o.size[1] != channels)
        bad(model_, "head maps with different channel counts (" + std::to_string(channels) + ", " +
                        std::to_string(o.size[1]) + ")" + expected);
      channels = o.size[1];
      Level lv;
      lv.output = outputs_[i];
      lv.h = o.size[2];
      lv.w = o.size[3];
      if (in_h_ % lv.h != 0 || in_w_ % lv.w != 0 || in_h_ / lv.h != in_w_ / lv.w)
        bad(model_, "head map '" + lv.output + "' " + shape_text(o) + " is not the " + std::to_string(in_w_) + "x" +
                        std::to_string(in_h_) + " input divided by one integer stride");
      lv.stride = static_cast<float>(in_h_ / lv.h);
      level_of_output_.push_back(static_cast<int>(levels_.size()));
      levels_.push_back(lv);
    }
    if (channels - nc < 4 || (channels - nc) % 4 != 0) {
      // the class count that would fit the nearest bin count
      bad(model_, "head maps " + shape_text(outs[0]) + " have " + std::to_string(channels) + " channels, but " +
                      names_file_ + " names " + std::to_string(nc) + " classes: expected 4 R + " + std::to_string(nc) +
                      " channels (R distribution bins per side)");
    }
    layout_ = Layout::Heads;
    bins_ = (channels - nc) / 4;
  }

  void decode_decoded(std::vector<SignDetection>& dets) const {
    const cv::Mat& o = outs_[0];
    const int nc = static_cast<int>(names_.size());
    const float* p = o.ptr<float>();
    const bool t = layout_ == Layout::DecodedTransposed;
    const std::size_t n = static_cast<std::size_t>(anchors_);
    const std::size_t row = static_cast<std::size_t>(4 + nc);
    auto at = [&](std::size_t anchor, std::size_t ch) { return t ? p[anchor * row + ch] : p[ch * n + anchor]; };
    for (std::size_t a = 0; a < n; ++a) {
      int best = 0;
      float score = at(a, 4);
      for (int k = 1; k < nc; ++k) {
        const float s = at(a, 4 + static_cast<std::size_t>(k));
        if (s > score) { score = s; best = k; }
      }
      if (!(score > score_threshold_)) continue;
      const float cx = at(a, 0), cy = at(a, 1), w = at(a, 2), h = at(a, 3);
      SignDetection d;
      d.class_id = best;
      d.score = score;
      d.box = cv::Rect2f(cx - w / 2, cy - h / 2, w, h);
      dets.push_back(d);
    }
  }

  void decode_heads(std::vector<SignDetection>& dets) const {
    const int nc = static_cast<int>(names_.size());
    const int r = bins_;
    // a logit above this is a score above the threshold
    const float t = std::clamp(score_threshold_, 1e-6f, 1.0f - 1e-6f);
    const float logit_threshold = std::log(t / (1.0f - t));
    std::vector<float> soft(static_cast<std::size_t>(r));
    for (std::size_t i = 0; i < outs_.size(); ++i) {
      const Level& lv = levels_[static_cast<std::size_t>(level_of_output_[i])];
      const float* p = outs_[i].ptr<float>();
      const std::size_t plane = static_cast<std::size_t>(lv.h) * static_cast<std::size_t>(lv.w);
      const float* cls = p + static_cast<std::size_t>(4 * r) * plane;
      for (int y = 0; y < lv.h; ++y) {
        for (int x = 0; x < lv.w; ++x) {
          const std::size_t cell = static_cast<std::size_t>(y) * static_cast<std::size_t>(lv.w) + static_cast<std::size_t>(x);
          int best = 0;
          float logit = cls[cell];
          for (int k = 1; k < nc; ++k) {
            const float v = cls[static_cast<std::size_t>(k) * plane + cell];
            if (v > logit) { logit = v; best = k; }
          }
          if (!(logit > logit_threshold)) continue;
          float dist[4];
          for (int side = 0; side < 4; ++side) {
            const float* bin = p + static_cast<std::size_t>(side * r) * plane + cell;
            if (r == 1) {
              dist[side] = bin[0];
              continue;
            }
            float mx = bin[0];
            for (int j = 1; j < r; ++j) mx = std::max(mx, bin[static_cast<std::size_t>(j) * plane]);
            float sum = 0, expect = 0;
            for (int j = 0; j < r; ++j) {
              const float e = std::exp(bin[static_cast<std::size_t>(j) * plane] - mx);
              sum += e;
              expect += e * static_cast<float>(j);
            }
            dist[side] = expect / sum;
          }
          const float ax = static_cast<float>(x) + 0.5f, ay = static_cast<float>(y) + 0.5f;
          const float x1 = (ax - dist[0]) * lv.stride, y1 = (ay - dist[1]) * lv.stride;
          const float x2 = (ax + dist[2]) * lv.stride, y2 = (ay + dist[3]) * lv.stride;
          SignDetection d;
          d.class_id = best;
          d.score = 1.0f / (1.0f + std::exp(-logit));
          d.box = cv::Rect2f(x1, y1, x2 - x1, y2 - y1);
          dets.push_back(d);
        }
      }
    }
  }

  std::string model_;
  std::string names_file_;
  std::vector<std::string> names_;
  float score_threshold_;
  float nms_iou_;
  float nms_contained_;
  float nms_cross_iou_;
  int max_detections_;
  int in_w_ = 0, in_h_ = 0;
  double roi_top_ = 0.0, roi_bottom_ = 1.0;  // fractions of the frame height (metadata auriga_roi)
  cv::dnn::Net net_;
  std::vector<std::string> outputs_;
  Layout layout_ = Layout::Decoded;
  int anchors_ = 0;
  int bins_ = 1;
  std::vector<Level> levels_;
  std::vector<int> level_of_output_;
  cv::Mat letterboxed_;
  cv::Mat blob_;
  std::vector<cv::Mat> outs_;
  int last_w_ = -1, last_h_ = -1;
};

}  // namespace

void validate_yolo(const YoloSignConfig& c) {
  check_int("signs.yolo.input_size", c.input_size, 0, 4096);
  if (c.dnn_backend != "opencv" && c.dnn_backend != "cuda")
    fail("signs.yolo.dnn_backend", c.dnn_backend, "must be opencv or cuda");
  if (c.dnn_target != "cpu" && c.dnn_target != "cuda" && c.dnn_target != "cuda_fp16")
    fail("signs.yolo.dnn_target", c.dnn_target, "must be cpu, cuda or cuda_fp16");
  if (c.dnn_backend == "opencv" && c.dnn_target != "cpu")
    fail("signs.yolo.dnn_target", c.dnn_target, "must be cpu with signs.yolo.dnn_backend opencv");
  if (c.dnn_backend == "cuda" && c.dnn_target == "cpu")
    fail("signs.yolo.dnn_target", c.dnn_target, "must be cuda or cuda_fp16 with signs.yolo.dnn_backend cuda");
}

std::vector<std::string> load_yolo_names(const std::string& file) { return parse_names(read_names_source(file)); }

std::unique_ptr<SignDetector> make_yolo_onnx_detector(const SignsConfig& c) {
  validate_yolo(c.yolo);
  if (c.yolo.dnn_backend == "cuda") {
    const auto targets = cv::dnn::getAvailableTargets(cv::dnn::DNN_BACKEND_CUDA);
    if (std::find(targets.begin(), targets.end(), dnn_target_of(c.yolo.dnn_target)) == targets.end())
      fail("signs.yolo.dnn_backend", c.yolo.dnn_backend, "this OpenCV (" CV_VERSION ") was built without the CUDA target");
  }
  return std::make_unique<YoloOnnxDetector>(c);
}

}  // namespace auriga::stack::detail
