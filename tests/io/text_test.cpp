#include "aic/io/text.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <regex>
#include <string>

namespace aic::io {
namespace {

TEST(JsonString, EscapesQuotesBackslashesAndEveryControlCharacter) {
  EXPECT_EQ(json_string(""), "\"\"");
  EXPECT_EQ(json_string("plain text"), "\"plain text\"");
  EXPECT_EQ(json_string("say \"hi\" \\ done"), "\"say \\\"hi\\\" \\\\ done\"");
  EXPECT_EQ(json_string("a\nb\rc\td"), "\"a\\nb\\rc\\td\"");
  // The edges of the control range: 0x00 and 0x1f escaped, 0x20 (space) and 0x7f as they are.
  EXPECT_EQ(json_string(std::string("\x00\x1f", 2)), "\"\\u0000\\u001f\"");
  EXPECT_EQ(json_string(" \x7f"), "\" \x7f\"");
  // UTF-8 (bytes of 0x80 and above) passes unchanged.
  EXPECT_EQ(json_string("θ ‖f‖"), "\"θ ‖f‖\"");
}

TEST(UtcNow, IsIso8601InUtcToTheSecondWithZ) {
  const std::time_t before = std::time(nullptr);
  const std::string now = utc_now();
  const std::time_t after = std::time(nullptr);
  ASSERT_TRUE(std::regex_match(now, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)"))) << now;
  std::tm tm{};
  tm.tm_year = std::atoi(now.substr(0, 4).c_str()) - 1900;
  tm.tm_mon = std::atoi(now.substr(5, 2).c_str()) - 1;
  tm.tm_mday = std::atoi(now.substr(8, 2).c_str());
  tm.tm_hour = std::atoi(now.substr(11, 2).c_str());
  tm.tm_min = std::atoi(now.substr(14, 2).c_str());
  tm.tm_sec = std::atoi(now.substr(17, 2).c_str());
  const std::time_t parsed = timegm(&tm);
  EXPECT_GE(parsed, before);
  EXPECT_LE(parsed, after);
}

}  // namespace
}  // namespace aic::io
