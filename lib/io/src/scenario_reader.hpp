// The reader of a scenario's YAML tree: walks the schema (scenario_schema.hpp) and reads every
// key's shape, type and per-value check, and reports unknown and duplicate keys. Where each key
// came from (a file position or a --set override) is its Provenance. Library-internal.
#pragma once

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include "aic/io/scenario.hpp"
#include "number_text.hpp"
#include "scenario_schema.hpp"
#include "serial_description.hpp"

namespace aic::io::detail {

using schema::Check;
using schema::Dim;
using schema::Presence;
using schema::Spec;

std::size_t length_of(Dim dim, const ModelDimensions& d);
std::string_view dim_symbol(Dim dim);

// ---- locations and provenance ---------------------------------------------------------------

// Where each part of the tree came from: the file (marks) or a --set override.
struct Provenance {
  std::string source;
  // The folder a relative file named in the scenario (arm.description.urdf) is relative to: the
  // scenario file's; empty: the working folder.
  std::filesystem::path folder;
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

std::string join_path(const std::string& parent, std::string_view key);
std::string describe_node(const YAML::Node& node);
bool is_plain_scalar(const YAML::Node& node);
std::optional<std::string> parse_double(const YAML::Node& node, double& out);
std::optional<std::string> parse_int(const YAML::Node& node, int& out);
std::optional<std::string> parse_bool(const YAML::Node& node, bool& out);
std::optional<std::string> check_value(Check check, double v);
// Why six elements [Ixx, Iyy, Izz, Ixy, Iyz, Ixz] are not a rigid body's inertia (not positive
// semidefinite), or nothing.
std::optional<std::string> not_an_inertia(const std::vector<double>& elements);
// The nearest candidate, if reasonably close (at most a third of the longer name, at least 1).
std::optional<std::string_view> nearest(std::string_view key,
                                        const std::vector<std::string_view>& candidates);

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
    const std::size_t length = list_length(dim);
    if (read_list(key, parsed, list_lengths(dim), spec)) {
      member = std::move(parsed);
    } else if (!present_.count(child_path(key)) && spec.default_text == "zeros" &&
               length != kAnyLength) {
      member.assign(length, 0.0);
    }
  }

  void vector(std::string_view key, std::optional<std::vector<double>>& member, Dim dim,
              const Spec& spec) {
    std::vector<double> parsed;
    if (read_list(key, parsed, list_lengths(dim), spec)) member = std::move(parsed);
  }

  // The derived lists of a description, whose definitions only the writer writes.
  void vector(std::string_view key, std::optional<std::vector<double>>& member, Dim dim,
              const Spec& spec, const std::vector<std::string>&) {
    vector(key, member, dim, spec);
  }

  // A vector of the environment or the path: its length is its type's (2 or 3).
  template <int M>
  void vector(std::string_view key, Eigen::Matrix<double, M, 1>& member, const Spec& spec) {
    std::vector<double> parsed;
    if (read_list(key, parsed, {static_cast<std::size_t>(M)}, spec)) {
      for (int i = 0; i < M; ++i) member[i] = parsed[static_cast<std::size_t>(i)];
    }
  }

  // A list of maps (the rows of a table), each read as a section of its own at KEY[i]; the rows
  // are kept only when every one reads.
  template <class Row>
  void table(std::string_view key, std::vector<Row>& member, const Spec& spec,
             std::string_view /*row_doc*/, const auto& body) {
    const std::string path = child_path(key);
    const std::optional<YAML::Node> node = lookup(key, spec);
    if (!node) return;
    if (!node->IsSequence()) {
      fail(path, mark_of(*node),
           "expected a list of maps, one per row, got " + describe_node(*node));
      return;
    }
    if (node->size() == 0) {
      fail(path, mark_of(*node), "expected at least one row, got an empty list");
      return;
    }
    const std::size_t problems_before = problems_.size();
    std::vector<Row> rows(node->size());
    for (std::size_t i = 0; i < node->size(); ++i) {
      const YAML::Node element = (*node)[i];
      const std::string element_path = path + "[" + std::to_string(i) + "]";
      if (!element.IsMap()) {
        fail(element_path, element.IsNull() ? mark_of(*node) : element.Mark(),
             "expected a map (one row), got " + describe_node(element));
        continue;
      }
      frames_.push_back(Frame{element, element_path, false, {}, true, element.Mark()});
      locations_[element_path] = provenance_.where(element_path, element.Mark());
      body(rows[i]);
      finish_frame();
      frames_.pop_back();
    }
    if (problems_.size() != problems_before) {
      failed_.insert(path);
      return;
    }
    member = std::move(rows);
  }

