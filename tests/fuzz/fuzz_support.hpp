// Shared by the fuzz targets: one entry point per target (LLVMFuzzerTestOneInput). Built with
// libFuzzer under AURIGA_FUZZ (clang, ASan + UBSan); otherwise linked to replay_main.cpp, which
// runs the saved regression inputs through the same entry point in the default test run.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

namespace auriga::fuzz {

/// A broken invariant the sanitizers would not see: print it and abort (the fuzzer keeps the input).
[[noreturn]] inline void invariant_failed(const std::string& what) {
  std::fprintf(stderr, "fuzz invariant broken: %s\n", what.c_str());
  std::abort();
}

/// Splits "#set key=value" lines off a YAML input: the lines stay in the text (they are YAML
/// comments), their assignments become --set overrides.
inline std::vector<std::string> set_lines(const std::string& text) {
  std::vector<std::string> out;
  std::size_t i = 0;
  while (i < text.size()) {
    std::size_t end = text.find('\n', i);
    if (end == std::string::npos) end = text.size();
    if (text.compare(i, 5, "#set ") == 0) out.push_back(text.substr(i + 5, end - i - 5));
    i = end + 1;
  }
  return out;
}

}  // namespace auriga::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
