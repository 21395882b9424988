// The per-value checks of the schema (Spec::check: > 0, ≥ 0, a non-zero vector, an inertia, ...)
// applied to a Scenario in memory, for validate(): the same checks and messages the loader applies
// to a file, for a scenario built or edited in code.

#include <algorithm>
#include <string>
#include <vector>

#include "aic/io/scenario.hpp"
#include "number_text.hpp"
#include "scenario_reader.hpp"
#include "scenario_schema.hpp"
#include "validate_rules.hpp"

namespace aic::io::rules {

namespace {

using detail::Check;
using detail::Dim;
using detail::Presence;
using detail::Spec;

// Walks the active alternatives and present values of a scenario, as the writer does, and
// records every value that fails its declared check at its dotted key (KEY[i] for an element).
class ValueChecker {
 public:
  static constexpr bool kWrites = true;  // walks what is there; creates no optional (schema.hpp)

  std::vector<Problem> problems;

  void section(std::string_view key, Presence, std::string_view, const auto& body) {
    path_.emplace_back(key);
    body();
    path_.pop_back();
  }

  template <class T>
  void value(std::string_view key, const T& v, const Spec& spec) {
    if constexpr (std::is_same_v<T, double> || std::is_same_v<T, int>) {
      if (auto bad = detail::check_value(spec.check, static_cast<double>(v)))
        add(dotted(key), dotted(key), *bad);
    }
  }
  template <class T>
  void value(std::string_view key, const std::optional<T>& v, const Spec& spec) {
    if (v) value(key, *v, spec);
  }

  void vector(std::string_view key, const std::vector<double>& v, Dim, const Spec& spec) {
    list(key, v, spec);
  }
  void vector(std::string_view key, const std::optional<std::vector<double>>& v, Dim dim,
              const Spec& spec) {
    if (v) vector(key, *v, dim, spec);
  }
  void vector(std::string_view key, const std::optional<std::vector<double>>& v, Dim dim,
              const Spec& spec, const std::vector<std::string>&) {
    vector(key, v, dim, spec);
  }
  template <int M>
  void vector(std::string_view key, const Eigen::Matrix<double, M, 1>& v, const Spec& spec) {
    list(key, std::vector<double>(v.data(), v.data() + M), spec);
  }

  void resolve_lengths(const Arm&) {}

  // A choice is one of its names by its type.
  template <class Enum, std::size_t N>
  void choice(std::string_view, const Enum&, const std::array<schema::Choice<Enum>, N>&,
              const Spec&) {}
  template <class Enum, std::size_t N>
  void choice(std::string_view, const std::optional<Enum>&,
              const std::array<schema::Choice<Enum>, N>&, const Spec&) {}

  template <class V, std::size_t N>
  void variant(std::string_view, V& v, const std::array<schema::Alternative, N>&, const Spec&,
               const auto& body) {
    std::visit([&](auto& alternative) { body(alternative); }, v);
  }

  template <class Row>
  void table(std::string_view key, std::vector<Row>& rows, const Spec&, std::string_view,
             const auto& body) {
    for (std::size_t i = 0; i < rows.size(); ++i) {
      path_.push_back(std::string(key) + "[" + std::to_string(i) + "]");
      body(rows[i]);
      path_.pop_back();
    }
  }

 private:
  std::string dotted(std::string_view key) const {
    std::string out;
    for (const std::string& p : path_) out += p + ".";
    return out + std::string(key);
  }
  void add(const std::string& key, const std::string& input, const std::string& message) {
    problems.push_back(Problem{key, message, {input}});
  }
  void list(std::string_view key, const std::vector<double>& v, const Spec& spec) {
    const std::string path = dotted(key);
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (auto bad = detail::check_value(spec.check, v[i]))
        add(path + "[" + std::to_string(i) + "]", path, *bad);
    }
    if (spec.check == Check::nonzero_vector && !v.empty() &&
        std::all_of(v.begin(), v.end(), [](double x) { return x == 0.0; })) {
      add(path, path, "must be a non-zero vector, got " + text::list(v));
    }
    if (spec.check == Check::inertia) {
      if (v.size() == 3) {
        for (std::size_t i = 0; i < 3; ++i) {
          if (auto bad = detail::check_value(Check::nonnegative, v[i]))
            add(path + "[" + std::to_string(i) + "]", path, *bad);
        }
      } else if (v.size() == 6) {
        if (auto bad = detail::not_an_inertia(v)) add(path, path, *bad);
      }
    }
  }

  std::vector<std::string> path_;
};

}  // namespace

std::vector<Problem> values(const Scenario& scenario) {
  // describe() takes non-const references: the checker walks a copy.
  Scenario copy = scenario;
  ValueChecker checker;
  schema::describe(checker, copy);
  return std::move(checker.problems);
}

}  // namespace aic::io::rules
