#include "aic/io/scenario.hpp"

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <Eigen/LU>
#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <system_error>
#include <utility>

#include "aic/model/physical.hpp"
#include "aic/model/planar2r.hpp"
#include "aic/model/planar2r_horizontal.hpp"
#include "scenario_schema.hpp"
#include "text.hpp"
#include "validate_rules.hpp"

namespace aic::io {

namespace {

std::string join_lines(const std::vector<std::string>& lines) {
  std::string out;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (i > 0) out += '\n';
    out += lines[i];
  }
  return out;
}

}  // namespace

ConfigError::ConfigError(std::vector<std::string> problems)
    : std::runtime_error(join_lines(problems)), problems_(std::move(problems)) {}

ModelDimensions dimensions(ArmModel model) {
  switch (model) {
    case ArmModel::planar2r:
      return ModelDimensions{2, 2, 2, 5};
    case ArmModel::planar2r_horizontal:
      return ModelDimensions{2, 2, 2, 3};
  }
  throw std::logic_error("dimensions: unknown arm model");
}

namespace {

template <class Enum, std::size_t N>
std::string_view choice_name(const std::array<schema::Choice<Enum>, N>& table, Enum value) {
  for (const auto& c : table) {
    if (c.value == value) return c.name;
  }
  throw std::logic_error("scenario: enum value without a name");
}

}  // namespace

std::string_view to_string(ArmModel value) {
  return choice_name(schema::kArmModels, value);
}
std::string_view to_string(Elbow value) {
  return choice_name(schema::kElbows, value);
}
std::string_view to_string(ContactLaw value) {
  return choice_name(schema::kContactLaws, value);
}
std::string_view to_string(OutputContent value) {
  return choice_name(schema::kOutputContents, value);
}
std::string_view to_string(Potential value) {
  return choice_name(schema::kPotentials, value);
}
std::string_view to_string(AccelerationSource value) {
  return choice_name(schema::kAccelerationSources, value);
}

namespace {

using schema::Check;
using schema::Dim;
using schema::Presence;
using schema::Spec;

std::size_t length_of(Dim dim, const ModelDimensions& d) {
  switch (dim) {
    case Dim::joints:
      return d.joints;
    case Dim::task:
      return d.task;
    case Dim::kinematic:
      return d.kinematic;
    case Dim::dynamic:
      return d.dynamic;
  }
  return 0;
}

std::string_view dim_symbol(Dim dim) {
  switch (dim) {
    case Dim::joints:
      return "n";
    case Dim::task:
      return "m";
    case Dim::kinematic:
      return "r";
    case Dim::dynamic:
      return "p";
  }
  return "?";
}

// ---- locations and provenance ---------------------------------------------------------------

// Where each part of the tree came from: the file (marks) or a --set override.
struct Provenance {
  std::string source;
  // (dotted path written or created by an override, the override's text), in order applied.
  std::vector<std::pair<std::string, std::string>> overridden;

  // The override that wrote `path` or one of its parents, if any (the last one wins).
  const std::string* override_of(const std::string& path) const {
    for (auto it = overridden.rbegin(); it != overridden.rend(); ++it) {
      const std::string& k = it->first;
      if (path == k) return &it->second;
      if (path.size() > k.size() && path.compare(0, k.size(), k) == 0 &&
          (path[k.size()] == '.' || path[k.size()] == '[')) {
        return &it->second;
      }
    }
    return nullptr;
  }

  std::string where(const std::string& path, const YAML::Mark& mark) const {
    if (const std::string* text = override_of(path)) return "--set " + *text;
    if (mark.is_null()) return source;
    return source + ":" + std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
  }
};

std::string join_path(const std::string& parent, std::string_view key) {
  if (parent.empty()) return std::string(key);
  return parent + "." + std::string(key);
}

std::string describe_node(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "nothing (null)";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    case YAML::NodeType::Sequence:
      return "a list of " + std::to_string(node.size()) + " values";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Undefined:
      break;
  }
  return "nothing";
}

bool is_plain_scalar(const YAML::Node& node) {
  return node.IsScalar() && node.Tag() != "!";  // "!" marks a quoted scalar
}

// "got ...", saying when a quoted scalar is a number written as a string and how to write it.
std::string describe_non_number(const YAML::Node& node) {
  if (node.IsScalar() && !is_plain_scalar(node)) {
    const std::string& text = node.Scalar();
    double value = 0.0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (!text.empty() && ec == std::errc() && ptr == end) {
      return "the string \"" + text + "\" (quoted): write the number without quotes, " + text;
    }
  }
  return describe_node(node);
}

// A finite double from a plain YAML scalar. Returns an error text on failure.
std::optional<std::string> parse_double(const YAML::Node& node, double& out) {
  if (!is_plain_scalar(node)) return "expected a number, got " + describe_non_number(node);
  std::string_view text = node.Scalar();
  static const std::set<std::string_view> kNonFinite = {
      ".nan",  ".NaN",  ".NAN",  ".inf", ".Inf", ".INF", "+.inf", "+.Inf", "+.INF",
      "-.inf", "-.Inf", "-.INF", "nan",  "NaN",  "inf",  "-inf",  "+inf",  "infinity"};
  if (kNonFinite.count(text) > 0) {
    return "expected a finite number, got '" + std::string(text) + "'";
  }
  std::string_view digits = text;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  double value = 0.0;
  const char* end = digits.data() + digits.size();
  auto [ptr, ec] = std::from_chars(digits.data(), end, value);
  if (ec == std::errc::result_out_of_range) {
    return "expected a finite number, got '" + std::string(text) + "'";
  }
  if (ec != std::errc() || ptr != end || digits.empty()) {
    return "expected a number, got '" + std::string(text) + "'";
  }
  if (!std::isfinite(value)) return "expected a finite number, got '" + std::string(text) + "'";
  out = value;
  return std::nullopt;
}

std::optional<std::string> parse_int(const YAML::Node& node, int& out) {
  if (!is_plain_scalar(node)) return "expected an integer, got " + describe_non_number(node);
  std::string_view text = node.Scalar();
  std::string_view digits = text;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  long long value = 0;
  const char* end = digits.data() + digits.size();
  auto [ptr, ec] = std::from_chars(digits.data(), end, value);
  if (ec != std::errc() || ptr != end || value < std::numeric_limits<int>::min() ||
      value > std::numeric_limits<int>::max()) {
    return "expected an integer, got '" + std::string(text) + "'";
  }
  out = static_cast<int>(value);
  return std::nullopt;
}

