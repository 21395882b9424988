// The --set overrides: "dotted.key=VALUE" applied to the YAML tree before it is read.

#include <algorithm>

#include "overrides.hpp"

namespace aic::io::detail {

// ---- overrides ---------------------------------------------------------------------------------

void apply_override(YAML::Node& root, const std::string& text, Provenance& provenance,
                    std::vector<std::string>& problems) {
  const std::string where = "--set " + text;
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos) {
    problems.push_back(where + ": expected dotted.key=VALUE, found no '='");
    return;
  }
  const std::string key = text.substr(0, eq);
  std::vector<std::string> segments;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    segments.push_back(
        key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (std::any_of(segments.begin(), segments.end(), [](const std::string& s) {
        return s.empty() || s.find_first_of(" \t") != std::string::npos;
      })) {
    problems.push_back(where + ": expected dotted.key=VALUE, got an empty or malformed key '" +
                       key + "'");
    return;
  }
  YAML::Node value;
  try {
    value = YAML::Load(text.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    problems.push_back(where + ": VALUE is not valid YAML: " + e.msg);
    return;
  }
  // A null VALUE ("key=null", "key=~" or "key=") removes the key.
  const bool remove = value.IsNull();
  if (root.IsNull() || !root.IsDefined()) {
    if (remove) return;
    root = YAML::Node(YAML::NodeType::Map);
  }
  if (!root.IsMap()) {
    problems.push_back(where + ": the document is not a map, cannot set " + key);
    return;
  }
  YAML::Node current;
  current.reset(root);
  std::string path;
  for (std::size_t i = 0; i + 1 < segments.size(); ++i) {
    path = join_path(path, segments[i]);
    YAML::Node child;
    bool found = false;
    for (auto it = current.begin(); it != current.end(); ++it) {
      if (it->first.IsScalar() && it->first.Scalar() == segments[i]) {
        child.reset(it->second);
        found = true;
        break;
      }
    }
    if (remove && (!found || !child.IsMap())) return;  // nothing there to remove
    if (!found || child.IsNull()) {
      current[segments[i]] = YAML::Node(YAML::NodeType::Map);
      provenance.overridden.emplace_back(path, text);
      child.reset(current[segments[i]]);
    } else if (!child.IsMap()) {
      problems.push_back(where + ": " + path + " is not a map, cannot set " + key);
      return;
    }
    current.reset(child);
  }
  if (remove) {
    while (current.remove(segments.back())) {
      // removes every occurrence, duplicates included
    }
  } else {
    current[segments.back()] = value;
  }
  provenance.overridden.emplace_back(key, text);
}

}  // namespace aic::io::detail
