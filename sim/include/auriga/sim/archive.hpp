// The scenario's archives: the fields() archives of auriga/tracks/fields_yaml.hpp (one field
// list drives load, save, overrides and the reference doc) throwing ScenarioError, and what
// only scenarios have: --set overrides, YAML parsing that refuses duplicate keys, and the
// Markdown key reference.
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "auriga/tracks/fields_yaml.hpp"

namespace auriga::sim {

/// Bad scenario input. The message reads "file:line:column: key.path: what was expected".
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace detail {
using tracks::detail::format_double;  // sweep and dataset tables write numbers the same way
}  // namespace detail

using tracks::DocWriter;
using tracks::FieldDoc;
using tracks::OverrideSources;
using tracks::YamlWriter;
/// Reads a config struct of a scenario; errors are ScenarioError.
using YamlReader = tracks::YamlReader<ScenarioError>;

/// Markdown table of a key reference.
std::string doc_table_markdown(const std::vector<FieldDoc>& rows);

/// Applies `key.path=value` to a YAML tree (value parsed as YAML), creating maps on the way;
/// list elements are addressed as `props[2].x_m`. Records the source for error messages: the
/// key path set, and every map the override had to create on the way (so a misspelt key in
/// the override is reported as the `--set` that made it, not as the file's).
/// Throws ScenarioError for a malformed override.
void apply_override(YAML::Node& root, const std::string& assignment, OverrideSources& sources);

/// Parses YAML text; syntax errors become ScenarioError with file:line:column.
YAML::Node parse_yaml(const std::string& text, const std::string& file);

}  // namespace auriga::sim