  template <class Enum, std::size_t N>
  void choice(std::string_view key, Enum& member, const std::array<schema::Choice<Enum>, N>& table,
              const Spec& spec) {
    std::optional<Enum> parsed;
    choice(key, parsed, table, spec);
    if (parsed) {
      member = *parsed;
      if constexpr (std::is_same_v<Enum, ArmModel>) {
        // A serial arm's lengths follow from its description (resolve_lengths): until then a
        // list of any length is taken (its derived lists, read with it, are compared whole).
        if (*parsed != ArmModel::serial)
          dims_ = dimensions(*parsed);
        else
          dims_known_ = false;
      }
    }
  }

  // The list lengths of the arm just read: a serial arm's from its description (the URDF read
  // and the model derived here, once). When the description cannot give them, lists of any
  // length are taken, so that only the description's own problem is reported.
  void resolve_lengths(Arm& arm) {
    if (arm.model != ArmModel::serial) return;
    dims_known_ = false;
    if (!arm.description || !present("arm.description")) return;
    SerialDescription& d = *arm.description;
    if (!present("arm.description.gravity")) d.gravity = {0.0, 0.0, -kStandardGravity};
    if (!present("arm.description.tip")) d.tip.reset();
    const std::optional<std::string> source = chain_source();
    if (!source) return;
    const std::string& path = *source;
    if (failed(path)) return;
    if (path == "arm.description.urdf") {
      std::filesystem::path file(d.urdf);
      if (file.is_relative() && !provenance_.override_of(path)) file = provenance_.folder / file;
      d.urdf = std::filesystem::absolute(file).lexically_normal().string();
    }
    try {
      SerialDerivation derived = derive_serial(d);
      dims_ = derived.dimensions;
      dims_known_ = true;
      serial_ = std::move(derived);
      d.chain = serial_->chain;
      d.kinematic_parameter_definitions = serial_->kinematic_definitions;
      d.dynamic_parameter_definitions = serial_->dynamic_definitions;
    } catch (const std::exception& e) {
      problems_.push_back(location(path) + ": " + path + ": " + e.what());
      failed_.insert(path);
    }
  }
  // A file named at `path` as an absolute path: relative to the scenario file's folder (to the
  // working folder when an override gave it).
  std::string absolute_file(const std::string& path, const std::string& value) const {
    std::filesystem::path file(value);
    if (file.is_relative() && !provenance_.override_of(path)) file = provenance_.folder / file;
    return std::filesystem::absolute(file).lexically_normal().string();
  }

  // What the description derived, when it did.
  const std::optional<SerialDerivation>& serial() const { return serial_; }
  // The arm's task dimension m, when its model (and a serial arm's description) gave it.
  std::optional<std::size_t> task_length() const {
    return dims_known_ ? std::optional<std::size_t>(dims_.task) : std::nullopt;
  }