std::optional<std::string> parse_bool(const YAML::Node& node, bool& out) {
  if (is_plain_scalar(node)) {
    const std::string& t = node.Scalar();
    if (t == "true" || t == "True" || t == "TRUE") {
      out = true;
      return std::nullopt;
    }
    if (t == "false" || t == "False" || t == "FALSE") {
      out = false;
      return std::nullopt;
    }
  }
  return "expected true or false, got " + describe_node(node);
}

std::optional<std::string> check_value(Check check, double v) {
  switch (check) {
    case Check::positive:
      if (!(v > 0.0)) return "must be > 0, got " + text::number(v);
      break;
    case Check::nonnegative:
      if (!(v >= 0.0)) return "must be ≥ 0, got " + text::number(v);
      break;
    case Check::nonzero:
      if (v == 0.0) return "must be non-zero, got " + text::number(v);
      break;
    case Check::at_least_one:
      if (!(v >= 1.0)) return "must be ≥ 1, got " + text::number(v);
      break;
    case Check::level_0_9:
      if (!(v >= 0.0 && v <= 9.0)) return "must be from 0 to 9, got " + text::number(v);
      break;
    case Check::none:
    case Check::nonzero_vector:
      break;
  }
  return std::nullopt;
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = above;
    }
  }
  return row[b.size()];
}

// The nearest candidate, if reasonably close (at most a third of the longer name, at least 1).
std::optional<std::string_view> nearest(std::string_view key,
                                        const std::vector<std::string_view>& candidates) {
  std::optional<std::string_view> best;
  std::size_t best_distance = std::numeric_limits<std::size_t>::max();
  for (std::string_view c : candidates) {
    const std::size_t d = edit_distance(key, c);
    const std::size_t limit = std::max<std::size_t>(1, std::max(key.size(), c.size()) / 3);
    if (d <= limit && d < best_distance) {
      best = c;
      best_distance = d;
    }
  }
  return best;
}

// ---- the reader: shape, type, per-value checks and unknown/duplicate keys ---------------------

class ScenarioReader {
 public:
  explicit ScenarioReader(const Provenance& provenance) : provenance_(provenance) {}

  void read(const YAML::Node& root, Scenario& scenario) {
    if (!root.IsMap()) {
      problems_.push_back(provenance_.where("", root.Mark()) +
                          ": expected a map of sections (arm, environment, path, controller, "
                          "simulation, output), got " +
                          describe_node(root));
      return;
    }
    frames_.push_back(Frame{root, "", false, {}, true, root.Mark()});
    locations_[""] = provenance_.where("", root.Mark());
    schema::describe(*this, scenario);
    finish_frame();
    frames_.pop_back();
  }

  // -- the archive interface --

  void section(std::string_view key, Presence presence, std::string_view /*doc*/,
               const auto& body) {
    const std::string path = child_path(key);
    std::optional<YAML::Node> node = find(key);
    if (node && !node->IsMap()) {
      fail(path, mark_of(*node), "expected a map, got " + describe_node(*node));
      node.reset();
    } else if (!node && presence == Presence::required) {
      missing(path);
      failed_.insert(path);
    }
    frames_.push_back(
        Frame{node.value_or(YAML::Node()), path, !node.has_value(), {}, true, last_key_mark_});
    if (node) {
      present_.insert(path);
      locations_[path] = provenance_.where(path, last_key_mark_);
    }
    body();
    finish_frame();
    frames_.pop_back();
  }

  template <class T>
  void value(std::string_view key, T& member, const Spec& spec) {
    T parsed{};
    if (read_scalar(key, parsed, spec)) member = parsed;
  }

  template <class T>
  void value(std::string_view key, std::optional<T>& member, const Spec& spec) {
    T parsed{};
    if (read_scalar(key, parsed, spec)) member = parsed;
  }

  void vector(std::string_view key, std::vector<double>& member, Dim dim, const Spec& spec) {
    std::vector<double> parsed;
    const std::size_t length = length_of(dim, dims_);
    if (read_list(key, parsed, length, spec)) {
      member = std::move(parsed);
    } else if (!present_.count(child_path(key)) && spec.default_text == "zeros") {
      member.assign(length, 0.0);
    }
  }

  void vector(std::string_view key, std::optional<std::vector<double>>& member, Dim dim,
              const Spec& spec) {
    std::vector<double> parsed;
    if (read_list(key, parsed, length_of(dim, dims_), spec)) member = std::move(parsed);
  }

  void vector(std::string_view key, Vector2& member, const Spec& spec) {
    std::vector<double> parsed;
    if (read_list(key, parsed, 2, spec)) std::copy(parsed.begin(), parsed.end(), member.begin());
  }

  template <class Enum, std::size_t N>
  void choice(std::string_view key, Enum& member, const std::array<schema::Choice<Enum>, N>& table,
              const Spec& spec) {
    std::optional<Enum> parsed;
    choice(key, parsed, table, spec);
    if (parsed) {
      member = *parsed;
      if constexpr (std::is_same_v<Enum, ArmModel>) dims_ = dimensions(*parsed);
    }
  }

  template <class Enum, std::size_t N>
  void choice(std::string_view key, std::optional<Enum>& member,
              const std::array<schema::Choice<Enum>, N>& table, const Spec& spec) {
    std::vector<std::string_view> names;
    for (const auto& c : table) names.push_back(c.name);
    const std::optional<std::size_t> index = read_name(key, names, spec);
    if (index) member = table[*index].value;
  }

  template <class... Ts, std::size_t N>
  void variant(std::string_view key, std::variant<Ts...>& member,
               const std::array<schema::Alternative, N>& alternatives, const Spec& spec,
               const auto& body) {
    static_assert(sizeof...(Ts) == N);
    std::vector<std::string_view> names;
    for (const auto& a : alternatives) names.push_back(a.name);
    const std::optional<std::size_t> index = read_name(key, names, spec);
    if (!index) {
      // Without a valid type the other keys of this map cannot be judged.
      frames_.back().check_keys = false;
      return;
    }
    emplace_index(member, *index, std::index_sequence_for<Ts...>{});
    std::visit([&](auto& alternative) { body(alternative); }, member);
  }

  // -- results --

