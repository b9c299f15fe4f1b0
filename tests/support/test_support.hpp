// Shared helpers of the test suites.
#pragma once

#include <filesystem>
#include <string>

namespace auriga::test {

/// The AurigaSim source tree.
std::filesystem::path source_dir();
/// ../shared/data next to the source tree (reference data); empty if absent.
std::filesystem::path shared_data_dir();
/// A fresh empty directory under the system's temp area, unique per test and per process (the
/// same test run from two build folders at once does not share its scratch space).
std::filesystem::path temp_dir(const std::string& name);
/// Whole file as bytes.
std::string read_file(const std::filesystem::path& file);
/// Writes `text` to `file`, creating its folder.
void write_file(const std::filesystem::path& file, const std::string& text);

}  // namespace auriga::test
