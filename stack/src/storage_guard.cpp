#include "storage_guard.hpp"

#include <fstream>
#include <iterator>
#include <stdexcept>
#include <vector>

namespace auriga::stack::detail {
namespace {

[[noreturn]] void bad_shape(const std::string& source, std::size_t line, std::size_t column, const std::string& what) {
  throw std::invalid_argument(source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + what +
                              " (not valid YAML, and a shape OpenCV's YAML parser does not return on)");
}

constexpr std::size_t kNone = std::string_view::npos;

// Scans a flow collection ({...} or [...]) from text[pos], which holds its opening bracket, the
// way OpenCV's parseValue reads one: a bracket opens a collection only where a value starts
// (after `[`, `,` in a sequence, or a key's `:`); inside a plain scalar `[`, `{` and quotes are
// characters (found by fuzzing: `[-a[b%]A: -[` closed at the first `]` for OpenCV, not at the
// model's matching one); a plain scalar ends at `,`, `]`, `}` or a control character; a key
// runs to its `:`. Returns the position after the closing bracket, or kNone where OpenCV
// reports an error itself (a missing `:` or `,`, an unclosed collection or string).
std::size_t flow_end(std::string_view text, std::size_t pos) {
  enum class At { KeyStart, ValueStart, Scalar, AfterValue };
  std::vector<bool> maps;  // the open collections, innermost last: true for a map
  auto open = [&](char c) { maps.push_back(c == '{'); return c == '{' ? At::KeyStart : At::ValueStart; };
  auto printable = [](char c) { return static_cast<unsigned char>(c) >= 0x20; };  // OpenCV's cv_isprint
  At at = open(text[pos++]);
  while (pos < text.size()) {
    const char c = text[pos];
    if (at != At::Scalar) {
      if (c == ' ' || c == '\r' || c == '\n') { ++pos; continue; }
      if (c == '#') {  // a comment, to the end of the line
        pos = text.find('\n', pos);
        if (pos == kNone) return kNone;
        continue;
      }
    }
    if (c == ']' || c == '}') {  // in KeyStart: an empty map or a trailing comma, closed by OpenCV too
      maps.pop_back();
      ++pos;
      if (maps.empty()) return pos;
      at = At::AfterValue;
      continue;
    }
    switch (at) {
      case At::KeyStart: {
        std::size_t q = pos;
        while (q < text.size() && printable(text[q]) && text[q] != ':') ++q;
        if (q >= text.size() || text[q] != ':') return kNone;  // "Missing ':'"
        pos = q + 1;
        at = At::ValueStart;
        continue;
      }
      case At::ValueStart:
        if (c == '[' || c == '{') {
          at = open(c);
          ++pos;
        } else if (c == '"' || c == '\'') {
          std::size_t q = pos + 1;
          for (; q < text.size() && printable(text[q]); ++q) {
            if (c == '"' && text[q] == '\\') ++q;
            else if (text[q] == c) {
              if (c == '\'' && q + 1 < text.size() && text[q + 1] == '\'') ++q;  // '' inside '...'
              else break;
            }
          }
          if (q >= text.size() || text[q] != c) return kNone;  // "Invalid character"
          pos = q + 1;
          at = At::AfterValue;
        } else if (c == '!') {  // a type tag, then the value
          while (pos < text.size() && printable(text[pos]) && text[pos] != ' ') ++pos;
        } else {
          at = At::Scalar;
        }
        continue;
      case At::Scalar:
        if (c == ',') {
          at = maps.back() ? At::KeyStart : At::ValueStart;
          ++pos;
        } else if (!printable(c)) {
          at = At::AfterValue;
        } else {
          ++pos;
        }
        continue;
      case At::AfterValue:
        if (c != ',') return kNone;  // "Missing , between the elements"
        at = maps.back() ? At::KeyStart : At::ValueStart;
        ++pos;
        continue;
    }
  }
  return kNone;
}

// The next character from `pos` that OpenCV's skipSpaces stops at: spaces, line ends and
// comments skipped. kNone at the end of the text.
std::size_t next_significant(std::string_view text, std::size_t pos) {
  while (pos < text.size()) {
    const char c = text[pos];
    if (c == ' ' || c == '\r' || c == '\n') ++pos;
    else if (c == '#') {
      pos = text.find('\n', pos);
      if (pos == kNone) return kNone;
    } else
      return pos;
  }
  return kNone;
}

bool at(std::string_view text, std::size_t pos, std::string_view s) { return text.substr(pos, s.size()) == s; }

struct Locator {
  std::string_view text;
  const std::string& source;
  [[noreturn]] void fail(std::size_t pos, const std::string& what) const {
    std::size_t line = 1;
    for (std::size_t i = 0; i < pos; ++i) line += text[i] == '\n';
    bad_shape(source, line, column(pos) + 1, what);
  }
  std::size_t column(std::size_t pos) const {
    const std::size_t line_start = pos == 0 ? kNone : text.rfind('\n', pos - 1);
    return line_start == kNone ? pos : pos - line_start - 1;
  }
};

// Where the top-level block collection starting at `pos` ends: the first line (blank and
// comment lines aside) indented less than its column, or a `...` at its column; kNone when it
// runs to the end of the text.
std::size_t block_end(std::string_view text, std::size_t pos, std::size_t root_col) {
  std::size_t line = text.find('\n', pos);
  while (line != kNone) {
    const std::size_t start = line + 1;
    line = text.find('\n', start);
    const std::size_t first = text.find_first_not_of(" \r", start);
    if (first == kNone) return kNone;
    if (text[first] == '\n' || text[first] == '#') continue;
    const std::size_t col = first - start;
    if (col < root_col || (col == root_col && at(text, first, "..."))) return first;
  }
  return kNone;
}

}  // namespace

// A model of the top-level loop of OpenCV 4.6's YAMLParser::parse (persistence_yml.cpp), which is
// where it loops: (1) after a top-level collection it steps three characters unconditionally,
// expecting `---` or `...`; anything else sends it past the line into its buffer's stale bytes;
// (2) looking for the next document, it spins on a `-` that does not begin `---`. Nested
// collections are left to OpenCV, whose errors there are exceptions.
void check_opencv_storage_text(std::string_view text, const std::string& source) {
  // OpenCV's parsers take the text as a C string: a NUL inside it crashes the XML one (a null
  // dereference, found by fuzzing) and no text storage file holds one
  if (const std::size_t nul = text.find('\0'); nul != kNone) {
    const Locator loc{text, source};
    loc.fail(nul, "a NUL byte: not a text file");
  }
  const Locator loc{text, source};
  // OpenCV's skipSpaces reads the next line on a carriage return, dropping the rest of the line
  // after it: after a lone `\r` the parser's view of the text parts from this model's (found by
  // fuzzing: `...\r` then text, then `-` at column 0, never returned). A `\r` ending a line
  // (`\r\n`) means the same to both.
  for (std::size_t cr = text.find('\r'); cr != kNone; cr = text.find('\r', cr + 1))
    if (cr + 1 < text.size() && text[cr + 1] != '\n')
      loc.fail(cr, "a carriage return inside a line (line ends must be \\n or \\r\\n)");
  // OpenCV's XML parser dereferences null on malformed declarations and tags (`<?xml ve`, 9
  // bytes: found by fuzzing), so the stack reads YAML only, and parses it as YAML whatever it
  // starts with
  const std::size_t first_char = text.find_first_not_of(" \t\r\n");
  if (first_char == kNone) return;
  if (text[first_char] == '<')
    loc.fail(first_char, "an XML file: the stack reads OpenCV YAML storage only (OpenCV 4.6's XML parser crashes on "
                         "malformed files); write it as .yml");
  bool first = true;
  std::size_t pos = 0;
  for (;;) {
    // 1. reach the next document: directives, `---`, or (the first time) a collection's start
    std::size_t p;
    for (;;) {
      p = next_significant(text, pos);
      if (p == kNone) return;
      if (text[p] == '%') {
        pos = text.find('\n', p);
        if (pos == kNone) return;
      } else if (at(text, p, "---")) {
        p += 3;
        break;
      } else if (text[p] == '-') {
        if (!first) loc.fail(p, "a '-' where a new document ('---') must start");
        break;
      } else {
        if (!first) return;  // OpenCV: "The YAML streams must start with '---'", or its syntax error
        break;
      }
    }
    // 2. the document's top-level collection, unless it is empty (`...`)
    p = next_significant(text, p);
    if (p == kNone) return;
    if (!at(text, p, "...")) {
      // a type tag (`!!opencv-matrix`, `!A`) before the collection: the collection's column is
      // where its value starts, which may be on a later line (found by fuzzing: `!A A:d`, then
      // `-d` at column 0, never returned)
      if (text[p] == '!') {
        std::size_t q = p;
        while (q < text.size() && text[q] != ' ' && static_cast<unsigned char>(text[q]) >= 0x20 && text[q] != 0x7f) ++q;
        p = next_significant(text, q);
        if (p == kNone) return;
      }
      const bool flow = text[p] == '{' || text[p] == '[';
      const std::size_t root_col = loc.column(p);
      const std::size_t end = flow ? flow_end(text, p) : block_end(text, p, root_col);
      if (end == kNone) return;  // to the end of the text, or an unclosed flow OpenCV reports
      // 3. what follows must be the next document's `---` or the end marker `...`
      p = next_significant(text, end);
      if (p == kNone) return;
      if (!at(text, p, "---") && !at(text, p, "..."))
        loc.fail(p, flow ? std::string("text after the top-level flow collection")
                         : "indented less than the top-level collection above it (column " +
                               std::to_string(root_col + 1) + ")");
    }
    pos = p + 3;
    first = false;
  }
}

bool open_storage_for_read(const std::string& file, cv::FileStorage& fs) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file + ": cannot open the file");
  auto ends_with = [&](std::string_view e) {
    return file.size() >= e.size() && file.compare(file.size() - e.size(), e.size(), e) == 0;
  };
  if (ends_with(".gz")) {
    // OpenCV picks the parser by the name inside (.xml.gz: XML, which the stack does not read)
    if (!ends_with(".yml.gz") && !ends_with(".yaml.gz"))
      throw std::invalid_argument(file + ": a compressed storage file must be .yml.gz or .yaml.gz (the stack reads "
                                  "OpenCV YAML only)");
    return fs.open(file, cv::FileStorage::READ | cv::FileStorage::FORMAT_YAML);
  }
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
  check_opencv_storage_text(text, file);
  return fs.open(text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML);
}

}  // namespace auriga::stack::detail
