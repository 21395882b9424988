#include "aic/compare/report.hpp"

#include <cmath>
#include <cstdio>
#include <ostream>
#include <string>
#include <vector>

#include "aic/io/text.hpp"

namespace aic::compare {

namespace {

std::string number(double value, int digits = 6) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
  return buffer;
}

std::string or_absent(const std::optional<std::string>& text) {
  return text ? *text : std::string("(absent)");
}

// Characters of UTF-8 text (code points: the labels hold Greek letters only).
std::size_t text_width(const std::string& text) {
  std::size_t n = 0;
  for (const char ch : text) n += (static_cast<unsigned char>(ch) & 0xC0) != 0x80 ? 1 : 0;
  return n;
}

// Left-aligned columns separated by two spaces; trailing spaces trimmed.
void write_table(std::ostream& out, const std::vector<std::vector<std::string>>& rows) {
  std::vector<std::size_t> width;
  for (const auto& row : rows) {
    if (width.size() < row.size()) width.resize(row.size(), 0);
    for (std::size_t j = 0; j < row.size(); ++j) width[j] = std::max(width[j], text_width(row[j]));
  }
  for (const auto& row : rows) {
    std::string line;
    for (std::size_t j = 0; j < row.size(); ++j) {
      line += row[j];
      if (j + 1 < row.size()) line += std::string(width[j] - text_width(row[j]) + 2, ' ');
    }
    while (!line.empty() && line.back() == ' ') line.pop_back();
    out << line << '\n';
  }
}

// The name of column j of an aic-trace dataset, as the trace's column-label scales name it
// (docs/hdf5-format.md, "Dimension scales"): q1.. per joint (/joint/*, /control/*,
// /sensor/joint_*), x1.. per task axis (/task/*, /error/*, /contact/*, /sensor/contact_force),
// θk1.., θd1..; the index for a dataset of another layout.
std::string column_name(const std::string& path, std::size_t j, std::size_t columns) {
  auto under = [&path](const char* prefix) { return path.rfind(prefix, 0) == 0; };
  std::string stem;
  if (columns <= 1) {
    stem = "";
  } else if (path == "/estimate/kinematic") {
    stem = "\u03b8k";
  } else if (path == "/estimate/dynamic") {
    stem = "\u03b8d";
  } else if (under("/joint/") || under("/control/") || under("/sensor/joint_")) {
    stem = "q";
  } else if (under("/task/") || under("/error/") || under("/contact/") ||
             path == "/sensor/contact_force") {
    stem = "x";
  }
  if (stem.empty()) return std::to_string(j);
  return stem.append(std::to_string(j + 1));
}

std::string dataset_note(const DatasetResult& d) {
  if (!d.problem.empty()) return d.problem;
  std::string note;
  auto add = [&note](const std::string& part) { note += (note.empty() ? "" : "; ") + part; };
  if (d.nonfinite_mismatches > 0) {
    add(std::to_string(d.nonfinite_mismatches) + " NaN/inf mismatch" +
        (d.nonfinite_mismatches == 1 ? "" : "es"));
  }
  if (d.uncovered_samples > 0) {
    add(std::to_string(d.uncovered_samples) + " sample" + (d.uncovered_samples == 1 ? "" : "s") +
        " beyond the candidate's span");
  }
  return note;
}

void describe_file(std::vector<std::vector<std::string>>& rows, const char* role,
                   const std::string& file, const std::optional<std::string>& status,
                   const std::optional<std::string>& version,
                   const std::optional<std::string>& revision, double start, double end,
                   std::size_t samples) {
  rows.push_back({role, file, "status " + or_absent(status), "version " + or_absent(version),
                  "revision " + or_absent(revision),
                  "t = [" + number(start, 10) + ", " + number(end, 10) + "] s",
                  std::to_string(samples) + " samples"});
}

// The one table of every column (--wide).
void write_wide_table(std::ostream& out, const Report& report) {
  std::vector<std::vector<std::string>> rows;
  rows.push_back({"dataset", "result", "failing", "max |c-r|", "worst excess", "at t [s]", "col",
                  "reference", "candidate", "first fail [s]", "atol", "rtol", "dt [s]",
                  "tolerance from", "note"});
  for (const DatasetResult& d : report.datasets) {
    std::vector<std::string> row{d.path, d.passed ? "pass" : "FAIL"};
    if (d.problem.empty()) {
      row.push_back(std::to_string(d.failing_samples) + "/" + std::to_string(d.samples));
      row.push_back(number(d.max_difference));
    } else {
      row.insert(row.end(), {"-", "-"});
    }
    if (d.worst) {
      row.insert(row.end(), {number(d.worst->excess), number(d.worst->time, 10),
                             column_name(d.path, d.worst->column, d.columns),
                             number(d.worst->reference, 10), number(d.worst->candidate, 10)});
    } else {
      row.insert(row.end(), {"-", "-", "-", "-", "-"});
    }
    row.push_back(d.first_failure_time ? number(*d.first_failure_time, 10) : "-");
    row.insert(row.end(), {number(d.tolerance.absolute), number(d.tolerance.relative),
                           number(d.tolerance.time), d.tolerance_from, dataset_note(d)});
    rows.push_back(std::move(row));
  }
  write_table(out, rows);
}

// The default table: what decides a dataset at a glance, the tolerances listed once below it by
// number, then a line per failing (or noted) dataset with the worst sample's values.
void write_narrow_table(std::ostream& out, const Report& report) {
  std::vector<std::string> tolerances;  // "atol A, rtol R, dt D s (FROM)", in order of use
  auto tolerance_number = [&tolerances](const DatasetResult& d) {
    const std::string text = "atol " + number(d.tolerance.absolute) + ", rtol " +
                             number(d.tolerance.relative) + ", dt " + number(d.tolerance.time) +
                             " s (" + d.tolerance_from + ")";
    for (std::size_t k = 0; k < tolerances.size(); ++k) {
      if (tolerances[k] == text) return k + 1;
    }
    tolerances.push_back(text);
    return tolerances.size();
  };
  std::vector<std::vector<std::string>> rows;
  rows.push_back({"dataset", "result", "failing", "max |c-r|", "at t [s]", "col", "tol"});
  std::vector<std::string> details;
  for (const DatasetResult& d : report.datasets) {
    std::vector<std::string> row{d.path, d.passed ? "pass" : "FAIL"};
    if (d.problem.empty()) {
      row.push_back(std::to_string(d.failing_samples) + "/" + std::to_string(d.samples));
      row.push_back(number(d.max_difference));
    } else {
      row.insert(row.end(), {"-", "-"});
    }
    if (d.worst) {
      row.insert(row.end(),
                 {number(d.worst->time, 10), column_name(d.path, d.worst->column, d.columns)});
    } else {
      row.insert(row.end(), {"-", "-"});
    }
    row.push_back("[" + std::to_string(tolerance_number(d)) + "]");
    rows.push_back(std::move(row));
    const std::string note = dataset_note(d);
    if (d.passed && note.empty()) continue;
    // Two lines, each under 100 characters for a trace's datasets: where, then what.
    std::string line = "  " + d.path + ":";
    std::string values;
    if (d.worst) {
      line += " worst excess " + number(d.worst->excess) + " at t = " + number(d.worst->time, 10) +
              " s, " + column_name(d.path, d.worst->column, d.columns);
      values = "reference " + number(d.worst->reference, 10) + ", candidate " +
               number(d.worst->candidate, 10);
    }
    if (d.first_failure_time) {
      values += std::string(values.empty() ? "" : "; ") +
                "first fails at t = " + number(*d.first_failure_time, 10) + " s";
    }
    if (!note.empty()) values += (values.empty() ? "" : "; ") + note;
    details.push_back(std::move(line));
    if (!values.empty()) details.push_back("      " + values);
  }
  write_table(out, rows);
  out << "\ntolerances:\n";
  for (std::size_t k = 0; k < tolerances.size(); ++k) {
    out << "  [" << k + 1 << "] " << tolerances[k] << '\n';
  }
  if (!details.empty()) {
    out << "\nfailing or noted datasets (worst sample; --wide: one table of every column):\n";
    for (const std::string& line : details) out << line << '\n';
  }
}

// JSON -----------------------------------------------------------------------------------------

std::string json_string(const std::string& text) {
  return io::json_string(text);
}

std::string json_string(const std::optional<std::string>& text) {
  return text ? io::json_string(*text) : std::string("null");
}

std::string json_number(double value) {
  if (std::isnan(value)) return "\"NaN\"";
  if (std::isinf(value)) return value > 0 ? "\"Infinity\"" : "\"-Infinity\"";
  return number(value, 17);
}

std::string json_bool(bool value) {
  return value ? "true" : "false";
}

template <typename T, typename Write>
void json_array(std::ostream& out, const std::vector<T>& items, const char* indent, Write write) {
  if (items.empty()) {
    out << "[]";
    return;
  }
  out << "[\n";
  for (std::size_t i = 0; i < items.size(); ++i) {
    out << indent << "  ";
    write(items[i]);
    out << (i + 1 < items.size() ? ",\n" : "\n");
  }
  out << indent << "]";
}

void json_file(std::ostream& out, const std::string& file, const std::optional<std::string>& status,
               const std::optional<std::string>& message, const std::optional<std::string>& version,
               const std::optional<std::string>& revision, double start, double end,
               std::size_t samples) {
  out << "{\"file\": " << json_string(file) << ", \"status\": " << json_string(status)
      << ", \"status_message\": " << json_string(message)
      << ", \"software_version\": " << json_string(version)
      << ", \"source_revision\": " << json_string(revision)
      << ", \"time_start\": " << json_number(start) << ", \"time_end\": " << json_number(end)
      << ", \"samples\": " << samples << "}";
}

}  // namespace

