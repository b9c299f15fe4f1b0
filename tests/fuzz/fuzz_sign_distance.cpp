// Fuzz target: the sign-distance calibration (signs.distance.file, sign_distance.yml of
// `aurigasim calibrate sign-distance`; OpenCV YAML). A bad file must be
// std::invalid_argument; a calibration that loads must give finite distances within its
// [min_distance_m, max_distance_m] for every class and box height, and save and load back to
// the same numbers.
#include <cmath>

#include "auriga/stack/signs.hpp"
#include "fuzz_support.hpp"

namespace {

bool same(const auriga::stack::SignDistanceModel& a, const auriga::stack::SignDistanceModel& b) {
  if (a.calibration_height_px != b.calibration_height_px || a.fx != b.fx || a.cx != b.cx ||
      a.min_distance_m != b.min_distance_m || a.max_distance_m != b.max_distance_m)
    return false;
  for (std::size_t k = 0; k < a.curves.size(); ++k)
    if (a.curves[k].a != b.curves[k].a || a.curves[k].b != b.curves[k].b || a.curves[k].c != b.curves[k].c) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace auriga::stack;
  const std::string file = auriga::fuzz::scratch_file("sign_distance.yml", data, size);
  SignDistanceModel m;
  try {
    m = load_sign_distance(file);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  for (int k = 0; k < kSignClassCount; ++k) {
    for (const double h : {0.0, 0.5, 3.0, 17.0, 60.0, 240.0, 1e6}) {
      const double z = invert_sign_height(m.curves[static_cast<std::size_t>(k)], h, m);
      if (!std::isfinite(z) || z < m.min_distance_m || z > m.max_distance_m)
        auriga::fuzz::invariant_failed("class " + std::to_string(k) + ", height " + std::to_string(h) +
                                       " px: distance " + std::to_string(z) + " outside [min, max]");
    }
    SignDetection d;
    d.class_id = k;
    d.box = cv::Rect2f(10.0f, 20.0f, 30.0f, 40.0f);
    estimate_distance(m, cv::Size(640, 480), d);
    if (d.has_distance && (!std::isfinite(d.distance_m) || !std::isfinite(d.lateral_m)))
      auriga::fuzz::invariant_failed("class " + std::to_string(k) + ": a distance or lateral offset that is not finite");
  }
  const std::string saved = (auriga::fuzz::scratch_dir() / "saved.yml").string();
  save_sign_distance(m, saved);
  try {
    if (!same(load_sign_distance(saved), m)) auriga::fuzz::invariant_failed("the saved calibration loads back other numbers");
  } catch (const std::invalid_argument& e) {
    auriga::fuzz::invariant_failed(std::string("the saved calibration does not load: ") + e.what());
  }
  return 0;
}