  const std::vector<std::string>& problems() const { return problems_; }
  bool present(const std::string& path) const { return present_.count(path) > 0; }
  bool failed(const std::string& path) const {
    for (const std::string& f : failed_) {
      if (path == f || (path.size() > f.size() && path.compare(0, f.size(), f) == 0 &&
                        (path[f.size()] == '.' || path[f.size()] == '['))) {
        return true;
      }
    }
    return false;
  }
  // Location of a key that was read (its value), or of its nearest present parent.
  std::string location(std::string path) const {
    while (true) {
      auto it = locations_.find(path);
      if (it != locations_.end()) return it->second;
      const std::size_t dot = path.rfind('.');
      if (dot == std::string::npos)
        path.clear();
      else
        path.resize(dot);
      if (path.empty()) {
        auto root = locations_.find("");
        return root != locations_.end() ? root->second : provenance_.source;
      }
    }
  }

 private:
  struct Frame {
    YAML::Node node;
    std::string path;
    bool absent = false;  // section not given: read nothing, report nothing missing
    std::vector<std::string_view> declared;
    bool check_keys = true;
    YAML::Mark key_mark;  // where the section's key is written (for "missing" messages)
  };

  template <class V, std::size_t... I>
  static void emplace_index(V& v, std::size_t index, std::index_sequence<I...>) {
    ((index == I ? (v.template emplace<I>(), 0) : 0), ...);
  }

  std::string child_path(std::string_view key) const { return join_path(frames_.back().path, key); }

  // The first value under `key` in the current map (and declare the key as valid here).
  std::optional<YAML::Node> find(std::string_view key) {
    Frame& frame = frames_.back();
    frame.declared.push_back(key);
    if (frame.absent) return std::nullopt;
    for (auto it = frame.node.begin(); it != frame.node.end(); ++it) {
      if (it->first.IsScalar() && it->first.Scalar() == key) {
        last_key_mark_ = it->first.Mark();
        return it->second;
      }
    }
    return std::nullopt;
  }

  void fail(const std::string& path, const YAML::Mark& mark, const std::string& message) {
    problems_.push_back(provenance_.where(path, mark) + ": " + path + ": " + message);
    failed_.insert(path);
  }

  void missing(const std::string& path) {
    const Frame& parent = frames_.back();
    if (parent.absent) return;
    // A key removed by an override is cited there; otherwise at its parent's key.
    const std::string* removed = provenance_.override_of(path);
    problems_.push_back(
        (removed ? "--set " + *removed : provenance_.where(parent.path, parent.key_mark)) + ": " +
        path + ": missing required key");
  }

  // Finds the key; returns the node when present. Reports it missing when required.
  std::optional<YAML::Node> lookup(std::string_view key, const Spec& spec) {
    const std::string path = child_path(key);
    std::optional<YAML::Node> node = find(key);
    if (!node) {
      if (spec.presence == Presence::required) {
        missing(path);
        failed_.insert(path);
      }
      return std::nullopt;
    }
    present_.insert(path);
    locations_[path] = provenance_.where(path, mark_of(*node));
    return node;
  }

  // An empty value has no position of its own (yaml-cpp gives the next token's): cite its key.
  YAML::Mark mark_of(const YAML::Node& node) const {
    return node.IsNull() ? last_key_mark_ : node.Mark();
  }

  std::optional<std::string> parse(const YAML::Node& node, double& out) {
    return parse_double(node, out);
  }
  std::optional<std::string> parse(const YAML::Node& node, int& out) {
    return parse_int(node, out);
  }
  std::optional<std::string> parse(const YAML::Node& node, bool& out) {
    return parse_bool(node, out);
  }

  template <class T>
  bool read_scalar(std::string_view key, T& out, const Spec& spec) {
    const std::string path = child_path(key);
    const std::optional<YAML::Node> node = lookup(key, spec);
    if (!node) return false;
    if (auto error = parse(*node, out)) {
      fail(path, mark_of(*node), *error);
      return false;
    }
    if constexpr (!std::is_same_v<T, bool>) {
      if (auto error = check_value(spec.check, static_cast<double>(out))) {
        fail(path, mark_of(*node), *error);
        return false;
      }
    }
    return true;
  }

  bool read_list(std::string_view key, std::vector<double>& out, std::size_t length,
                 const Spec& spec) {
    const std::string path = child_path(key);
    const std::optional<YAML::Node> node = lookup(key, spec);
    if (!node) return false;
    const std::string expected = "expected a list of " + std::to_string(length) + " numbers, got ";
    if (!node->IsSequence()) {
      std::string hint;
      if (is_plain_scalar(*node) && length > 1) {
        // One value where a vector is expected: show the list that repeats it.
        hint = ": for the same value on every axis write [";
        for (std::size_t i = 0; i < length; ++i) hint += (i ? ", " : "") + node->Scalar();
        hint += "]";
      }
      fail(path, mark_of(*node), expected + describe_node(*node) + hint);
      return false;
    }
    if (node->size() != length) {
      fail(path, mark_of(*node), expected + std::to_string(node->size()) + " values");
      return false;
    }
    bool ok = true;
    out.assign(length, 0.0);
    for (std::size_t i = 0; i < length; ++i) {
      const YAML::Node element = (*node)[i];
      const std::string element_path = path + "[" + std::to_string(i) + "]";
      if (auto error = parse_double(element, out[i])) {
        fail(element_path, element.Mark(), *error);
        ok = false;
      } else if (auto bad = check_value(spec.check, out[i])) {
        fail(element_path, element.Mark(), *bad);
        ok = false;
      }
    }
    if (ok && spec.check == Check::nonzero_vector &&
        std::all_of(out.begin(), out.end(), [](double v) { return v == 0.0; })) {
      fail(path, mark_of(*node), "must be a non-zero vector, got " + text::list(out));
      ok = false;
    }
    if (!ok) failed_.insert(path);
    return ok;
  }

  std::optional<std::size_t> read_name(std::string_view key,
                                       const std::vector<std::string_view>& names,
                                       const Spec& spec) {
    const std::string path = child_path(key);
    const std::optional<YAML::Node> node = lookup(key, spec);
    if (!node) return std::nullopt;
    std::string options;
    for (std::size_t i = 0; i < names.size(); ++i) {
      options += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ");
      options += names[i];
    }
    if (node->IsScalar()) {
      for (std::size_t i = 0; i < names.size(); ++i) {
        if (node->Scalar() == names[i]) return i;
      }
    }
    std::string message = "expected " + options + ", got " + describe_node(*node);
    if (node->IsScalar()) {
      if (auto near = nearest(node->Scalar(), names)) {
        message += " (did you mean '" + std::string(*near) + "'?)";
      }
    }
    fail(path, mark_of(*node), message);
    return std::nullopt;
  }

