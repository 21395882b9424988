#pragma once

#include <iosfwd>

#include "aic/compare/compare.hpp"

namespace aic::compare {

/// Writes the report as aligned text: the two files, what differs between their attributes and
/// stored scenarios, one table row per dataset, the file-level problems and a final verdict line
/// starting with "PASS" or "FAIL". The dataset table has the columns dataset, result, failing,
/// max |c-r|, at t [s], col and tol (a number into the list of tolerances below it), under 100
/// characters for the datasets of a trace; the worst sample's values, the first failing time and
/// the notes follow, one line per failing or noted dataset. `wide` writes instead the one table
/// of every column (worst excess, reference, candidate, first fail, atol, rtol, dt, tolerance
/// from, note).
void write_text(std::ostream& out, const Report& report, bool wide = false);

/// Writes the report as one JSON object (schema in docs/compare.md). Non-finite numbers, which
/// JSON cannot hold, are written as the strings "NaN", "Infinity" and "-Infinity".
void write_json(std::ostream& out, const Report& report);

/// Writes the two runs' summary metrics side by side with the absolute change (candidate −
/// reference) and the relative one (over |reference|), one metric (or vector column) a line,
/// every line at most 100 characters.
void write_summary_text(std::ostream& out, const std::vector<SummaryRow>& rows);

}  // namespace aic::compare
