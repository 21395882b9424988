// The reader's non-template parts: list lengths, locations, and the parsing of one scalar.

#include <Eigen/Eigenvalues>
#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

#include "scenario_reader.hpp"

namespace aic::io::detail {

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
    case Dim::space:
      return 3;
    case Dim::inertia:
      return 6;  // or 3 (ScenarioReader::list_lengths)
    case Dim::solref:
      return 2;
    case Dim::solimp:
      return 5;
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
    case Dim::space:
      return "3";
    case Dim::inertia:
      return "3 or 6";
    case Dim::solref:
      return "2";
    case Dim::solimp:
      return "5";
  }
  return "?";
}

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

namespace {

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

}  // namespace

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
    case Check::fraction:
      if (!(v >= 0.0 && v <= 1.0)) return "must be from 0 to 1, got " + text::number(v);
      break;
    case Check::none:
    case Check::nonzero_vector:
    case Check::inertia:
      break;
  }
  return std::nullopt;
}

std::optional<std::string> not_an_inertia(const std::vector<double>& e) {
  Eigen::Matrix3d m;
  m << e[0], e[3], e[5], e[3], e[1], e[4], e[5], e[4], e[2];
  const Eigen::Vector3d moments =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m, Eigen::EigenvaluesOnly).eigenvalues();
  const double scale = std::max(std::abs(moments[0]), std::abs(moments[2]));
  if (moments[0] >= -1e-12 * scale) return std::nullopt;
  return "must be a rigid body's inertia, a positive semidefinite matrix [[Ixx, Ixy, Ixz], [Ixy, "
         "Iyy, Iyz], [Ixz, Iyz, Izz]], got principal moments " +
         text::list(std::vector<double>{moments[0], moments[1], moments[2]});
}

namespace {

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

}  // namespace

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

}  // namespace aic::io::detail
