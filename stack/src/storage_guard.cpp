#include "storage_guard.hpp"

#include <fstream>
#include <iterator>
#include <stdexcept>

namespace auriga::stack::detail {
namespace {

bool starts_with(std::string_view s, std::string_view p) { return s.substr(0, p.size()) == p; }

[[noreturn]] void bad_shape(const std::string& source, std::size_t line, std::size_t column, const std::string& what) {
  throw std::invalid_argument(source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + what +
                              " (not valid YAML, and a shape OpenCV's YAML parser does not return on)");
}

// Scans a flow collection ({...} or [...]) from text[pos], which holds its opening bracket,
// honouring quoted strings. Returns the position after its closing bracket, or npos when the text
// ends first (OpenCV reports that itself).
std::size_t flow_end(std::string_view text, std::size_t pos) {
  int depth = 0;
  char quote = 0;
  for (; pos < text.size(); ++pos) {
    const char c = text[pos];
    if (quote) {
      if (c == '\\' && quote == '"') ++pos;
      else if (c == quote) quote = 0;
      else if (c == '\n') quote = 0;  // OpenCV refuses multi-line strings itself
      continue;
    }
    if (c == '"' || c == '\'') quote = c;
    else if (c == '{' || c == '[') ++depth;
    else if ((c == '}' || c == ']') && --depth == 0) return pos + 1;
  }
  return std::string_view::npos;
}

}  // namespace

void check_opencv_yaml_shape(std::string_view text, const std::string& source) {
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos || text[first] == '<' || text[first] == '{') return;

  // Walk the lines: before a document's top-level collection starts, directives (%), comments,
  // blank lines and `---` pass; a block collection starting at column c ends at the first line
  // indented less, which must then be `---` or `...`; a flow collection must be the last thing
  // of its document.
  constexpr std::size_t kNone = std::string_view::npos;
  std::size_t root_col = kNone;  // the current document's top-level block column, none before it starts
  std::size_t after_flow = kNone;  // the position after a top-level flow collection, once closed
  std::size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    std::size_t end = text.find('\n', pos);
    if (end == kNone) end = text.size();
    const std::size_t line_start = pos;
    std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    std::size_t col = line.find_first_not_of(' ');
    if (after_flow != kNone && after_flow > line_start) {
      // the rest of the line that closed a top-level flow collection
      col = line.find_first_not_of(' ', after_flow - line_start);
      if (col == kNone || line[col] == '#') continue;
      bad_shape(source, line_no, col + 1, "text after the top-level flow collection");
    }
    if (col == kNone || line[col] == '#') continue;
    const std::string_view rest = line.substr(col);
    const bool boundary = starts_with(rest, "---") || starts_with(rest, "...");
    if (after_flow != kNone) {
      if (!boundary) bad_shape(source, line_no, col + 1, "text after the top-level flow collection");
    } else if (root_col != kNone && col >= root_col) {
      continue;  // inside the top-level block collection
    } else if (root_col != kNone && !boundary) {
      bad_shape(source, line_no, col + 1,
                "indented less than the top-level collection above it (column " + std::to_string(root_col + 1) + ")");
    }
    // outside any top-level collection (before the first, or at a document boundary)
    root_col = kNone;
    after_flow = kNone;
    std::size_t start = col;  // where a top-level collection starts on this line, if it does
    if (rest[0] == '%') continue;  // a directive: OpenCV skips the whole line
    if (starts_with(rest, "...")) continue;
    if (starts_with(rest, "---")) {
      start = line.find_first_not_of(' ', col + 3);
      if (start == kNone || line[start] == '#') continue;
    }
    if (line[start] == '{' || line[start] == '[') {
      after_flow = flow_end(text, line_start + start);
      if (after_flow == kNone) return;  // unclosed: OpenCV reports it
      // re-read from the line holding the closing bracket
      const std::size_t close_line_start = text.rfind('\n', after_flow - 1);
      const std::size_t next = close_line_start == kNone ? 0 : close_line_start + 1;
      for (std::size_t p = line_start; p < next; ++p)
        if (text[p] == '\n') ++line_no;
      line_no -= 1;  // the loop counts the closing line again
      pos = next;
      continue;
    }
    root_col = start;
  }
}

bool open_storage_for_read(const std::string& file, cv::FileStorage& fs) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file + ": cannot open the file");
  const bool gz = file.size() > 3 && file.compare(file.size() - 3, 3, ".gz") == 0;
  if (gz) return fs.open(file, cv::FileStorage::READ);
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  if (size < 0) throw std::invalid_argument(file + ": cannot read the file");
  if (static_cast<unsigned long long>(size) > kMaxStorageBytes)
    throw std::invalid_argument(file + ": " + std::to_string(size) + " bytes: larger than the " +
                                std::to_string(kMaxStorageBytes >> 20) + " MiB an OpenCV storage file may have here");
  in.seekg(0);
  std::string text(static_cast<std::size_t>(size), '\0');
  if (!in.read(text.data(), size)) throw std::invalid_argument(file + ": cannot read the file");
  if (text.empty()) return false;
  check_opencv_yaml_shape(text, file);
  return fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY);
}

}  // namespace auriga::stack::detail
