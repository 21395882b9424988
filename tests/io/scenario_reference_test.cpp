#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "aic/io/scenario.hpp"

namespace aic::io {
namespace {

// Every YAML file under configs/ is a scenario, except the sweep definitions in configs/sweeps/.
bool is_scenario_file(const std::filesystem::directory_entry& entry) {
  return entry.is_regular_file() && entry.path().extension() == ".yaml" &&
         entry.path().parent_path().filename() != "sweeps";
}

constexpr std::string_view kBegin = "<!-- BEGIN GENERATED REFERENCE -->\n";
constexpr std::string_view kEnd = "<!-- END GENERATED REFERENCE -->\n";

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// docs/scenario.md embeds the reference generated from the schema declarations between two
// markers; a change of the declarations must be carried into the document.
TEST(ScenarioReference, DocumentEmbedsTheReferenceGeneratedFromTheDeclarations) {
  const std::filesystem::path doc = std::filesystem::path(AIC_SOURCE_DIR) / "docs/scenario.md";
  const std::string text = read_file(doc);
  const std::size_t begin = text.find(kBegin);
  const std::size_t end = text.find(kEnd);
  ASSERT_NE(begin, std::string::npos) << doc << " lacks the marker " << kBegin;
  ASSERT_NE(end, std::string::npos) << doc << " lacks the marker " << kEnd;
  const std::string embedded = text.substr(begin + kBegin.size(), end - begin - kBegin.size());
  const std::string generated = scenario_reference_markdown();
  if (embedded != generated) {
    const std::filesystem::path fresh =
        std::filesystem::path(AIC_TEST_OUTPUT_DIR) / "scenario.md.generated";
    std::ofstream(fresh) << text.substr(0, begin + kBegin.size()) << generated << text.substr(end);
    FAIL() << doc << " is out of date with the declarations; the updated document is " << fresh;
  }
}

// Every key that to_yaml writes for the shipped scenarios has a row in the reference.
TEST(ScenarioReference, EveryWrittenKeyIsDocumented) {
  const std::string reference = scenario_reference_markdown();
  const std::filesystem::path configs = std::filesystem::path(AIC_SOURCE_DIR) / "configs";
  std::set<std::string> keys;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(configs)) {
    if (!is_scenario_file(entry)) continue;
    std::istringstream lines(to_yaml(load_scenario(entry.path())));
    std::vector<std::string> parents;
    // A key, or the first key of a table's row ("- key:"), documented as TABLE[k].key.
    const std::regex key_line(R"(^( *)(- )?([a-z_0-9]+):)");
    for (std::string line; std::getline(lines, line);) {
      std::smatch m;
      if (!std::regex_search(line, m, key_line)) continue;
      std::size_t depth = m[1].length() / 2;
      parents.resize(depth);
      if (m[2].matched) {
        parents.push_back("[k]");
        ++depth;
      }
      std::string dotted;
      for (const auto& p : parents) {
        if (!dotted.empty() && p != "[k]") dotted += '.';
        dotted += p;
      }
      if (!dotted.empty()) dotted += '.';
      dotted += m[3].str();
      keys.insert(dotted);
      parents.push_back(m[3].str());
    }
  }
  EXPECT_GT(keys.size(), 40u);
  for (const std::string& key : keys) {
    EXPECT_TRUE(reference.find("`" + key + "`") != std::string::npos) << key;
  }
}

// The JSON reference (aic-sim --print-schema --format json) comes from the same walk as the
// Markdown one: every key of a Markdown row has one entry, with the same symbol and unit (a key
// of several alternatives once), and no other. That the JSON parses is tested from Python
// (tests/scripts/test_schema_json.py).
TEST(ScenarioReference, JsonHoldsEveryMarkdownKeyWithItsSymbolAndUnit) {
  const std::string json = scenario_reference_json();
  ASSERT_EQ(json.rfind("{\n  \"schema_version\": 1,\n  \"keys\": {\n", 0), 0u) << json;
  std::istringstream lines(scenario_reference_markdown());
  const std::regex row(R"(^\| `([^`]+)` \|(.*)$)");
  std::size_t rows = 0;
  std::set<std::string> seen;
  for (std::string line; std::getline(lines, line);) {
    std::smatch m;
    if (!std::regex_match(line, m, row)) continue;
    ++rows;
    // The cells after the key: type (whose choices are written `a` \| `b`), presence, unit,
    // symbol.
    std::vector<std::string> cells;
    std::string cell;
    const std::string rest = m[2].str();
    for (std::size_t i = 0; i < rest.size(); ++i) {
      if (rest[i] == '\\' && i + 1 < rest.size() && rest[i + 1] == '|') {
        cell += "\\|";
        ++i;
      } else if (rest[i] == '|') {
        cells.push_back(cell.substr(1, cell.size() - 2));  // the cell's padding
        cell.clear();
      } else {
        cell += rest[i];
      }
    }
    ASSERT_GE(cells.size(), 4u) << line;
    const std::string key = m[1].str();
    const std::string entry = "\n    \"" + key + "\": {\"type\": ";
    const std::size_t at = json.find(entry);
    ASSERT_NE(at, std::string::npos) << key << " has no JSON entry";
    EXPECT_EQ(json.find(entry, at + 1), std::string::npos) << key << " twice";
    const std::size_t end = json.find('\n', at + 1);
    const std::string text = json.substr(at, end - at);
    EXPECT_NE(text.find("\"symbol\": \"" + cells[3] + "\", \"unit\": \"" + cells[2] + "\""),
              std::string::npos)
        << key << ": " << line << "\n"
        << text;
    seen.insert(key);
  }
  EXPECT_GT(rows, 50u);
  std::size_t entries = 0;
  for (std::size_t at = json.find("\n    \""); at != std::string::npos;
       at = json.find("\n    \"", at + 1)) {
    ++entries;
  }
  EXPECT_EQ(entries, seen.size()) << "the JSON has keys the Markdown lacks";
}

}  // namespace
}  // namespace aic::io
