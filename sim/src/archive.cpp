#include "auriga/sim/archive.hpp"

#include <algorithm>
#include <cctype>

#include "auriga/tracks/yaml_duplicate_keys.hpp"

namespace auriga::sim {

std::string doc_table_markdown(const std::vector<FieldDoc>& rows) {
  auto cell = [](std::string s) {
    std::string out;
    for (char c : s) out += (c == '|') ? std::string("\\|") : std::string(1, c);
    return out;
  };
  std::ostringstream ss;
  ss << "| key | type | unit | default | range | meaning |\n";
  ss << "|---|---|---|---|---|---|\n";
  for (const auto& r : rows) {
    ss << "| `" << r.path << "` | " << cell(r.type) << " | " << cell(r.unit) << " | ";
    if (!r.default_value.empty()) ss << '`' << cell(r.default_value) << '`';
    ss << " | " << cell(r.range) << " | " << cell(r.doc) << " |\n";
  }
  return ss.str();
}

namespace {

struct PathPart {
  std::string key;  // map key (may be empty when only an index)
  int index = -1;   // list index, or -1
};

std::vector<PathPart> split_path(const std::string& path, const std::string& source) {
  std::vector<PathPart> parts;
  std::size_t i = 0;
  while (i <= path.size()) {
    std::size_t dot = path.find('.', i);
    std::string piece = path.substr(i, dot == std::string::npos ? std::string::npos : dot - i);
    if (piece.empty()) throw ScenarioError(source + ": empty key in path \"" + path + "\"");
    PathPart part;
    std::size_t br = piece.find('[');
    part.key = piece.substr(0, br);
    if (part.key.empty()) throw ScenarioError(source + ": empty key in path \"" + path + "\"");
    parts.push_back(part);
    while (br != std::string::npos) {
      std::size_t close = piece.find(']', br);
      if (close == std::string::npos) throw ScenarioError(source + ": unclosed '[' in \"" + path + "\"");
      std::string num = piece.substr(br + 1, close - br - 1);
      if (num.empty() || !std::all_of(num.begin(), num.end(), [](unsigned char c) { return std::isdigit(c); }))
        throw ScenarioError(source + ": list index must be a number in \"" + path + "\"");
      if (num.size() > 6)  // std::stoi would throw out_of_range past 2^31 (found by fuzzing, issue 16)
        throw ScenarioError(source + ": no list element [" + num + "] to set");
      parts.push_back({{}, std::stoi(num)});
      br = piece.find('[', close);
    }
    if (dot == std::string::npos) break;
    i = dot + 1;
  }
  return parts;
}

}  // namespace

void apply_override(YAML::Node& root, const std::string& assignment, OverrideSources& sources) {
  const std::string source = "--set " + assignment;
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError(source + ": expected key.path=value");
  const std::string path = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(source + ": value is not valid YAML: " + e.msg);
  }
  if (!root || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  const auto parts = split_path(path, source);
  YAML::Node cur;
  cur.reset(root);
  std::string walked;  // the key path down to parts[k]
  for (std::size_t k = 0; k < parts.size(); ++k) {
    const bool last = k + 1 == parts.size();
    const PathPart& p = parts[k];
    walked += p.index >= 0 ? "[" + std::to_string(p.index) + "]" : (walked.empty() ? "" : ".") + p.key;
    if (p.index >= 0) {
      if (!cur.IsSequence() || p.index >= static_cast<int>(cur.size()))
        throw ScenarioError(source + ": no list element [" + std::to_string(p.index) + "] to set");
      if (last) {
        cur[p.index] = value;
      } else {
        YAML::Node next = cur[p.index];
        cur.reset(next);
      }
      continue;
    }
    if (!cur.IsMap() && !cur.IsNull())
      throw ScenarioError(source + ": \"" + p.key + "\" is not inside a map");
    if (last) {
      cur[p.key] = value;
    } else {
      if (!cur[p.key] || cur[p.key].IsNull()) {
        // a map the file does not have: an unknown key here is the override's typo
        cur[p.key] = YAML::Node(YAML::NodeType::Map);
        sources.emplace(walked, source);
      }
      YAML::Node next = cur[p.key];
      cur.reset(next);
    }
  }
  sources[path] = source;
}

YAML::Node parse_yaml(const std::string& text, const std::string& file) {
  try {
    YAML::Node n = YAML::Load(text);
    if (!n || n.IsNull()) return YAML::Node(YAML::NodeType::Map);
    if (std::string dup = tracks::duplicate_key_message(n, file); !dup.empty()) throw ScenarioError(dup);
    return n;
  } catch (const YAML::ParserException& e) {
    std::ostringstream ss;
    ss << file << ":" << e.mark.line + 1 << ":" << e.mark.column + 1 << ": YAML syntax error: " << e.msg;
    throw ScenarioError(ss.str());
  }
}

}  // namespace auriga::sim
