// Duplicate keys in a parsed YAML tree. yaml-cpp accepts `name: a` then `name: b` in one map
// silently (both pairs are kept, a lookup returns the first), so the project's loaders (road,
// scenario, sweep and lane config files) look for them right after parsing and reject the file
// naming both positions.
//
// Header-only and it needs yaml-cpp: include it only where yaml-cpp is linked (tracks' io.cpp,
// sim's archive); the public interface of auriga::tracks does not depend on yaml-cpp.
#pragma once

#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace auriga::tracks {

/// The first duplicate key found (document order): its key path and both positions (0-based
/// line and column, as yaml-cpp's marks).
struct DuplicateKey {
  std::string path;  // "layout.lane_count", "segments[2].kind"
  YAML::Mark first, second;
};

/// Where `root` has a map with the same scalar key twice, depth first in document order.
/// Nodes reached twice through aliases are walked once (no blow-up on alias chains).
inline std::optional<DuplicateKey> find_duplicate_key(const YAML::Node& root) {
  struct Item {
    YAML::Node node;
    std::string path;
  };
  std::set<std::pair<int, int>> walked;  // marks of the containers already walked
  std::vector<Item> stack{{root, {}}};
  std::optional<DuplicateKey> found;
  auto better = [&](const DuplicateKey& d) {
    const auto at = [](const YAML::Mark& m) { return std::pair{m.line, m.column}; };
    if (!found || at(d.second) < at(found->second)) found = d;
  };
  while (!stack.empty()) {
    Item it = std::move(stack.back());
    stack.pop_back();
    const YAML::Node& n = it.node;
    if (!n.IsMap() && !n.IsSequence()) continue;
    const YAML::Mark m = n.Mark();
    if (m.line >= 0 && !walked.insert({m.line, m.column}).second) continue;
    if (n.IsSequence()) {
      for (std::size_t i = 0; i < n.size(); ++i) stack.push_back({n[i], it.path + "[" + std::to_string(i) + "]"});
      continue;
    }
    std::vector<std::pair<std::string, YAML::Mark>> keys;
    for (const auto& kv : n) {
      if (kv.first.IsScalar()) {
        const std::string& k = kv.first.Scalar();
        for (const auto& [seen, at] : keys) {
          if (seen == k) {
            better({it.path.empty() ? k : it.path + "." + k, at, kv.first.Mark()});
            break;
          }
        }
        keys.emplace_back(k, kv.first.Mark());
        stack.push_back({kv.second, it.path.empty() ? k : it.path + "." + k});
      } else {
        stack.push_back({kv.first, it.path + ".<key>"});
        stack.push_back({kv.second, it.path + ".<value>"});
      }
    }
  }
  return found;
}

/// "file:L:C: path: duplicate key (first at file:L:C)", 1-based, or "" when there is none.
inline std::string duplicate_key_message(const YAML::Node& root, const std::string& file) {
  const auto d = find_duplicate_key(root);
  if (!d) return {};
  auto pos = [&](const YAML::Mark& m) {
    return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
  };
  return pos(d->second) + ": " + d->path + ": duplicate key (first at " + pos(d->first) + ")";
}

}  // namespace auriga::tracks
