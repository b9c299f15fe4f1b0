#include "test_support.hpp"

#include <cstdlib>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace auriga::test {

std::filesystem::path source_dir() {
  if (const char* env = std::getenv("AURIGA_SOURCE_DIR")) return env;
  return AURIGA_SOURCE_DIR;
}

std::filesystem::path shared_data_dir() {
  for (auto p : {source_dir() / ".." / "shared" / "data", source_dir() / "shared" / "data"}) {
    if (std::filesystem::is_directory(p)) return std::filesystem::canonical(p);
  }
  return {};
}

std::filesystem::path temp_dir(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string id = name;
  if (info) id = std::string(info->test_suite_name()) + "." + info->name() + "." + name;
  auto dir = std::filesystem::temp_directory_path() / "aurigasim-tests" / (id + "." + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string read_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_file(const std::filesystem::path& file, const std::string& text) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream out(file, std::ios::binary);
  out << text;
}

}  // namespace auriga::test
