// Fuzz target: the road file loader. Bad input must be a RoadFileError; a road that loads must
// write and read back to the same text (the format's exact round trip).
#include "auriga/tracks/io.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::string saved;
  try {
    saved = auriga::tracks::road_to_yaml(auriga::tracks::road_from_yaml(text, "fuzz.yaml"));
  } catch (const auriga::tracks::RoadFileError&) {
    return 0;
  }
  try {
    if (auriga::tracks::road_to_yaml(auriga::tracks::road_from_yaml(saved, "saved.yaml")) != saved)
      auriga::fuzz::invariant_failed("the saved road does not load back the same");
  } catch (const auriga::tracks::RoadFileError& e) {
    auriga::fuzz::invariant_failed(std::string("the saved road does not load: ") + e.what());
  }
  return 0;
}