  // Unknown and duplicate keys of the current map.
  void finish_frame() {
    const Frame& frame = frames_.back();
    if (frame.absent) return;
    std::map<std::string, YAML::Mark> seen;
    for (auto it = frame.node.begin(); it != frame.node.end(); ++it) {
      const YAML::Node key_node = it->first;  // a copy: `it->` yields a temporary
      if (!key_node.IsScalar()) {
        problems_.push_back(provenance_.where(frame.path, key_node.Mark()) + ": " +
                            (frame.path.empty() ? std::string("(top level)") : frame.path) +
                            ": keys must be names, got " + describe_node(key_node));
        continue;
      }
      const std::string& key = key_node.Scalar();
      const std::string path = join_path(frame.path, key);
      auto [previous, inserted] = seen.emplace(key, key_node.Mark());
      if (!inserted) {
        problems_.push_back(provenance_.where(path, key_node.Mark()) + ": " + path +
                            ": duplicate key (first given at " +
                            provenance_.where(path, previous->second) + ")");
        failed_.insert(path);
        continue;
      }
      if (!frame.check_keys) continue;
      if (std::find(frame.declared.begin(), frame.declared.end(), key) != frame.declared.end()) {
        continue;
      }
      std::string message = ": unknown key";
      if (auto near = nearest(key, frame.declared)) {
        message += " (did you mean '" + std::string(*near) + "'?)";
      }
      problems_.push_back(provenance_.where(path, key_node.Mark()) + ": " + path + message);
    }
  }

  const Provenance& provenance_;
  ModelDimensions dims_ = dimensions(ArmModel::planar2r);
  std::vector<Frame> frames_;
  YAML::Mark last_key_mark_ = YAML::Mark::null_mark();
  std::vector<std::string> problems_;
  std::set<std::string> present_;
  std::set<std::string> failed_;
  std::map<std::string, std::string> locations_;
};

// ---- the physics the loader needs: the derivation of θk, θd and the initial inertia -----------

model::PhysicalParameters physical_parameters(const PhysicalArm& ph) {
  model::PhysicalParameters a;
  for (int i = 0; i < 2; ++i) {
    const auto at = static_cast<std::size_t>(i);
    a.link_lengths[i] = ph.link_lengths.at(at);
    a.link_masses[i] = ph.link_masses.at(at);
    a.centers_of_mass[i] = ph.centers_of_mass.at(at);
    a.link_inertias[i] = ph.link_inertias.at(at);
  }
  if (ph.payload) {
    a.payload_mass = ph.payload->mass;
    a.payload_inertia = ph.payload->inertia;
  }
  a.gravity = ph.gravity.value_or(0.0);  // the horizontal arm has none
  return a;
}

template <class V>
std::vector<double> to_vector(const V& v) {
  return std::vector<double>(v.data(), v.data() + v.size());
}

// θk and θd of the arm model from its physical description (the formulas: model/physical.hpp).
std::pair<std::vector<double>, std::vector<double>> derive_base_parameters(ArmModel arm,
                                                                           const PhysicalArm& ph) {
  const model::PhysicalParameters a = physical_parameters(ph);
  const std::vector<double> theta_k = to_vector(model::kinematic_parameters_of(a));
  switch (arm) {
    case ArmModel::planar2r_horizontal:
      return {theta_k, to_vector(model::Planar2RHorizontal::dynamic_parameters(a))};
    case ArmModel::planar2r:
      break;
  }
  return {theta_k, to_vector(model::Planar2R::dynamic_parameters(a))};
}

// ---- the semantic step: rules that relate several fields --------------------------------------

class SemanticChecks {
 public:
  SemanticChecks(const ScenarioReader& reader, std::vector<std::string>& problems)
      : reader_(reader), problems_(problems) {}

  void run(Scenario& s) {
    friction(s.arm.friction);
    initial_state();
    arm_form(s.arm);
    inertia_matrices(s);
    impedance(s);
    derivative_gain(s.controller);
    acceleration(s.controller);
    simulation(s.simulation);
    sampling(s.controller, s.simulation);
    kinematic_discretization(s.controller);
    sensors(s.sensors);
    potential_scale(s.controller);
    robust_adaptation(s.controller);
    leakage(s.controller, s.simulation);
    if (auto* wall = std::get_if<Wall>(&s.environment)) normalise(wall->normal);
  }

 private:
  bool ok(std::initializer_list<const char*> paths) const {
    return std::none_of(paths.begin(), paths.end(),
                        [&](const char* p) { return reader_.failed(p); });
  }
  void add(const std::string& where_path, const std::string& path, const std::string& message) {
    problems_.push_back(reader_.location(where_path) + ": " + path + ": " + message);
  }
  void parent_missing(const std::string& parent, const std::string& path, const std::string& why) {
    add(parent, path, "missing required key (" + why + ")");
  }

  void friction(const Friction& f) {
    if (!f.enabled || !ok({"arm.friction.enabled"})) return;
    for (const char* key : {"viscous", "coulomb_positive", "coulomb_negative"}) {
      const std::string path = std::string("arm.friction.") + key;
      if (!reader_.present(path)) {
        parent_missing("arm.friction", path, "required when arm.friction.enabled is true");
      }
    }
  }

  void initial_state() {
    const bool task = reader_.present("arm.initial.task_position");
    const bool joint = reader_.present("arm.initial.joint_position");
    const bool elbow = reader_.present("arm.initial.elbow");
    if (!reader_.present("arm.initial")) return;  // reported missing already
    if (!task && !joint) {
      add("arm.initial", "arm.initial",
          "exactly one of task_position and joint_position is required, got neither");
    } else if (task && joint) {
      add("arm.initial.joint_position", "arm.initial.joint_position",
          "not allowed together with arm.initial.task_position (give exactly one of them)");
    } else if (task && !elbow) {
      parent_missing("arm.initial", "arm.initial.elbow", "required with arm.initial.task_position");
    } else if (joint && elbow) {
      add("arm.initial.elbow", "arm.initial.elbow",
          "must be absent when arm.initial.joint_position is given");
    }
  }

  // ---- the arm's two forms and its physical consistency ----

