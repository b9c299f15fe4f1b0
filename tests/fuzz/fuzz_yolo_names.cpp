// Fuzz target: the yolo_onnx backend's class names file (signs.yolo.names, or the model's
// sidecar <model>.yaml: an Ultralytics names YAML or data.yaml, read by the stack's own parser of
// that YAML subset). A bad file must be std::invalid_argument naming file:line:column; names that
// read are at least one, none empty, and reading them again gives the same.
#include "fuzz_support.hpp"
#include "signs/signs_internal.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string file = auriga::fuzz::scratch_file("names.yaml", data, size);
  std::vector<std::string> names;
  try {
    names = auriga::stack::detail::load_yolo_names(file);
  } catch (const std::invalid_argument& e) {
    if (std::string(e.what()).rfind(file + ":", 0) != 0)
      auriga::fuzz::invariant_failed(std::string("an error that does not name the file first: ") + e.what());
    return 0;
  }
  if (names.empty()) auriga::fuzz::invariant_failed("no class names, yet no error");
  for (const auto& n : names)
    if (n.empty()) auriga::fuzz::invariant_failed("an empty class name, yet no error");
  if (auriga::stack::detail::load_yolo_names(file) != names)
    auriga::fuzz::invariant_failed("the same file read twice gives other names");
  return 0;
}
