#include "aic/compare/tolerance.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "aic/compare/error.hpp"

namespace aic::compare {

Tolerance TolerancePatch::applied_to(const Tolerance& base) const {
  Tolerance result = base;
  if (absolute) result.absolute = *absolute;
  if (relative) result.relative = *relative;
  if (time) result.time = *time;
  return result;
}

std::optional<std::size_t> ToleranceSet::find_rule(std::string_view path) const {
  for (std::size_t i = 0; i < rules.size(); ++i) {
    if (glob_match(rules[i].pattern, path)) return i;
  }
  return std::nullopt;
}

Tolerance ToleranceSet::resolve(std::string_view path) const {
  const auto rule = find_rule(path);
  return rule ? rules[*rule].values.applied_to(fallback) : fallback;
}

bool glob_match(std::string_view pattern, std::string_view path) {
  while (!pattern.empty()) {
    if (pattern.starts_with("**")) {
      while (pattern.starts_with('*')) pattern.remove_prefix(1);
      for (std::size_t k = 0; k <= path.size(); ++k) {
        if (glob_match(pattern, path.substr(k))) return true;
      }
      return false;
    }
    if (pattern.front() == '*') {
      pattern.remove_prefix(1);
      for (std::size_t k = 0; k <= path.size(); ++k) {
        if (glob_match(pattern, path.substr(k))) return true;
        if (k < path.size() && path[k] == '/') break;  // a single '*' stays within one level
      }
      return false;
    }
    if (path.empty()) return false;
    if (pattern.front() == '?' ? path.front() == '/' : pattern.front() != path.front()) {
      return false;
    }
    pattern.remove_prefix(1);
    path.remove_prefix(1);
  }
  return path.empty();
}

void validate_pattern(std::string_view pattern, std::string_view where) {
  if (pattern.empty()) {
    throw Error(std::string(where) + ": empty pattern");
  }
  if (pattern.front() != '/') {
    throw Error(std::string(where) + ": pattern '" + std::string(pattern) +
                "' must start with '/' (dataset paths are absolute, e.g. /estimate/*)");
  }
}

namespace {

// Strict number parsing: the whole text must be a number (an optional leading '+' allowed).
std::optional<double> parse_number(std::string_view text) {
  if (text.starts_with('+')) text.remove_prefix(1);
  if (text.empty()) return std::nullopt;
  double value = 0.0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

std::string where_of(const std::string& name, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  if (mark.is_null()) return name;
  return name + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

[[noreturn]] void fail_at(const std::string& name, const YAML::Node& node, const std::string& key,
                          const std::string& what) {
  throw Error(where_of(name, node) + ": " + key + ": " + what);
}

double tolerance_number(const std::string& name, const YAML::Node& key_node, const YAML::Node& node,
                        const std::string& key) {
  // A missing value has no position of its own; point at its key.
  if (node.IsNull()) fail_at(name, key_node, key, "expected a number, found nothing");
  if (!node.IsScalar()) {
    fail_at(name, node, key,
            node.IsNull() ? "expected a number, found nothing"
                          : "expected a number, found a " +
                                std::string(node.IsMap() ? "mapping" : "sequence"));
  }
  const auto value = parse_number(node.Scalar());
  if (!value) fail_at(name, node, key, "'" + node.Scalar() + "' is not a number");
  if (!std::isfinite(*value) || *value < 0.0) {
    fail_at(name, node, key, "'" + node.Scalar() + "' must be a finite number >= 0");
  }
  return *value;
}

// Iterates a mapping, rejecting non-scalar and repeated keys, and calls `visit(key, key_node,
// value_node)` for each entry.
template <typename Visit>
void for_each_entry(const std::string& name, const YAML::Node& map, const std::string& context,
                    Visit&& visit) {
  std::set<std::string> seen;
  for (auto it = map.begin(); it != map.end(); ++it) {
    const YAML::Node key_node = it->first;
    if (!key_node.IsScalar()) {
      throw Error(where_of(name, key_node) + ": " + context + ": keys must be plain names");
    }
    const std::string key = key_node.Scalar();
    if (!seen.insert(key).second) {
      throw Error(where_of(name, key_node) + ": " + context + ": key '" + key + "' is given twice");
    }
    visit(key, key_node, it->second);
  }
}

std::string joined(const std::string& context, const std::string& key) {
  return context.empty() ? key : context + "." + key;
}

// Reads atol / rtol / time_tolerance (and, when `with_pattern`, pattern) from one mapping.
void read_fields(const std::string& name, const YAML::Node& map, const std::string& context,
                 bool with_pattern, TolerancePatch& patch, std::string* pattern) {
  const char* expected =
      with_pattern ? "pattern, atol, rtol, time_tolerance" : "atol, rtol, time_tolerance";
  for_each_entry(name, map, context,
                 [&](const std::string& key, const YAML::Node& key_node, const YAML::Node& value) {
                   const std::string path = joined(context, key);
                   if (key == "atol") {
                     patch.absolute = tolerance_number(name, key_node, value, path);
                   } else if (key == "rtol") {
                     patch.relative = tolerance_number(name, key_node, value, path);
                   } else if (key == "time_tolerance") {
                     patch.time = tolerance_number(name, key_node, value, path);
                   } else if (with_pattern && key == "pattern") {
                     if (!value.IsScalar())
                       fail_at(name, value, path, "expected a glob pattern string");
                     validate_pattern(value.Scalar(), where_of(name, value) + ": " + path);
                     *pattern = value.Scalar();
                   } else {
                     throw Error(where_of(name, key_node) + ": " + context + ": unknown key '" +
                                 key + "' (expected one of: " + expected + ")");
                   }
                 });
}

}  // namespace

ToleranceFile parse_tolerance_yaml(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw Error(name + ":" + std::to_string(e.mark.line + 1) + ":" +
                std::to_string(e.mark.column + 1) + ": invalid YAML: " + e.msg);
  }
  ToleranceFile result;
  if (root.IsNull()) return result;  // an empty file sets nothing
  if (!root.IsMap()) {
    throw Error(where_of(name, root) +
                ": the tolerance file must be a mapping with the keys 'default' and 'datasets'");
  }
  for_each_entry(name, root, "(top level)",
                 [&](const std::string& key, const YAML::Node& key_node, const YAML::Node& value) {
                   if (key == "default") {
                     if (!value.IsMap())
                       fail_at(name, value, key,
                               "expected a mapping of atol, rtol, time_tolerance");
                     read_fields(name, value, key, false, result.default_values, nullptr);
                   } else if (key == "datasets") {
                     if (!value.IsSequence()) {
                       fail_at(name, value, key, "expected a sequence of rules (- pattern: ...)");
                     }
                     for (std::size_t i = 0; i < value.size(); ++i) {
                       const YAML::Node entry = value[i];
                       const std::string context = "datasets[" + std::to_string(i) + "]";
                       if (!entry.IsMap())
                         fail_at(name, entry, context, "expected a mapping with a 'pattern'");
                       ToleranceRule rule;
                       read_fields(name, entry, context, true, rule.values, &rule.pattern);
                       if (rule.pattern.empty())
                         fail_at(name, entry, context, "missing key 'pattern'");
                       rule.origin = where_of(name, entry);
                       result.rules.push_back(std::move(rule));
                     }
                   } else {
                     throw Error(where_of(name, key_node) + ": unknown key '" + key +
                                 "' (expected one of: default, datasets)");
                   }
                 });
  return result;
}

ToleranceFile load_tolerance_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the tolerance file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw Error(path + ": cannot read the tolerance file");
  return parse_tolerance_yaml(text.str(), path);
}

ToleranceSet combine_tolerances(const ToleranceFile* file, const TolerancePatch& option_default,
                                const std::vector<ToleranceRule>& option_rules) {
  ToleranceSet set;
  if (file) set.fallback = file->default_values.applied_to(set.fallback);
  set.fallback = option_default.applied_to(set.fallback);
  set.rules = option_rules;
  if (file) set.rules.insert(set.rules.end(), file->rules.begin(), file->rules.end());
  return set;
}

double parse_tolerance_value(std::string_view text, std::string_view option) {
  const auto value = parse_number(text);
  if (!value || !std::isfinite(*value) || *value < 0.0) {
    throw Error(std::string(option) + ": '" + std::string(text) + "' is not a finite number >= 0");
  }
  return *value;
}

ToleranceRule parse_tolerance_rule(std::string_view text) {
  const std::string where = "--tol '" + std::string(text) + "'";
  const auto equals = text.rfind('=');
  if (equals == std::string_view::npos) {
    throw Error(where + ": expected PATTERN=ATOL,RTOL[,TIME_TOL]");
  }
  ToleranceRule rule;
  rule.pattern = std::string(text.substr(0, equals));
  rule.origin = "--tol";
  validate_pattern(rule.pattern, where);
  std::vector<std::string_view> fields;
  std::string_view rest = text.substr(equals + 1);
  while (true) {
    const auto comma = rest.find(',');
    fields.push_back(rest.substr(0, comma));
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  if (fields.size() < 2 || fields.size() > 3) {
    throw Error(where + ": expected PATTERN=ATOL,RTOL[,TIME_TOL], got " +
                std::to_string(fields.size()) + " value(s) after '='");
  }
  rule.values.absolute = parse_tolerance_value(fields[0], where + " ATOL");
  rule.values.relative = parse_tolerance_value(fields[1], where + " RTOL");
  if (fields.size() == 3) rule.values.time = parse_tolerance_value(fields[2], where + " TIME_TOL");
  return rule;
}

}  // namespace aic::compare
