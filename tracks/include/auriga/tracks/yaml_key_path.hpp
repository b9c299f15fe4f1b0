// The node of a key path ("parking[0].cars[1].bay") in a YAML tree, for error positions.
// Header-only (yaml-cpp), like yaml_duplicate_keys.hpp: the scenario loader uses it too.
#pragma once

#include <string>

#include <yaml-cpp/yaml.h>

namespace auriga::tracks {

/// The node at `path` below `root` (maps by key, lists by [index]), or the deepest node of the
/// path that the document has (a missing key is reported at its parent map).
inline YAML::Node yaml_node_at(const YAML::Node& root, const std::string& path) {
  // reset, never assign: assigning a yaml-cpp node writes through to the tree
  YAML::Node at;
  at.reset(root);
  std::size_t i = 0;
  while (i < path.size()) {
    const std::size_t j = path.find_first_of(".[", i);
    const std::string name = path.substr(i, j == std::string::npos ? std::string::npos : j - i);
    if (!name.empty()) {
      if (!at.IsMap() || !at[name]) break;
      YAML::Node next = at[name];
      at.reset(next);
    }
    if (j == std::string::npos) break;
    if (path[j] == '[') {
      const std::size_t close = path.find(']', j);
      if (close == std::string::npos) break;
      const std::size_t n = std::stoul(path.substr(j + 1, close - j - 1));
      if (!at.IsSequence() || n >= at.size()) break;
      YAML::Node next = at[n];
      at.reset(next);
      i = close + 1;
      if (i < path.size() && path[i] == '.') ++i;
    } else {
      i = j + 1;
    }
  }
  return at;
}

}  // namespace auriga::tracks
