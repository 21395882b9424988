// The loader's entry points: a YAML file or text read, overridden (overrides.cpp), read by the
// schema (scenario_reader.hpp) and checked (scenario_rules.cpp); the enum names.

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <sstream>
#include <system_error>
#include <utility>

#include "aic/io/scenario.hpp"
#include "aic/model/planar2r.hpp"
#include "aic/model/planar2r_horizontal.hpp"
#include "overrides.hpp"
#include "scenario_reader.hpp"
#include "scenario_rules.hpp"
#include "scenario_schema.hpp"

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

namespace {

// The vector lengths an arm model declares (aic/model/arm_model.hpp): n and m of its type, r and
// p of the model object (its run-time counts).
template <class Model>
ModelDimensions dimensions_of(const Model& arm) {
  return ModelDimensions{static_cast<std::size_t>(Model::kJoints),
                         static_cast<std::size_t>(Model::kTask),
                         static_cast<std::size_t>(arm.kinematic_parameter_count()),
                         static_cast<std::size_t>(arm.dynamic_parameter_count())};
}

}  // namespace

ModelDimensions dimensions(ArmModel model) {
  switch (model) {
    case ArmModel::planar2r:
      return dimensions_of(model::Planar2R{});
    case ArmModel::planar2r_horizontal:
      return dimensions_of(model::Planar2RHorizontal{});
    case ArmModel::serial:
      break;
  }
  throw std::logic_error("dimensions: a serial arm's follow from its description");
}

namespace {

// The dimension of an alternative's vectors: its center, point, position or start.
template <class T>
int dimension_of(const T& alternative) {
  if constexpr (std::is_same_v<T, environment::FreeSpace>) {
    return 0;
  } else if constexpr (requires { alternative.center; }) {
    return static_cast<int>(decltype(alternative.center)::RowsAtCompileTime);
  } else if constexpr (requires { alternative.point; }) {
    return static_cast<int>(decltype(alternative.point)::RowsAtCompileTime);
  } else if constexpr (requires { alternative.position; }) {
    return static_cast<int>(decltype(alternative.position)::RowsAtCompileTime);
  } else {
    return static_cast<int>(decltype(alternative.start)::RowsAtCompileTime);
  }
}

}  // namespace