  // Exactly one of the base form and the physical description; the physical one's rules
  // (centres of mass on their links, gravity only for the vertical arm) and its derivation of
  // θk, θd (aic/model/physical.hpp).
  void arm_form(Arm& arm) {
    if (!reader_.present("arm")) return;
    const bool kinematic = reader_.present("arm.kinematic_parameters");
    const bool dynamic = reader_.present("arm.dynamic_parameters");
    const bool physical = reader_.present("arm.physical");
    if (!physical) {
      arm.physical.reset();
      for (auto [given, key] : {std::pair{kinematic, "arm.kinematic_parameters"},
                                std::pair{dynamic, "arm.dynamic_parameters"}}) {
        if (!given) parent_missing("arm", key, "required unless arm.physical is given");
      }
      return;
    }
    for (auto [given, key] : {std::pair{kinematic, "arm.kinematic_parameters"},
                              std::pair{dynamic, "arm.dynamic_parameters"}}) {
      if (given) {
        add(key, key,
            "not allowed together with arm.physical (give the base parameters or the physical "
            "description, not both)");
      }
    }
    PhysicalArm& ph = *arm.physical;
    if (!reader_.present("arm.physical.payload")) ph.payload.reset();
    if (!reader_.present("arm.physical.derived.kinematic_parameters"))
      ph.derived_kinematic_parameters.reset();
    if (!reader_.present("arm.physical.derived.dynamic_parameters"))
      ph.derived_dynamic_parameters.reset();
    const bool model_ok = ok({"arm.model"});
    const bool vertical = arm.model == ArmModel::planar2r;
    if (model_ok && !vertical && reader_.present("arm.physical.gravity")) {
      add("arm.physical.gravity", "arm.physical.gravity",
          "must be absent for arm.model " + std::string(to_string(arm.model)) +
              " (gravity is normal to the plane of motion)");
    } else if (model_ok && vertical && !ph.gravity) {
      ph.gravity = kStandardGravity;
    }
    bool consistent = true;
    if (ok({"arm.physical.link_lengths", "arm.physical.centers_of_mass"}) &&
        reader_.present("arm.physical.link_lengths") &&
        reader_.present("arm.physical.centers_of_mass")) {
      for (std::size_t i = 0; i < ph.link_lengths.size(); ++i) {
        if (!(ph.centers_of_mass[i] <= ph.link_lengths[i])) {
          const std::string idx = "[" + std::to_string(i) + "]";
          add("arm.physical.centers_of_mass", "arm.physical.centers_of_mass" + idx,
              "must be ≤ arm.physical.link_lengths" + idx + " = " +
                  text::number(ph.link_lengths[i]) +
                  " (the centre of mass lies on its link), got " +
                  text::number(ph.centers_of_mass[i]));
          consistent = false;
        }
      }
    }
    const bool complete = reader_.present("arm.physical.link_lengths") &&
                          reader_.present("arm.physical.link_masses") &&
                          reader_.present("arm.physical.centers_of_mass") &&
                          reader_.present("arm.physical.link_inertias");
    const bool read =
        ok({"arm.physical.link_lengths", "arm.physical.link_masses", "arm.physical.centers_of_mass",
            "arm.physical.link_inertias", "arm.physical.gravity"}) &&
        (!reader_.present("arm.physical.payload") ||
         ok({"arm.physical.payload.mass", "arm.physical.payload.inertia"}));
    if (!consistent || !complete || !read || !model_ok || kinematic || dynamic) {
      return;
    }
    auto [theta_k, theta_d] = derive_base_parameters(arm.model, ph);
    auto compare = [&](const std::optional<std::vector<double>>& given,
                       const std::vector<double>& derived, const char* key) {
      if (given && *given != derived) {
        add(key, key,
            "must equal what the physical values give, " + text::list(derived) + ", got " +
                text::list(*given) +
                " (it is written for the record; remove it to derive it again)");
      }
    };
    compare(ph.derived_kinematic_parameters, theta_k, "arm.physical.derived.kinematic_parameters");
    compare(ph.derived_dynamic_parameters, theta_d, "arm.physical.derived.dynamic_parameters");
    ph.derived_kinematic_parameters = theta_k;
    ph.derived_dynamic_parameters = theta_d;
    arm.kinematic_parameters = std::move(theta_k);
    arm.dynamic_parameters = std::move(theta_d);
    arm_parameters_derived_ = true;
  }

  // M(q; θd) and M̂0 = M(q; θ̂d(0)) positive definite for every q (validate.cpp). A physical
  // arm's θd is judged once derived; given with base parameters too, it is reported above.
  void inertia_matrices(const Scenario& s) {
    if (arm_parameters_derived_ || !s.arm.physical) report(rules::plant_inertia(s.arm));
    report(rules::initial_inertia(s.controller, s.arm.model));
  }

  bool arm_parameters_derived_ = false;

  void impedance(const Scenario& s) {
    if (!reader_.present("controller.impedance")) return;
    const bool damping = reader_.present("controller.impedance.damping");
    const bool stiffness = reader_.present("controller.impedance.stiffness");
    const bool free = std::holds_alternative<FreeSpace>(s.environment);
    if (!free && reader_.present("environment.type") && ok({"environment.type"})) {
      const std::string type = std::holds_alternative<Ring>(s.environment) ? "ring" : "wall";
      for (auto [given, key] : {std::pair{damping, "damping"}, std::pair{stiffness, "stiffness"}}) {
        if (!given) {
          parent_missing("controller.impedance", std::string("controller.impedance.") + key,
                         "required when environment.type is " + type);
        }
      }
    } else if (damping != stiffness) {
      const char* absent = damping ? "stiffness" : "damping";
      const char* given = damping ? "damping" : "stiffness";
      parent_missing("controller.impedance", std::string("controller.impedance.") + absent,
                     std::string("required together with controller.impedance.") + given);
    }
    report(rules::condition_12(s.controller));
  }

  void derivative_gain(const Controller& c) { report(rules::condition_20(c)); }

  void acceleration(const Controller& c) {
    if (!reader_.present("controller.acceleration_source") ||
        !ok({"controller.acceleration_source"})) {
      return;
    }
    const std::string path = "controller.acceleration_filter_time_constant";
    const bool given = reader_.present(path);
    if (c.acceleration_source == AccelerationSource::filtered && !given) {
      parent_missing("controller", path,
                     "required when controller.acceleration_source is filtered");
    } else if (c.acceleration_source == AccelerationSource::exact && given) {
      add(path, path, "must be absent when controller.acceleration_source is exact");
    }
  }

