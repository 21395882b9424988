#pragma once
// What a run's trace holds, as plain data (no Eigen, no file format), so that io writes these
// very structs: the channels (docs/hdf5-format.md), their labelled column axes, the /summary
// metrics, and the version of the trace format the channels make (the runner writes it as the
// root attribute `format_version`, aic-compare refuses any other). simulation/trace.hpp says
// which channels a run has and fills their rows.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace aic::simulation {

// Version 2 adds the /sensor/ channels of a sampled controller's runs, version 3 the
// /contact/inside flag, version 4 the /arm/joint_origins, version 5 the verdict (the root
// attribute `verdict` and the /summary datasets verdict_*); traces of versions 1 to 4
// (which lack only those) are read too.
inline constexpr std::int64_t kTraceFormatVersion = 5;
inline constexpr std::int64_t kOldestTraceFormatVersion = 1;

// One dataset of the trace, e.g. {"/joint/position", 2, true, "rad", "joint position q"}.
struct Channel {
  std::string path;           // absolute dataset path; intermediate groups are created
  std::size_t columns = 1;    // values per row
  bool vector_valued = true;  // true: N×columns dataset; false: 1-D dataset of N (columns == 1)
  std::string units;
  std::string description;
};

// A labelled column axis of one channel: the string dataset `<channel's group>/<dimension>`
// holds `labels` (one per column) and is attached to the channel's axis 1 as an HDF5 dimension
// scale, e.g. {"/error/impedance", "task_axis", {"x1", "x2"}}, so that netCDF readers show the
// labels as a coordinate. Channels of one group that name the same dimension share the dataset
// (their labels must be the same).
struct ColumnAxis {
  std::string channel;
  std::string dimension;
  std::vector<std::string> labels;
};

// One metric of the run's summary, the dataset /summary/<name>: shape () when scalar
// (values.size() == 1), else (k).
struct Metric {
  std::string name;
  std::vector<double> values;
  bool scalar = true;
  std::string units;
  std::string description;
};

}  // namespace aic::simulation
