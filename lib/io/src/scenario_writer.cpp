// The YAML writer: the fully resolved scenario, every key explicit, walked from the schema.

#include <sstream>
#include <string>

#include "aic/io/scenario.hpp"
#include "aic/io/text.hpp"
#include "number_text.hpp"
#include "scenario_reader.hpp"
#include "scenario_schema.hpp"

namespace aic::io {

namespace {

using detail::Dim;
using detail::Presence;
using detail::Spec;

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
  void value(std::string_view key, const std::string& v, const Spec& spec) {
    line(std::string(key) + ": " + json_string(v), comment(spec));  // a YAML quoted scalar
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
  // A derived list with the definition of each value, written as comments above it.
  void vector(std::string_view key, const std::optional<std::vector<double>>& v, Dim dim,
              const Spec& spec, const std::vector<std::string>& definitions) {
    if (!v) return;
    for (const std::string& d : definitions) line("# " + d, "");
    vector(key, *v, dim, spec);
  }
  template <int M>
  void vector(std::string_view key, const Eigen::Matrix<double, M, 1>& v, const Spec& spec) {
    line(std::string(key) + ": " + text::list(std::vector<double>(v.data(), v.data() + M), true),
         comment(spec));
  }

  void resolve_lengths(const Arm&) {}

  // A list of maps: each row's keys under a "- ", written when there are rows.
  template <class Row>
  void table(std::string_view key, std::vector<Row>& rows, const Spec& spec, std::string_view,
             const auto& body) {
    if (rows.empty()) return;
    line(std::string(key) + ":", std::string(spec.doc));
    indent_ += 4;
    for (Row& row : rows) {
      dash_ = true;
      body(row);
    }
    indent_ -= 4;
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
    std::string l = std::string(static_cast<std::size_t>(indent_), ' ');
    if (dash_) l.replace(l.size() - 2, 2, "- ");  // the first key of a table's row
    dash_ = false;
    l += content;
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
  bool dash_ = false;
};

}  // namespace

std::string to_yaml(const Scenario& scenario) {
  // The writer only reads, but describe() takes non-const references: it walks a copy.
  Scenario copy = scenario;
  ScenarioWriter writer;
  schema::describe(writer, copy);
  return "# Fully resolved aic scenario (every key explicit).\n" + writer.text();
}

}  // namespace aic::io
