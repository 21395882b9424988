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
    const std::regex key_line(R"(^( *)([a-z_0-9]+):)");
    for (std::string line; std::getline(lines, line);) {
      std::smatch m;
      if (!std::regex_search(line, m, key_line)) continue;
      const std::size_t depth = m[1].length() / 2;
      parents.resize(depth);
      std::string dotted;
      for (const auto& p : parents) dotted += p + ".";
      dotted += m[2].str();
      keys.insert(dotted);
      parents.push_back(m[2].str());
    }
  }
  EXPECT_GT(keys.size(), 40u);
  for (const std::string& key : keys) {
    EXPECT_TRUE(reference.find("`" + key + "`") != std::string::npos) << key;
  }
}

}  // namespace
}  // namespace aic::io
