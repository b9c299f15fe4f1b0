// Cost of the sign detectors per 640x480 frame, OpenCV on one and two threads:
// - yolo_onnx (letterbox, cv::dnn forward, decode, NMS) with the shipped model
//   (stack/models/signs_yolo.onnx) or the one named by AURIGA_SIGNS_MODEL. Budget
//   (ARCHITECTURE.md): <= 15 ms per frame on one core.
// - classic (colour proposals, descriptors, forest, box correction) with the shipped
//   stack/models/signs_classic.yml.gz or AURIGA_SIGNS_CLASSIC_MODEL, and its proposal stage alone.
// Run: bench_signs --benchmark_min_time=2
#include <cstdlib>
#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "auriga/stack/signs.hpp"
#include "auriga/stack/signs_classic.hpp"

namespace auriga::stack {
namespace {

std::string model_file() {
  if (const char* m = std::getenv("AURIGA_SIGNS_MODEL")) return m;
  return std::string(AURIGA_SOURCE_DIR) + "/stack/models/signs_yolo.onnx";
}

// a road-like frame: sky and floor gradients, noise, two sign-sized blobs
cv::Mat frame() {
  cv::Mat f(480, 640, CV_8UC3);
  for (int y = 0; y < f.rows; ++y)
    f.row(y).setTo(y < 200 ? cv::Scalar(200 - y / 4, 180, 170) : cv::Scalar(90, 92, 95 + (y - 200) / 8));
  cv::Mat noise(f.size(), CV_8UC3);
  cv::randn(noise, cv::Scalar::all(0), cv::Scalar::all(6));
  f += noise;
  cv::circle(f, {470, 190}, 18, cv::Scalar(30, 30, 200), cv::FILLED);
  cv::rectangle(f, cv::Rect(520, 160, 30, 30), cv::Scalar(200, 80, 20), cv::FILLED);
  return f;
}

std::string classic_model_file() {
  if (const char* m = std::getenv("AURIGA_SIGNS_CLASSIC_MODEL")) return m;
  return std::string(AURIGA_SOURCE_DIR) + "/stack/models/signs_classic.yml.gz";
}

// one detector on the road-like frame, OpenCV on st.range(0) threads
void bench_detector(benchmark::State& st, SignBackend backend, const std::string& model) {
  cv::setNumThreads(static_cast<int>(st.range(0)));
  SignsConfig c;
  c.enabled = true;
  c.backend = backend;
  c.model = model;
  if (!std::filesystem::exists(c.model)) {
    st.SkipWithError(("no model " + c.model).c_str());
    return;
  }
  auto det = make_sign_detector(c);
  const cv::Mat f = frame();
  det->detect(f, 0.0);
  std::size_t n = 0;
  for (auto _ : st) {
    auto d = det->detect(f, 0.0);
    n += d.size();
    benchmark::DoNotOptimize(d);
  }
  st.counters["detections"] = static_cast<double>(n) / static_cast<double>(st.iterations());
}

void BM_YoloOnnxDetect640x480(benchmark::State& st) { bench_detector(st, SignBackend::YoloOnnx, model_file()); }
BENCHMARK(BM_YoloOnnxDetect640x480)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ClassicDetect640x480(benchmark::State& st) { bench_detector(st, SignBackend::Classic, classic_model_file()); }
BENCHMARK(BM_ClassicDetect640x480)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_ClassicProposals640x480(benchmark::State& st) {
  cv::setNumThreads(static_cast<int>(st.range(0)));
  const cv::Mat f = frame();
  const ClassicSignConfig c;
  std::size_t n = 0;
  for (auto _ : st) {
    auto p = classic_sign_proposals(f, c);
    n += p.size();
    benchmark::DoNotOptimize(p);
  }
  st.counters["proposals"] = static_cast<double>(n) / static_cast<double>(st.iterations());
}
BENCHMARK(BM_ClassicProposals640x480)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace auriga::stack