  void simulation(const Simulation& s) { report(rules::steps(s)); }

  // Sensors sample at T_s; a noise on a differenced velocity has no meaning.
  void sensors(const Sensors& sn) {
    if (reader_.present("sensors") && !reader_.present("controller.sample_period")) {
      add("sensors", "sensors",
          "only allowed with controller.sample_period (sensors sample at T_s)");
    }
    report(rules::sensors(sn));
  }

  // The digital controller's keys: the delay only with T_s; the rules of T_s and the delay are
  // validate.cpp's.
  void sampling(const Controller& c, const Simulation& s) {
    const std::string period = "controller.sample_period";
    const std::string delay = "controller.sample_delay";
    if (!reader_.present(period)) {
      if (reader_.present(delay)) add(delay, delay, "only allowed with " + period);
      return;
    }
    report(rules::sampling(c, s));
  }

  // The discretization of eq. (5) belongs to a sampled controller; forward Euler of the filter
  // x̄' = λ (x − x̄) decays only for 0 < λ T_s < 2 (its multiplier is 1 − λ T_s).
  void kinematic_discretization(const Controller& c) {
    const std::string path = "controller.kinematic_discretization";
    const std::string period = "controller.sample_period";
    if (!reader_.present(path) || !ok({path.c_str()})) return;
    if (!reader_.present(period)) {
      add(path, path, "only allowed with " + period);
      return;
    }
    if (!c.kinematic_discretization ||
        *c.kinematic_discretization != KinematicDiscretization::euler || !c.sample_period ||
        !ok({period.c_str(), "controller.kinematic_filter_cutoff"})) {
      return;
    }
    const double product = c.kinematic_filter_cutoff * *c.sample_period;
    if (!(product < 2.0)) {
      add(path, path,
          "euler needs λ T_s < 2 (forward Euler of the filters of eq. (5) decays only then), got "
          "controller.kinematic_filter_cutoff × controller.sample_period = " +
              text::number(c.kinematic_filter_cutoff) + " × " + text::number(*c.sample_period) +
              " = " + text::number(product) + "; take zoh or consistent, or sample_period < " +
              text::number(2.0 / c.kinematic_filter_cutoff));
    }
  }

  // The scale of the Tanh(P)D potential means nothing for PD.
  void potential_scale(const Controller& c) {
    const std::string path = "controller.tanh_scale";
    if (!reader_.present(path) || !reader_.present("controller.potential") ||
        !ok({"controller.potential"}) || c.potential == Potential::tanh_pd) {
      return;
    }
    add(path, path, "only allowed with controller.potential tanh_pd");
  }

  // Bounds of the projection: both or neither of a pair here; lower ≤ upper and the initial
  // estimate within them in validate.cpp.
  void robust_adaptation(const Controller& c) {
    for (const std::string which : {"dynamic", "kinematic"}) {
      const std::string section = "controller.robust_adaptation";
      const std::string lower_path = section + "." + which + "_lower_bound";
      const std::string upper_path = section + "." + which + "_upper_bound";
      const bool has_lower = reader_.present(lower_path);
      const bool has_upper = reader_.present(upper_path);
      if (has_lower != has_upper) {
        parent_missing(section, has_lower ? upper_path : lower_path,
                       "required together with " + (has_lower ? lower_path : upper_path));
      }
    }
    report(rules::projection(c));
  }

  // The σ-modification's stability limit (validate.cpp).
  void leakage(const Controller& c, const Simulation& s) { report(rules::leakage(c, s)); }

  // The problems of a rule of validate.cpp, at their keys, except those computed from a key
  // that failed to read (already reported, and its value is no value).
  void report(const std::vector<Problem>& found) {
    for (const Problem& p : found) {
      if (std::any_of(p.inputs.begin(), p.inputs.end(),
                      [&](const std::string& key) { return reader_.failed(key); })) {
        continue;
      }
      add(p.key, p.key, p.message);
    }
  }

  // Unit length; a vector already of unit length (to rounding) is kept as it is, so that the
  // written scenario reads back identically.
  static void normalise(Vector2& v) {
    const double squared = v[0] * v[0] + v[1] * v[1];
    if (squared == 0.0 || std::abs(squared - 1.0) <= 4.0 * std::numeric_limits<double>::epsilon()) {
      return;
    }
    const double norm = std::sqrt(squared);
    v[0] /= norm;
    v[1] /= norm;
  }

  const ScenarioReader& reader_;
  std::vector<std::string>& problems_;
};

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

Scenario parse_tree(YAML::Node root, Provenance& provenance,
                    const std::vector<std::string>& overrides) {
  std::vector<std::string> problems;
  for (const std::string& text : overrides) apply_override(root, text, provenance, problems);
  if (!problems.empty()) throw ConfigError(problems);
  Scenario scenario;
  ScenarioReader reader(provenance);
  reader.read(root, scenario);
  problems = reader.problems();
  if (root.IsMap()) SemanticChecks(reader, problems).run(scenario);
  if (!problems.empty()) throw ConfigError(problems);
  return scenario;
}

// Counts the documents of a YAML stream. YAML::LoadAll of yaml-cpp 0.7 (Debian 12's) never ends
// on a document that starts with a stray ',': its parser leaves the token where it is and reports
// the same empty document again, forever, one more node each time (jbeder/yaml-cpp#1040). A
// document that starts where the previous one started is that case, and an error here.
class DocumentCounter : public YAML::EventHandler {
 public:
  explicit DocumentCounter(const std::string& text) : text_(text) {}
  std::size_t count() const { return count_; }
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (count_ > 0 && mark.pos == start_.pos) {
      const std::size_t at = static_cast<std::size_t>(mark.pos);
      throw YAML::ParserException(
          mark, at < text_.size() ? "unexpected '" + text_.substr(at, 1) + "'" : "no progress");
    }
    start_ = mark;
    ++count_;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}

 private:
  const std::string& text_;
  std::size_t count_ = 0;
  YAML::Mark start_;
};