void write_text(std::ostream& out, const Report& report, bool wide) {
  std::vector<std::vector<std::string>> files;
  describe_file(files, "reference", report.reference_file, report.status.reference,
                report.software_version.reference, report.source_revision.reference,
                report.reference_start, report.reference_end, report.reference_samples);
  describe_file(files, "candidate", report.candidate_file, report.status.candidate,
                report.software_version.candidate, report.source_revision.candidate,
                report.candidate_start, report.candidate_end, report.candidate_samples);
  write_table(out, files);
  if (report.software_version.differs()) {
    out << "software_version differs: " << or_absent(report.software_version.reference) << " -> "
        << or_absent(report.software_version.candidate) << '\n';
  }
  if (report.source_revision.differs()) {
    out << "source_revision differs: " << or_absent(report.source_revision.reference) << " -> "
        << or_absent(report.source_revision.candidate) << '\n';
  }
  for (const std::string& note : report.scenario_notes) out << note << '\n';
  if (report.scenario_differences.empty()) {
    if (report.scenario_notes.empty()) out << "scenarios: identical\n";
  } else {
    out << "scenario differences (" << report.scenario_differences.size() << "):\n";
    for (const ScenarioDifference& d : report.scenario_differences) {
      out << "  " << d.key << ": " << or_absent(d.reference) << " -> " << or_absent(d.candidate)
          << '\n';
    }
  }
  if (std::isfinite(report.from)) {
    out << "judged from t = " << number(report.from, 10)
        << " s: earlier reference samples are not compared\n";
  }
  out << '\n';

  if (wide) {
    write_wide_table(out, report);
  } else {
    write_narrow_table(out, report);
  }
  if (!report.candidate_only.empty()) {
    out << "\nonly in the candidate (not compared):";
    for (const std::string& path : report.candidate_only) out << ' ' << path;
    out << '\n';
  }
  if (!report.unused_rules.empty()) {
    out << "\ntolerance rules that decide no dataset:\n";
    for (const UnusedRule& rule : report.unused_rules) {
      out << "  " << rule.pattern << " (" << rule.origin << ")\n";
    }
  }
  if (!report.problems.empty()) {
    out << "\nproblems:\n";
    for (const std::string& problem : report.problems) out << "  " << problem << '\n';
  }
  const std::size_t failed = report.failed_datasets();
  out << '\n'
      << (report.passed ? "PASS" : "FAIL") << ": " << failed << " of " << report.datasets.size()
      << " datasets outside tolerance";
  if (!report.problems.empty()) {
    out << ", " << report.problems.size() << " file-level problem"
        << (report.problems.size() == 1 ? "" : "s");
  }
  out << '\n';
}

