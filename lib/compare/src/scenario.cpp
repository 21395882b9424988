#include <yaml-cpp/yaml.h>

#include <charconv>
#include <map>
#include <optional>
#include <string>
#include <utility>

#include "aic/compare/compare.hpp"
#include "aic/compare/error.hpp"
#include "aic/compare/trace.hpp"

namespace aic::compare {

namespace {

// A flattened scenario value: a scalar, or a sequence of scalars kept as one value.
struct FlatValue {
  bool is_sequence = false;
  std::vector<std::string> items;  // one item for a scalar

  [[nodiscard]] std::string text() const {
    if (!is_sequence) return items.front();
    std::string out = "[";
    for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
    return out + "]";
  }
};

std::optional<double> as_number(const std::string& text) {
  std::string_view view = text;
  if (view.starts_with('+')) view.remove_prefix(1);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(view.data(), view.data() + view.size(), value);
  if (view.empty() || ec != std::errc() || end != view.data() + view.size()) return std::nullopt;
  return value;
}

// "20" and "20.0" are the same setting; everything else is compared as text.
bool same_scalar(const std::string& a, const std::string& b) {
  if (a == b) return true;
  const auto x = as_number(a);
  const auto y = as_number(b);
  return x && y && *x == *y;
}

bool same_value(const FlatValue& a, const FlatValue& b) {
  if (a.is_sequence != b.is_sequence || a.items.size() != b.items.size()) return false;
  for (std::size_t i = 0; i < a.items.size(); ++i) {
    if (!same_scalar(a.items[i], b.items[i])) return false;
  }
  return true;
}

std::string scalar_text(const YAML::Node& node) {
  return node.IsNull() ? std::string("null") : node.Scalar();
}

void flatten(const YAML::Node& node, const std::string& key,
             std::map<std::string, FlatValue>& out) {
  const std::string name = key.empty() ? "(root)" : key;
  if (node.IsMap()) {
    if (node.size() == 0) out[name] = FlatValue{false, {"{}"}};
    for (auto it = node.begin(); it != node.end(); ++it) {
      const std::string child = it->first.IsScalar() ? it->first.Scalar() : "?";
      flatten(it->second, key.empty() ? child : key + "." + child, out);
    }
  } else if (node.IsSequence()) {
    bool scalars = true;
    for (const YAML::Node& item : node) scalars = scalars && (item.IsScalar() || item.IsNull());
    if (scalars) {
      FlatValue value{true, {}};
      for (const YAML::Node& item : node) value.items.push_back(scalar_text(item));
      out[name] = std::move(value);
    } else {
      for (std::size_t i = 0; i < node.size(); ++i) {
        flatten(node[i], name + "[" + std::to_string(i) + "]", out);
      }
    }
  } else {
    out[name] = FlatValue{false, {scalar_text(node)}};
  }
}

std::map<std::string, FlatValue> flattened(const std::string& text, const char* role) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw Error(std::string("the ") + role + " scenario is not valid YAML (line " +
                std::to_string(e.mark.line + 1) + "): " + e.msg);
  }
  std::map<std::string, FlatValue> out;
  if (!root.IsNull()) flatten(root, "", out);
  return out;
}

std::string arm_model(const TraceFile& trace) {
  if (!trace.attributes.scenario) return "(no scenario)";
  try {
    const YAML::Node root = YAML::Load(*trace.attributes.scenario);
    const YAML::Node model = root["arm"] ? root["arm"]["model"] : YAML::Node();
    return model && model.IsScalar() ? model.Scalar() : std::string("planar2r");
  } catch (const YAML::Exception&) {
    return "(unreadable scenario)";
  }
}

std::string arm_text(const TraceFile& trace) {
  std::string text = "arm.model " + arm_model(trace);
  for (const auto& [symbol, path] : {std::pair{"n", "/joint/position"},
                                     {"m", "/task/position"},
                                     {"p", "/estimate/kinematic"},
                                     {"r", "/estimate/dynamic"}}) {
    const TraceDataset* d = trace.find(path);
    text += std::string(", ") + symbol + " = " + (d ? std::to_string(d->columns) : "absent");
  }
  return text;
}

}  // namespace

std::optional<std::string> arm_difference(const TraceFile& reference, const TraceFile& candidate) {
  for (const char* path :
       {"/joint/position", "/task/position", "/estimate/kinematic", "/estimate/dynamic"}) {
    const TraceDataset* r = reference.find(path);
    const TraceDataset* c = candidate.find(path);
    if ((r == nullptr) != (c == nullptr) || (r && c && r->columns != c->columns)) {
      return arm_text(candidate) + " against " + arm_text(reference);
    }
  }
  return std::nullopt;
}

std::vector<ScenarioDifference> scenario_differences(const std::string& reference,
                                                     const std::string& candidate) {
  const auto ref = flattened(reference, "reference");
  const auto cand = flattened(candidate, "candidate");
  std::vector<ScenarioDifference> out;
  auto r = ref.begin();
  auto c = cand.begin();
  while (r != ref.end() || c != cand.end()) {
    if (c == cand.end() || (r != ref.end() && r->first < c->first)) {
      out.push_back({r->first, r->second.text(), std::nullopt});
      ++r;
    } else if (r == ref.end() || c->first < r->first) {
      out.push_back({c->first, std::nullopt, c->second.text()});
      ++c;
    } else {
      if (!same_value(r->second, c->second)) {
        out.push_back({r->first, r->second.text(), c->second.text()});
      }
      ++r;
      ++c;
    }
  }
  return out;
}

}  // namespace aic::compare