YAML::Node load_yaml(std::string_view text, const std::string& source) {
  try {
    const std::string copy(text);
    std::istringstream stream(copy);
    YAML::Parser parser(stream);
    DocumentCounter documents(copy);
    while (parser.HandleNextDocument(documents)) {
    }
    if (documents.count() == 0) return YAML::Node();
    if (documents.count() > 1) {
      throw ConfigError(
          {source + ": expected one YAML document, got " + std::to_string(documents.count())});
    }
    return YAML::Load(copy);
  } catch (const YAML::Exception& e) {
    std::string where = source;
    if (!e.mark.is_null()) {
      where += ":" + std::to_string(e.mark.line + 1) + ":" + std::to_string(e.mark.column + 1);
    }
    throw ConfigError({where + ": YAML syntax error: " + e.msg});
  }
}

}  // namespace

Scenario parse_scenario(std::string_view yaml_text, std::string_view source_name,
                        const std::vector<std::string>& overrides) {
  Provenance provenance{std::string(source_name), {}};
  return parse_tree(load_yaml(yaml_text, provenance.source), provenance, overrides);
}

Scenario load_scenario(const std::filesystem::path& file,
                       const std::vector<std::string>& overrides) {
  const std::string name = file.string();
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) {
    throw ConfigError({"cannot open scenario file '" + name + "': is a directory"});
  }
  std::FILE* handle = std::fopen(name.c_str(), "rb");
  if (handle == nullptr) {
    throw ConfigError({"cannot open scenario file '" + name + "': " + std::strerror(errno)});
  }
  std::string text;
  char buffer[8192];
  std::size_t got = 0;
  while ((got = std::fread(buffer, 1, sizeof buffer, handle)) > 0) text.append(buffer, got);
  const bool read_error = std::ferror(handle) != 0;
  std::fclose(handle);
  if (read_error) throw ConfigError({"cannot read scenario file '" + name + "'"});
  return parse_scenario(text, name, overrides);
}

// ---- the writer --------------------------------------------------------------------------------

namespace {

class ScenarioWriter {
 public:
  static constexpr bool kWrites = true;  // see schema::kWrites
  std::string text() const { return out_.str(); }

  void section(std::string_view key, Presence, std::string_view doc, const auto& body) {
    // A section whose keys are all absent (an optional section left out) is not written.
    const std::string before = out_.str();
    const bool was_first = first_;
    const int lines_before = lines_;
    if (indent_ == 0 && !first_) out_ << '\n';
    first_ = false;
    line(std::string(key) + ":", std::string(doc));
    indent_ += 2;
    body();
    indent_ -= 2;
    if (lines_ == lines_before + 1) {
      out_.str(before);
      out_.seekp(0, std::ios_base::end);
      first_ = was_first;
      lines_ = lines_before;
    }
  }

  void value(std::string_view key, double v, const Spec& spec) {
    line(std::string(key) + ": " + text::yaml_number(v), comment(spec));
  }
  void value(std::string_view key, int v, const Spec& spec) {
    line(std::string(key) + ": " + std::to_string(v), comment(spec));
  }
  void value(std::string_view key, bool v, const Spec& spec) {
    line(std::string(key) + ": " + (v ? "true" : "false"), comment(spec));
  }
  template <class T>
  void value(std::string_view key, const std::optional<T>& v, const Spec& spec) {
    if (v) value(key, *v, spec);
  }

  void vector(std::string_view key, const std::vector<double>& v, Dim, const Spec& spec) {
    line(std::string(key) + ": " + text::list(v, true), comment(spec));
  }
  void vector(std::string_view key, const std::optional<std::vector<double>>& v, Dim dim,
              const Spec& spec) {
    if (v) vector(key, *v, dim, spec);
  }
  void vector(std::string_view key, const Vector2& v, const Spec& spec) {
    line(std::string(key) + ": " + text::list(std::vector<double>(v.begin(), v.end()), true),
         comment(spec));
  }

  template <class Enum, std::size_t N>
  void choice(std::string_view key, Enum v, const std::array<schema::Choice<Enum>, N>& table,
              const Spec& spec) {
    for (const auto& c : table) {
      if (c.value == v)
        line(std::string(key) + ": " + std::string(c.name), choice_comment(spec, c.doc));
    }
  }
  template <class Enum, std::size_t N>
  void choice(std::string_view key, const std::optional<Enum>& v,
              const std::array<schema::Choice<Enum>, N>& table, const Spec& spec) {
    if (v) choice(key, *v, table, spec);
  }

  template <class V, std::size_t N>
  void variant(std::string_view key, V& v, const std::array<schema::Alternative, N>& alternatives,
               const Spec&, const auto& body) {
    const auto& alternative = alternatives[v.index()];
    line(std::string(key) + ": " + std::string(alternative.name), std::string(alternative.doc));
    std::visit([&](auto& a) { body(a); }, v);
  }

 private:
  static std::string comment(const Spec& spec) {
    std::string c(spec.symbol);
    if (!spec.unit.empty()) c += (c.empty() ? "(" : " (") + std::string(spec.unit) + ")";
    return c;
  }
  static std::string choice_comment(const Spec& spec, std::string_view doc) {
    std::string c = comment(spec);
    return c.empty() ? std::string(doc) : c + ": " + std::string(doc);
  }
  void line(const std::string& content, const std::string& note) {
    std::string l = std::string(static_cast<std::size_t>(indent_), ' ') + content;
    if (!note.empty()) {
      constexpr std::size_t kCommentColumn = 40;
      l.append(l.size() < kCommentColumn ? kCommentColumn - l.size() : 2, ' ');
      l += "# " + note;
    }
    out_ << l << '\n';
    ++lines_;
  }

  std::ostringstream out_;
  int indent_ = 0;
  int lines_ = 0;
  bool first_ = true;
};

}  // namespace

std::string to_yaml(const Scenario& scenario) {
  // The writer only reads, but describe() takes non-const references: it walks a copy.
  Scenario copy = scenario;
  ScenarioWriter writer;
  schema::describe(writer, copy);
  return "# Fully resolved aic scenario (every key explicit).\n" + writer.text();
}

// ---- the reference -----------------------------------------------------------------------------

namespace {

// Concatenation without temporaries (GCC 12 warns falsely about `"literal" + std::string`).
std::string cat(std::initializer_list<std::string_view> parts) {
  std::string out;
  for (std::string_view p : parts) out.append(p);
  return out;
}

class ScenarioDocumenter {
 public:
  // One heading and table per section (and per alternative of a variant), in declaration order.
  std::string text() const {
    std::ostringstream out;
    for (const Table& t : tables_) {
      out << "\n### `" << t.path << "`" << t.when << "\n\n";
      if (!t.doc.empty()) out << t.doc << "\n\n";
      out << "| key | type | presence | unit | symbol | check | meaning |\n"
          << "|---|---|---|---|---|---|---|\n";
      for (const std::string& r : t.rows) out << r;
      if (t.rows.empty()) out << "| (no other keys) | | | | | | |\n";
    }
    return out.str();
  }