void write_json(std::ostream& out, const Report& report) {
  out << "{\n  \"passed\": " << json_bool(report.passed) << ",\n";
  out << "  \"reference\": ";
  json_file(out, report.reference_file, report.status.reference, report.status_message.reference,
            report.software_version.reference, report.source_revision.reference,
            report.reference_start, report.reference_end, report.reference_samples);
  out << ",\n  \"candidate\": ";
  json_file(out, report.candidate_file, report.status.candidate, report.status_message.candidate,
            report.software_version.candidate, report.source_revision.candidate,
            report.candidate_start, report.candidate_end, report.candidate_samples);
  out << ",\n  \"software_version_differs\": " << json_bool(report.software_version.differs())
      << ",\n  \"source_revision_differs\": " << json_bool(report.source_revision.differs())
      << ",\n  \"judged_from\": "
      << (std::isfinite(report.from) ? json_number(report.from) : std::string("null"))
      << ",\n  \"problems\": ";
  json_array(out, report.problems, "  ", [&out](const std::string& p) { out << json_string(p); });
  out << ",\n  \"scenario_differences\": ";
  json_array(out, report.scenario_differences, "  ", [&out](const ScenarioDifference& d) {
    out << "{\"key\": " << json_string(d.key) << ", \"reference\": " << json_string(d.reference)
        << ", \"candidate\": " << json_string(d.candidate) << "}";
  });
  out << ",\n  \"scenario_notes\": ";
  json_array(out, report.scenario_notes, "  ",
             [&out](const std::string& n) { out << json_string(n); });
  out << ",\n  \"failed_datasets\": " << report.failed_datasets() << ",\n  \"datasets\": ";
  json_array(out, report.datasets, "  ", [&out](const DatasetResult& d) {
    out << "{\"path\": " << json_string(d.path) << ", \"passed\": " << json_bool(d.passed)
        << ", \"problem\": " << (d.problem.empty() ? std::string("null") : json_string(d.problem))
        << ", \"columns\": " << d.columns << ", \"samples\": " << d.samples
        << ", \"failing_samples\": " << d.failing_samples
        << ", \"nonfinite_mismatches\": " << d.nonfinite_mismatches
        << ", \"uncovered_samples\": " << d.uncovered_samples
        << ", \"max_difference\": " << json_number(d.max_difference) << ", \"first_failure_time\": "
        << (d.first_failure_time ? json_number(*d.first_failure_time) : std::string("null"))
        << ", \"worst\": ";
    if (d.worst) {
      out << "{\"excess\": " << json_number(d.worst->excess)
          << ", \"reference\": " << json_number(d.worst->reference)
          << ", \"candidate\": " << json_number(d.worst->candidate)
          << ", \"time\": " << json_number(d.worst->time) << ", \"row\": " << d.worst->row
          << ", \"column\": " << d.worst->column << "}";
    } else {
      out << "null";
    }
    out << ", \"tolerance\": {\"atol\": " << json_number(d.tolerance.absolute)
        << ", \"rtol\": " << json_number(d.tolerance.relative)
        << ", \"time_tolerance\": " << json_number(d.tolerance.time)
        << ", \"from\": " << json_string(d.tolerance_from) << "}}";
  });
  out << ",\n  \"candidate_only\": ";
  json_array(out, report.candidate_only, "  ",
             [&out](const std::string& p) { out << json_string(p); });
  out << ",\n  \"unused_rules\": ";
  json_array(out, report.unused_rules, "  ", [&out](const UnusedRule& r) {
    out << "{\"pattern\": " << json_string(r.pattern) << ", \"origin\": " << json_string(r.origin)
        << "}";
  });
  out << "\n}\n";
}