  // The key of the description's chain, arm.description.urdf or arm.description.dh, when exactly
  // one is given and the keys of the other form are absent; otherwise reports why not.
  std::optional<std::string> chain_source() {
    const bool urdf = present("arm.description.urdf");
    const bool dh = present("arm.description.dh");
    auto refuse = [&](const std::string& path, const std::string& message) {
      problems_.push_back(location(path) + ": " + path + ": " + message);
      failed_.insert(path);
    };
    if (urdf && dh) {
      refuse("arm.description.dh",
             "not allowed together with arm.description.urdf (give exactly one of them: a URDF "
             "file or a DH table)");
      return std::nullopt;
    }
    if (!urdf && !dh) {
      refuse("arm.description",
             "exactly one of urdf (a URDF file) and dh (a DH table) is required, got neither");
      return std::nullopt;
    }
    bool ok = true;
    if (dh) {
      for (const char* key : {"arm.description.tip", "arm.description.split_axes"}) {
        if (!present(key)) continue;
        refuse(key,
               "only allowed with arm.description.urdf (a DH table's tip is "
               "arm.description.dh_tip, its lengths its nonzero a and d)");
        ok = false;
      }
    } else if (present("arm.description.dh_tip")) {
      refuse("arm.description.dh_tip",
             "only allowed with arm.description.dh (a URDF's tip is arm.description.tip)");
      ok = false;
    }
    if (!ok) return std::nullopt;
    return std::string(urdf ? "arm.description.urdf" : "arm.description.dh");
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

  // A list's length, or any when a serial arm's description could not give the arm's lengths.
  static constexpr std::size_t kAnyLength = static_cast<std::size_t>(-1);
  std::size_t list_length(Dim dim) const {
    const bool fixed = dim == Dim::space || dim == Dim::solref || dim == Dim::solimp;
    return dims_known_ || fixed ? length_of(dim, dims_) : kAnyLength;
  }
  // The lengths a list may have; empty: any.
  std::vector<std::size_t> list_lengths(Dim dim) const {
    if (dim == Dim::inertia) return {3, 6};
    const std::size_t length = list_length(dim);
    if (length == kAnyLength) return {};
    return {length};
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
  std::optional<std::string> parse(const YAML::Node& node, std::string& out) {
    if (!node.IsScalar() || node.Scalar().empty())
      return "expected a name, got " + describe_node(node);
    out = node.Scalar();
    return std::nullopt;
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
    if constexpr (!std::is_same_v<T, bool> && !std::is_same_v<T, std::string>) {
      if (auto error = check_value(spec.check, static_cast<double>(out))) {
        fail(path, mark_of(*node), *error);
        return false;
      }
    }
    return true;
  }

  bool read_list(std::string_view key, std::vector<double>& out,
                 const std::vector<std::size_t>& lengths, const Spec& spec) {
    const std::string path = child_path(key);
    const std::optional<YAML::Node> node = lookup(key, spec);
    if (!node) return false;
    std::string expected = "expected a list of ";
    for (std::size_t i = 0; i < lengths.size(); ++i) {
      if (i > 0) expected += "or ";
      expected += std::to_string(lengths[i]) + " ";
    }
    expected += "numbers, got ";
    const std::size_t length = lengths.size() == 1 ? lengths[0] : kAnyLength;
    if (!node->IsSequence()) {
      std::string hint;
      if (is_plain_scalar(*node) && length > 1 && length != kAnyLength) {
        // One value where a vector is expected: show the list that repeats it.
        hint = ": for the same value on every axis write [";
        for (std::size_t i = 0; i < length; ++i) hint += (i ? ", " : "") + node->Scalar();
        hint += "]";
      }
      fail(path, mark_of(*node), expected + describe_node(*node) + hint);
      return false;
    }
    if (!lengths.empty() &&
        std::find(lengths.begin(), lengths.end(), node->size()) == lengths.end()) {
      fail(path, mark_of(*node), expected + std::to_string(node->size()) + " values");
      return false;
    }
    bool ok = true;
    out.assign(node->size(), 0.0);
    for (std::size_t i = 0; i < out.size(); ++i) {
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
    if (ok && spec.check == Check::inertia) {
      // Three principal values: each ≥ 0. Six elements: a positive semidefinite matrix, to
      // rounding (its smallest eigenvalue ≥ -1e-12 times its largest).
      for (std::size_t i = 0; i < out.size() && out.size() == 3; ++i) {
        if (auto bad = check_value(Check::nonnegative, out[i])) {
          fail(path + "[" + std::to_string(i) + "]", (*node)[i].Mark(), *bad);
          ok = false;
        }
      }
      if (out.size() == 6) {
        if (auto bad = not_an_inertia(out)) {
          fail(path, mark_of(*node), *bad);
          ok = false;
        }
      }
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
  bool dims_known_ = true;
  std::optional<SerialDerivation> serial_;
  std::vector<Frame> frames_;
  YAML::Mark last_key_mark_ = YAML::Mark::null_mark();
  std::vector<std::string> problems_;
  std::set<std::string> present_;
  std::set<std::string> failed_;
  std::map<std::string, std::string> locations_;
};

}  // namespace aic::io::detail
