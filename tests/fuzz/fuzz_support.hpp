// Shared by the fuzz targets: one entry point per target (LLVMFuzzerTestOneInput). Built with
// libFuzzer under AURIGA_FUZZ (clang, ASan + UBSan); otherwise linked to replay_main.cpp, which
// runs the saved regression inputs through the same entry point in the default test run.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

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

/// A folder of this process's own under the system's temporary folder (libFuzzer's -jobs run
/// several processes at once), made on first use.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    auto d = std::filesystem::temp_directory_path() / ("auriga-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

/// Writes the input to scratch_dir()/name (for loaders that take a file path) and returns the path.
inline std::string scratch_file(const std::string& name, const std::uint8_t* data, std::size_t size) {
  const auto path = scratch_dir() / name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  out.close();
  if (!out) invariant_failed("cannot write the scratch file " + path.string());
  return path.string();
}

}  // namespace auriga::fuzz

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