namespace {

// Display width of UTF-8 text (code points; the labels hold Greek letters only).
std::size_t display_width(const std::string& text) {
  std::size_t n = 0;
  for (const char ch : text) n += (static_cast<unsigned char>(ch) & 0xC0) != 0x80 ? 1 : 0;
  return n;
}

std::string pad(std::string text, std::size_t width, bool right) {
  const std::size_t w = display_width(text);
  if (w >= width) return text;
  const std::string fill(width - w, ' ');
  return right ? fill + text : text + fill;
}

}  // namespace

void write_summary_text(std::ostream& out, const std::vector<SummaryRow>& rows) {
  constexpr std::size_t kLabel = 44, kValue = 13, kChange = 11, kRelative = 9;
  auto line = [&](const std::string& label, const std::string& r, const std::string& c,
                  const std::string& d, const std::string& rel) {
    std::string text = pad(label, kLabel, false) + " " + pad(r, kValue, true) + " " +
                       pad(c, kValue, true) + " " + pad(d, kChange, true) + " " +
                       pad(rel, kRelative, true);
    while (!text.empty() && text.back() == ' ') text.pop_back();
    out << text << '\n';
  };
  out << "summary metrics (not judged by the tolerances):\n";
  line("metric [units]", "reference", "candidate", "change", "relative");
  for (const SummaryRow& row : rows) {
    std::string label = row.label;
    // Units that fit: the mixed θd units of the paper's arm are in docs/hdf5-format.md.
    if (!row.units.empty() && row.units != "1" &&
        display_width(label) + row.units.size() + 3 <= kLabel) {
      label += " [" + row.units + "]";
    }
    const std::string r = row.reference ? number(*row.reference) : "-";
    const std::string c = row.candidate ? number(*row.candidate) : "-";
    std::string d = "-", rel = "-";
    if (row.reference && row.candidate) {
      const double change = *row.candidate - *row.reference;
      d = number(change, 4);
      if (std::isfinite(change) && *row.reference != 0.0 && std::isfinite(*row.reference)) {
        char buffer[32];
        std::snprintf(buffer, sizeof buffer, "%+.3g%%", 100.0 * change / std::abs(*row.reference));
        rel = buffer;
      }
    }
    line(label, r, c, d, rel);
  }
}

}  // namespace aic::compare
