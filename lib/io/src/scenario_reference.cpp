// The reference of every key, walked from the schema once: as Markdown (docs/scenario.md,
// aic-sim --print-schema) and as JSON (aic-sim --print-schema --format json), the same rows.

#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "aic/io/scenario.hpp"
#include "aic/io/text.hpp"
#include "number_text.hpp"
#include "scenario_reader.hpp"
#include "scenario_schema.hpp"

namespace aic::io {

namespace {

using detail::Check;
using detail::Dim;
using detail::dim_symbol;
using detail::join_path;
using detail::Presence;
using detail::Spec;

// Concatenation without temporaries (GCC 12 warns falsely about `"literal" + std::string`).
std::string cat(std::initializer_list<std::string_view> parts) {
  std::string out;
  for (std::string_view p : parts) out.append(p);
  return out;
}

class ScenarioDocumenter {
 public:
  // One key as the JSON reference gives it (the same values as its Markdown row).
  struct Key {
    std::string key;
    std::string type;
    std::string symbol;
    std::string unit;
    std::string presence;
    std::optional<std::string> default_text;
    std::string doc;
    std::vector<std::string_view> choices;  // only for a choice of names
  };

  // Every key once, in schema order; a key of several alternatives of a variant (e.g.
  // environment.stiffness of ring and wall) as its first one declares it.
  std::vector<Key> keys() const {
    std::vector<Key> unique;
    for (const Key& k : keys_) {
      bool seen = false;
      for (const Key& u : unique) seen = seen || u.key == k.key;
      if (!seen) unique.push_back(k);
    }
    return unique;
  }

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
        std::is_same_v<T, bool>          ? "bool"
        : std::is_same_v<T, int>         ? "integer"
        : std::is_same_v<T, std::string> ? "text"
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
  template <class V>
  void vector(std::string_view key, V& v, Dim dim, const Spec& spec,
              const std::vector<std::string>&) {
    vector(key, v, dim, spec);
  }
  void resolve_lengths(Arm&) {}
  // A list of maps: its row here, its rows' keys in a table of their own, KEY[k].
  template <class Row>
  void table(std::string_view key, std::vector<Row>&, const Spec& spec, std::string_view row_doc,
             const auto& body) {
    row(key, "list of maps, one per row", spec);
    path_.push_back(cat({key, "[k]"}));
    open_table(cat({row_doc, "."}));
    Row instance{};
    body(instance);
    path_.pop_back();
    current_ = find_table(dotted(), "");
  }
  template <int M>
  void vector(std::string_view key, Eigen::Matrix<double, M, 1>&, const Spec& spec) {
    row(key, M == 2 ? "list of 2 numbers" : "list of 3 numbers", spec);
  }
  template <class E, std::size_t N>
  void choice(std::string_view key, E&, const std::array<schema::Choice<E>, N>& table,
              const Spec& spec) {
    row(key, names(table), spec, docs(table), choice_names(table));
  }
  template <class E, std::size_t N>
  void choice(std::string_view key, std::optional<E>&,
              const std::array<schema::Choice<E>, N>& table, const Spec& spec) {
    row(key, names(table), spec, docs(table), choice_names(table));
  }
  template <class... Ts, std::size_t N>
  void variant(std::string_view key, std::variant<Ts...>&,
               const std::array<schema::Alternative, N>& alternatives, const Spec& spec,
               const auto& body) {
    std::string list;
    std::string doc;
    std::vector<std::string_view> choices;
    for (const auto& a : alternatives) {
      list += cat({list.empty() ? "" : " \\| ", "`", a.name, "`"});
      doc += cat({doc.empty() ? "" : "; ", "`", a.name, "`: ", a.doc});
      choices.push_back(a.name);
    }
    row(key, list, spec, doc + "; the other keys of this section depend on it", choices);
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
  static std::vector<std::string_view> choice_names(const std::array<schema::Choice<E>, N>& table) {
    std::vector<std::string_view> out;
    for (const auto& c : table) out.push_back(c.name);
    return out;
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
           const std::string& extra = {}, const std::vector<std::string_view>& choices = {}) {
    std::string presence;
    std::string presence_name;
    switch (spec.presence) {
      case Presence::required:
        presence = "required";
        presence_name = "required";
        break;
      case Presence::optional:
        presence = cat({"optional, default ", spec.default_text});
        presence_name = "optional";
        break;
      case Presence::conditional:
        presence =
            cat({"conditional", spec.default_text.empty() ? "" : ", default ", spec.default_text});
        presence_name = "conditional";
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
      case Check::fraction:
        check = "0 to 1";
        break;
      case Check::inertia:
        check = "3 values: each ≥ 0; 6 values: positive semidefinite";
        break;
    }
    if (!spec.rule.empty()) check += cat({check.empty() ? "" : "; ", spec.rule});
    std::string meaning(spec.doc);
    if (!extra.empty()) meaning += cat({" (", extra, ")"});
    const std::string dotted_key = join_path(dotted(), key);
    tables_.at(current_).rows.push_back(
        cat({"| `", dotted_key, "` | ", type, " | ", presence, " | ", spec.unit, " | ", spec.symbol,
             " | ", check, " | ", meaning, " |\n"}));
    std::optional<std::string> default_text;
    if (!spec.default_text.empty()) default_text = std::string(spec.default_text);
    keys_.push_back(Key{dotted_key, choices.empty() ? type : std::string("choice"),
                        std::string(spec.symbol), std::string(spec.unit), presence_name,
                        default_text, meaning, choices});
  }

  std::vector<Table> tables_;
  std::vector<Key> keys_;
  std::size_t current_ = 0;
  std::vector<std::string> path_;
};

ScenarioDocumenter walk() {
  Scenario scratch;
  ScenarioDocumenter documenter;
  schema::describe(documenter, scratch);
  return documenter;
}

}  // namespace

std::string scenario_reference_markdown() {
  const ScenarioDocumenter documenter = walk();
  std::string models;
  for (const auto& c : schema::kArmModels) {
    if (!models.empty()) models += "; ";
    if (c.value == ArmModel::serial) {
      models += std::string(c.name) +
                ": n = m = 2, r and p those of the chain (aic-sim --print-config writes them)";
      continue;
    }
    const ModelDimensions d = dimensions(c.value);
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

std::string scenario_reference_json() {
  std::string out = "{\n  \"schema_version\": 1,\n  \"keys\": {";
  const std::vector<ScenarioDocumenter::Key> keys = walk().keys();
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const ScenarioDocumenter::Key& k = keys[i];
    out += i == 0 ? "\n    " : ",\n    ";
    out += json_string(k.key) + ": {\"type\": " + json_string(k.type) +
           ", \"symbol\": " + json_string(k.symbol) + ", \"unit\": " + json_string(k.unit) +
           ", \"presence\": " + json_string(k.presence) +
           ", \"default\": " + (k.default_text ? json_string(*k.default_text) : "null") +
           ", \"doc\": " + json_string(k.doc);
    if (!k.choices.empty()) {
      out += ", \"choices\": [";
      for (std::size_t c = 0; c < k.choices.size(); ++c) {
        if (c > 0) out += ", ";
        out += json_string(k.choices[c]);
      }
      out += "]";
    }
    out += "}";
  }
  return out + "\n  }\n}\n";
}

}  // namespace aic::io
