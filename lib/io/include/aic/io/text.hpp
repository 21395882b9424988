// Text the programs write into their outputs (result.json, aic-compare's JSON report, the
// traces' root attributes), in one form everywhere.
#pragma once

#include <string>
#include <string_view>

namespace aic::io {

// `text` as a JSON string literal, quotes included: '"', '\\' and the control characters
// escaped (\n, \r, \t, else \u00XX); other bytes (UTF-8 included) as they are.
std::string json_string(std::string_view text);

// The current time as ISO 8601 in UTC to the second, e.g. "2026-12-17T03:44:15Z": the traces'
// created_utc and result.json's started_utc.
std::string utc_now();

// The operating system's reason for the errno `error_number`, as aic's messages word it: the
// C library's text starting in lower case ("no space left on device").
std::string os_reason(int error_number);

}  // namespace aic::io