  void section(std::string_view key, Presence presence, std::string_view doc, const auto& body) {
    path_.push_back(std::string(key));
    const std::string kind =
        presence == Presence::required ? "Required section" : "Optional section";
    open_table(cat({kind, ": ", doc, "."}));
    body();
    path_.pop_back();
    current_ = find_table(dotted(), "");
  }

  template <class T>
  void value(std::string_view key, T&, const Spec& spec) {
    row(key,
        std::is_same_v<T, bool>  ? "bool"
        : std::is_same_v<T, int> ? "integer"
                                 : "number",
        spec);
  }
  template <class T>
  void value(std::string_view key, std::optional<T>&, const Spec& spec) {
    T unused{};
    value(key, unused, spec);
  }
  template <class V>
  void vector(std::string_view key, V&, Dim dim, const Spec& spec) {
    row(key, cat({"list of ", dim_symbol(dim), " numbers"}), spec);
  }
  void vector(std::string_view key, Vector2&, const Spec& spec) {
    row(key, "list of 2 numbers", spec);
  }
  template <class E, std::size_t N>
  void choice(std::string_view key, E&, const std::array<schema::Choice<E>, N>& table,
              const Spec& spec) {
    row(key, names(table), spec, docs(table));
  }
  template <class E, std::size_t N>
  void choice(std::string_view key, std::optional<E>&,
              const std::array<schema::Choice<E>, N>& table, const Spec& spec) {
    row(key, names(table), spec, docs(table));
  }
  template <class... Ts, std::size_t N>
  void variant(std::string_view key, std::variant<Ts...>&,
               const std::array<schema::Alternative, N>& alternatives, const Spec& spec,
               const auto& body) {
    std::string list;
    std::string doc;
    for (const auto& a : alternatives) {
      list += cat({list.empty() ? "" : " \\| ", "`", a.name, "`"});
      doc += cat({doc.empty() ? "" : "; ", "`", a.name, "`: ", a.doc});
    }
    row(key, list, spec, doc + "; the other keys of this section depend on it");
    const std::size_t parent = current_;
    std::size_t i = 0;
    (alternative<Ts>(key, alternatives[i++], body), ...);
    current_ = parent;
  }

 private:
  struct Table {
    std::string path;
    std::string when;
    std::string doc;
    std::vector<std::string> rows;
  };

  template <class T>
  void alternative(std::string_view key, const schema::Alternative& a, const auto& body) {
    T instance{};
    tables_.push_back(
        Table{dotted(), cat({" when `", key, ": ", a.name, "`"}), cat({a.doc, "."}), {}});
    current_ = tables_.size() - 1;
    body(instance);
  }

  std::size_t find_table(const std::string& path, const std::string& when) const {
    for (std::size_t i = 0; i < tables_.size(); ++i) {
      if (tables_[i].path == path && tables_[i].when == when) return i;
    }
    return tables_.size();
  }

  void open_table(const std::string& doc) {
    tables_.push_back(Table{dotted(), "", doc, {}});
    current_ = tables_.size() - 1;
  }

  template <class E, std::size_t N>
  static std::string names(const std::array<schema::Choice<E>, N>& table) {
    std::string s;
    for (const auto& c : table) s += cat({s.empty() ? "" : " \\| ", "`", c.name, "`"});
    return s;
  }
  template <class E, std::size_t N>
  static std::string docs(const std::array<schema::Choice<E>, N>& table) {
    std::string s;
    for (const auto& c : table) {
      s += cat({s.empty() ? "" : "; ", "`", c.name, "`: ", c.doc});
    }
    return s;
  }

  std::string dotted() const {
    std::string p;
    for (const auto& s : path_) p += cat({p.empty() ? "" : ".", s});
    return p;
  }

  void row(std::string_view key, const std::string& type, const Spec& spec,
           const std::string& extra = {}) {
    std::string presence;
    switch (spec.presence) {
      case Presence::required:
        presence = "required";
        break;
      case Presence::optional:
        presence = cat({"optional, default ", spec.default_text});
        break;
      case Presence::conditional:
        presence =
            cat({"conditional", spec.default_text.empty() ? "" : ", default ", spec.default_text});
        break;
    }
    std::string check;
    switch (spec.check) {
      case Check::none:
        break;
      case Check::positive:
        check = "> 0";
        break;
      case Check::nonnegative:
        check = "≥ 0";
        break;
      case Check::nonzero:
        check = "≠ 0";
        break;
      case Check::nonzero_vector:
        check = "not all zero";
        break;
      case Check::at_least_one:
        check = "≥ 1";
        break;
      case Check::level_0_9:
        check = "0 to 9";
        break;
    }
    if (!spec.rule.empty()) check += cat({check.empty() ? "" : "; ", spec.rule});
    std::string meaning(spec.doc);
    if (!extra.empty()) meaning += cat({" (", extra, ")"});
    tables_.at(current_).rows.push_back(
        cat({"| `", join_path(dotted(), key), "` | ", type, " | ", presence, " | ", spec.unit,
             " | ", spec.symbol, " | ", check, " | ", meaning, " |\n"}));
  }

  std::vector<Table> tables_;
  std::size_t current_ = 0;
  std::vector<std::string> path_;
};

}  // namespace

std::string scenario_reference_markdown() {
  Scenario scratch;
  ScenarioDocumenter documenter;
  schema::describe(documenter, scratch);
  std::string models;
  for (const auto& c : schema::kArmModels) {
    const ModelDimensions d = dimensions(c.value);
    if (!models.empty()) models += "; ";
    models += std::string(c.name) + ": n = " + std::to_string(d.joints) +
              ", m = " + std::to_string(d.task) + ", r = " + std::to_string(d.kinematic) +
              ", p = " + std::to_string(d.dynamic);
  }
  return "List lengths: n joints, m task coordinates, r kinematic and p dynamic parameters of "
         "the arm model (" +
         models +
         "). Lists of gains are the diagonals of diagonal matrices. Every number must be "
         "finite.\n" +
         documenter.text();
}

}  // namespace aic::io