int task_dimension(const ScenarioEnvironment& environment) {
  return std::visit([](const auto& e) { return dimension_of(e); }, environment);
}
int task_dimension(const ScenarioPath& path) {
  return std::visit([](const auto& p) { return dimension_of(p); }, path);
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
std::string_view to_string(model::Elbow value) {
  return choice_name(schema::kElbows, value);
}
std::string_view to_string(environment::ContactLaw value) {
  return choice_name(schema::kContactLaws, value);
}
std::string_view to_string(OutputContent value) {
  return choice_name(schema::kOutputContents, value);
}
std::string_view to_string(PlantType value) {
  return choice_name(schema::kPlantTypes, value);
}
std::string_view to_string(control::Potential value) {
  return choice_name(schema::kPotentials, value);
}
std::string_view to_string(control::AccelerationSource value) {
  return choice_name(schema::kAccelerationSources, value);
}
std::string_view to_string(const ScenarioEnvironment& value) {
  return schema::kEnvironments[value.index()].name;
}
std::string_view to_string(const ScenarioPath& value) {
  return schema::kPaths[value.index()].name;
}

namespace {

using detail::apply_override;
using detail::Provenance;
using detail::ScenarioReader;

Scenario parse_tree(YAML::Node root, Provenance& provenance,
                    const std::vector<std::string>& overrides) {
  std::vector<std::string> problems;
  for (const std::string& text : overrides) apply_override(root, text, provenance, problems);
  if (!problems.empty()) throw ConfigError(problems);
  Scenario scenario;
  ScenarioReader reader(provenance);
  reader.read(root, scenario);
  problems = reader.problems();
  if (root.IsMap()) detail::check_rules(reader, problems, scenario);
  if (!problems.empty()) throw ConfigError(problems);
  return scenario;
}

// Counts the documents of a YAML stream. YAML::LoadAll of yaml-cpp 0.7 (Debian 12's) never ends
// on a document that starts with a stray ',': its parser leaves the token where it is and reports
// the same empty document again, forever, one more node each time (jbeder/yaml-cpp#1040). A
// document that starts where the previous one started is that case, and an error here.
// Also keeps the collections open at the point the parser stopped, so that an unclosed '[' or '{'
// is reported where it opens (yaml_syntax_error).
class DocumentCounter : public YAML::EventHandler {
 public:
  struct Open {
    bool sequence;
    bool flow;
    YAML::Mark mark;
  };
  explicit DocumentCounter(const std::string& text) : text_(text) {}
  std::size_t count() const { return count_; }
  // The innermost open flow sequence (or map) when the parser stopped; nullptr if none.
  const Open* innermost_flow(bool sequence) const {
    for (auto it = open_.rbegin(); it != open_.rend(); ++it)
      if (it->flow && it->sequence == sequence) return &*it;
    return nullptr;
  }
  void OnDocumentStart(const YAML::Mark& mark) override {
    if (count_ > 0 && mark.pos == start_.pos) {
      const std::size_t at = static_cast<std::size_t>(mark.pos);
      throw YAML::ParserException(
          mark, at < text_.size() ? "unexpected '" + text_.substr(at, 1) + "'" : "no progress");
    }
    start_ = mark;
    open_.clear();
    ++count_;
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value style) override {
    open_.push_back({true, style == YAML::EmitterStyle::Flow, mark});
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value style) override {
    open_.push_back({false, style == YAML::EmitterStyle::Flow, mark});
  }
  void OnMapEnd() override { close(); }

 private:
  void close() {
    if (!open_.empty()) open_.pop_back();
  }
  const std::string& text_;
  std::size_t count_ = 0;
  YAML::Mark start_;
  std::vector<Open> open_;
};

std::string line_column(const YAML::Mark& mark) {
  return std::to_string(mark.line + 1) + ":" + std::to_string(mark.column + 1);
}

// The 1-based number of the last line of `text` that holds more than white space.
std::size_t last_line_with_text(const std::string& text) {
  const std::size_t last = text.find_last_not_of(" \t\r\n");
  if (last == std::string::npos) return 1;
  return 1 + static_cast<std::size_t>(
                 std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(last), '\n'));
}

// What a YAML syntax error says, where. yaml-cpp reports an unclosed '[' or '{' where it gave up:
// the token after the last entry, often on a later line, or the end of the text (a line past the
// last one, or 1:1 when the text ends without a line break). The user's mistake is the bracket,
// so that is where it is reported, with where the parser stopped, or the last line with text
// when it ran to the end.
std::string yaml_syntax_error(const YAML::Exception& e, const DocumentCounter& documents,
                              const std::string& text, const std::string& source) {
  const bool sequence = e.msg == YAML::ErrorMsg::END_OF_SEQ_FLOW;
  const DocumentCounter::Open* open = nullptr;
  if (sequence || e.msg == YAML::ErrorMsg::END_OF_MAP_FLOW)
    open = documents.innermost_flow(sequence);
  if (open != nullptr) {
    const char* opening = sequence ? "'['" : "'{'";
    const char* closing = sequence ? "']'" : "'}'";
    // Where the parser stopped holds a token of the text (not its end): it expected ',' or the
    // closing bracket there.
    const bool at_token = !e.mark.is_null() && e.mark.pos > open->mark.pos &&
                          static_cast<std::size_t>(e.mark.pos) < text.size() &&
                          text.find_first_not_of(" \t\r\n", static_cast<std::size_t>(e.mark.pos)) !=
                              std::string::npos;
    std::string what = source + ":" + line_column(open->mark) + ": YAML syntax error: the " +
                       opening + " here is not closed: ";
    if (at_token)
      return what + "at " + line_column(e.mark) + " the parser expected ',' or " + closing;
    return what + "no " + closing + " by the end of the file, line " +
           std::to_string(last_line_with_text(text));
  }
  std::string where = source;
  if (!e.mark.is_null()) where += ":" + line_column(e.mark);
  return where + ": YAML syntax error: " + e.msg;
}

YAML::Node load_yaml(std::string_view text, const std::string& source) {
  const std::string copy(text);
  DocumentCounter documents(copy);
  try {
    std::istringstream stream(copy);
    YAML::Parser parser(stream);
    while (parser.HandleNextDocument(documents)) {
    }
    if (documents.count() == 0) return YAML::Node();
    if (documents.count() > 1) {
      throw ConfigError(
          {source + ": expected one YAML document, got " + std::to_string(documents.count())});
    }
    return YAML::Load(copy);
  } catch (const YAML::Exception& e) {
    throw ConfigError({yaml_syntax_error(e, documents, copy, source)});
  }
}

}  // namespace

namespace {

Scenario parse_in(std::string_view yaml_text, std::string_view source_name,
                  std::filesystem::path folder, const std::vector<std::string>& overrides) {
  Provenance provenance{std::string(source_name), std::move(folder), {}};
  return parse_tree(load_yaml(yaml_text, provenance.source), provenance, overrides);
}

}  // namespace

Scenario parse_scenario(std::string_view yaml_text, std::string_view source_name,
                        const std::vector<std::string>& overrides) {
  return parse_in(yaml_text, source_name, {}, overrides);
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
  return parse_in(text, name, file.parent_path(), overrides);
}

}  // namespace aic::io
