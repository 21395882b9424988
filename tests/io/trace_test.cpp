#include <H5Cpp.h>
#include <H5DSpublic.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "aic/io/trace.hpp"

namespace aic::io {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test under the build tree.
fs::path fresh_folder(const std::string& name) {
  const fs::path folder = fs::path(AIC_TEST_OUTPUT_DIR) / "trace_test" / name;
  fs::remove_all(folder);
  fs::create_directories(folder);
  return folder;
}

std::vector<ChannelSpec> test_channels() {
  return {{"/time", 1, false, "s", "time t"},
          {"/joint/position", 2, true, "rad", "joint position q"},
          {"/estimate/dynamic", 5, true, "(mixed)", "dynamic estimate"}};
}

// Row i of the test trace: time i/10, then recognisable values per channel.
std::vector<double> test_row(std::size_t i) {
  const double t = static_cast<double>(i) / 10.0;
  return {t, 100.0 + t, 200.0 + t, 1.0 * t, 2.0 * t, 3.0 * t, 4.0 * t, 5.0 * t};
}

std::string string_attribute(const H5::H5Object& object, const std::string& name) {
  H5::Attribute a = object.openAttribute(name);
  std::string value;
  a.read(a.getStrType(), value);
  return value;
}

std::vector<hsize_t> shape_of(const H5::DataSet& d) {
  H5::DataSpace space = d.getSpace();
  std::vector<hsize_t> dims(static_cast<std::size_t>(space.getSimpleExtentNdims()));
  if (!dims.empty()) space.getSimpleExtentDims(dims.data());
  return dims;
}

std::vector<double> values_of(const H5::DataSet& d) {
  std::vector<double> v(static_cast<std::size_t>(d.getSpace().getSimpleExtentNpoints()));
  if (!v.empty()) d.read(v.data(), H5::PredType::NATIVE_DOUBLE);
  return v;
}

void write_rows(TraceWriter& writer, std::size_t rows) {
  for (std::size_t i = 0; i < rows; ++i) {
    const std::vector<double> row = test_row(i);
    if (i % 2 == 0) {
      writer.append(row);
    } else {
      std::span<double> slot = writer.next_row();
      std::copy(row.begin(), row.end(), slot.begin());
    }
  }
}

void check_rows(const fs::path& file, std::size_t rows) {
  H5::H5File f(file.string(), H5F_ACC_RDONLY);
  H5::DataSet time = f.openDataSet("/time");
  H5::DataSet position = f.openDataSet("/joint/position");
  H5::DataSet dynamic = f.openDataSet("/estimate/dynamic");
  ASSERT_EQ(shape_of(time), (std::vector<hsize_t>{rows}));
  ASSERT_EQ(shape_of(position), (std::vector<hsize_t>{rows, 2}));
  ASSERT_EQ(shape_of(dynamic), (std::vector<hsize_t>{rows, 5}));
  const auto t = values_of(time);
  const auto q = values_of(position);
  const auto d = values_of(dynamic);
  for (std::size_t i = 0; i < rows; ++i) {
    const std::vector<double> row = test_row(i);
    EXPECT_EQ(t[i], row[0]) << i;
    EXPECT_EQ(q[2 * i], row[1]) << i;
    EXPECT_EQ(q[2 * i + 1], row[2]) << i;
    for (std::size_t k = 0; k < 5; ++k) EXPECT_EQ(d[5 * i + k], row[3 + k]) << i << " " << k;
  }
}

TEST(TraceWriter, WritesEveryDatasetWithShapeValuesAndAttributes) {
  const fs::path file = fresh_folder("basic") / "run.h5";
  {
    TraceWriter writer(file, test_channels(), WriterOptions{16, 4});
    EXPECT_EQ(writer.row_size(), 8u);
    write_rows(writer, 5);
    EXPECT_EQ(writer.rows(), 5u);
    writer.close("completed", "");
  }
  check_rows(file, 5);
  H5::H5File f(file.string(), H5F_ACC_RDONLY);
  H5::DataSet position = f.openDataSet("/joint/position");
  EXPECT_EQ(string_attribute(position, "units"), "rad");
  EXPECT_EQ(string_attribute(position, "description"), "joint position q");
  EXPECT_EQ(string_attribute(f.openDataSet("/time"), "units"), "s");
  // Chunked along time, extendible, deflate-compressed.
  H5::DSetCreatPropList properties = position.getCreatePlist();
  ASSERT_EQ(properties.getLayout(), H5D_CHUNKED);
  hsize_t chunk[2] = {0, 0};
  properties.getChunk(2, chunk);
  EXPECT_EQ(chunk[0], 16u);
  EXPECT_EQ(chunk[1], 2u);
  // Byte shuffle, then deflate at the requested level.
  std::vector<H5Z_filter_t> filters;
  unsigned deflate_level = 0;
  for (int k = 0; k < properties.getNfilters(); ++k) {
    unsigned flags = 0;
    std::size_t elements = 4;
    unsigned values[4] = {0, 0, 0, 0};
    char filter_name[64];
    unsigned config = 0;
    filters.push_back(
        properties.getFilter(k, flags, elements, values, sizeof filter_name, filter_name, config));
    if (filters.back() == H5Z_FILTER_DEFLATE) deflate_level = values[0];
  }
  EXPECT_EQ(filters, (std::vector<H5Z_filter_t>{H5Z_FILTER_SHUFFLE, H5Z_FILTER_DEFLATE}));
  EXPECT_EQ(deflate_level, 4u);
  hsize_t max_dims[2] = {0, 0};
  hsize_t dims[2] = {0, 0};
  position.getSpace().getSimpleExtentDims(dims, max_dims);
  EXPECT_EQ(max_dims[0], H5S_UNLIMITED);
  EXPECT_EQ(position.getDataType(), H5::PredType::IEEE_F64LE);
}

TEST(TraceWriter, CompressionZeroWritesWithoutFilters) {
  const fs::path file = fresh_folder("uncompressed") / "run.h5";
  TraceWriter writer(file, test_channels(), WriterOptions{8, 0});
  write_rows(writer, 3);
  writer.close("completed", "");
  H5::H5File f(file.string(), H5F_ACC_RDONLY);
  EXPECT_EQ(f.openDataSet("/joint/position").getCreatePlist().getNfilters(), 0);
  check_rows(file, 3);
}

// Uncompressed datasets are written as whole chunks (H5Dwrite_chunk), compressed ones through
// HDF5's chunk cache: both give the same datasets, at the edges of a chunk and of a write of 2
// chunks of 4 rows (the direct writes' extent grows by 8 rows, and is set to the rows written
// when the last chunk is): shorter than a chunk, a chunk less one row, exactly one chunk, one row
// more, exactly one write, one row more (the extent grows from 8 to 9), a last chunk that is full
// (to 12), one that is the second of its write (it shrinks from 16 to 13), exactly two writes,
// several writes with a partial last chunk.
// Each is written on the caller's thread and on the writer's own (WriterOptions::background),
// with the same datasets.
TEST(TraceWriter, DirectChunkWritesGiveTheSameDatasetsAsTheChunkCache) {
  for (std::size_t rows : {1, 3, 4, 5, 8, 9, 12, 13, 16, 19}) {
    const fs::path folder = fresh_folder("direct_chunks" + std::to_string(rows));
    for (int level : {0, 1}) {
      for (bool background : {false, true}) {
        TraceWriter writer(
            folder / ("level" + std::to_string(level) + (background ? "_thread" : "") + ".h5"),
            test_channels(), WriterOptions{4, level, 2, 0, background});
        write_rows(writer, rows);
        writer.close("completed", "");
        check_rows(writer.final_path(), rows);
      }
    }
    H5::H5File direct((folder / "level0.h5").string(), H5F_ACC_RDONLY);
    for (const char* other : {"level1.h5", "level0_thread.h5", "level1_thread.h5"}) {
      H5::H5File cached((folder / other).string(), H5F_ACC_RDONLY);
      for (const char* path : {"/time", "/joint/position", "/estimate/dynamic"}) {
        EXPECT_EQ(shape_of(direct.openDataSet(path)), shape_of(cached.openDataSet(path)))
            << other << " " << path;
        EXPECT_EQ(values_of(direct.openDataSet(path)), values_of(cached.openDataSet(path)))
            << rows << " rows, " << other << " " << path;
      }
    }
    // The file's chunks hold the rows in row-major order; the rows of the last chunk beyond the
    // extent are zeros.
    const H5::DataSet dynamic = direct.openDataSet("/estimate/dynamic");
    const std::size_t chunks = (rows + 3) / 4;
    for (std::size_t k = 0; k < chunks; ++k) {
      const hsize_t offset[2] = {4 * k, 0};
      std::vector<double> chunk(4 * 5, -1.0);
      uint32_t filters = 1;
      ASSERT_GE(H5Dread_chunk(dynamic.getId(), H5P_DEFAULT, offset, &filters, chunk.data()), 0);
      EXPECT_EQ(filters, 0u);
      for (std::size_t r = 0; r < 4; ++r) {
        const std::size_t row = 4 * k + r;
        for (std::size_t c = 0; c < 5; ++c) {
          EXPECT_EQ(chunk[5 * r + c], row < rows ? test_row(row)[3 + c] : 0.0)
              << rows << " rows, row " << row << " column " << c;
        }
      }
    }
  }
}

TEST(TraceWriter, RootAttributesAndStatusAreWritten) {
  const fs::path file = fresh_folder("attributes") / "run.h5";
  TraceWriter writer(file, test_channels(), {});
  writer.set_attribute("format", std::string("aic-trace"));
  writer.set_attribute("format_version", std::int64_t{1});
  writer.set_attribute("scenario", std::string("arm:\n  model: planar2r\n"));
  writer.set_attribute("scenario", std::string("replaced: ü"));
  write_rows(writer, 2);
  writer.close("diverged", "q̇ not finite at t = 0.1 s");
  H5::H5File f(file.string(), H5F_ACC_RDONLY);
  EXPECT_EQ(string_attribute(f, "format"), "aic-trace");
  EXPECT_EQ(string_attribute(f, "scenario"), "replaced: ü");
  EXPECT_EQ(string_attribute(f, "status"), "diverged");
  EXPECT_EQ(string_attribute(f, "status_message"), "q̇ not finite at t = 0.1 s");
  H5::Attribute version = f.openAttribute("format_version");
  EXPECT_EQ(version.getTypeClass(), H5T_INTEGER);
  std::int64_t v = 0;
  version.read(H5::PredType::NATIVE_INT64, &v);
  EXPECT_EQ(v, 1);
}

TEST(TraceWriter, SummaryEntriesHaveScalarOrVectorShape) {
  const fs::path file = fresh_folder("summary") / "run.h5";
  TraceWriter writer(file, test_channels(), {});
  write_rows(writer, 1);
  writer.write_summary({{"rms_tracking_error", {0.25}, true, "m", "sqrt(mean |x~|^2)"},
                        {"final_kinematic_estimate", {0.45, 0.46}, false, "m", "theta_k"},
                        {"max_contact_force", {std::nan("")}, true, "N", "not in contact"}});
  writer.close("completed", "");
  H5::H5File f(file.string(), H5F_ACC_RDONLY);
  H5::DataSet rms = f.openDataSet("/summary/rms_tracking_error");
  EXPECT_EQ(rms.getSpace().getSimpleExtentNdims(), 0);
  EXPECT_EQ(values_of(rms), (std::vector<double>{0.25}));
  EXPECT_EQ(string_attribute(rms, "units"), "m");
  EXPECT_EQ(string_attribute(rms, "description"), "sqrt(mean |x~|^2)");
  H5::DataSet estimate = f.openDataSet("/summary/final_kinematic_estimate");
  EXPECT_EQ(shape_of(estimate), (std::vector<hsize_t>{2}));
  EXPECT_EQ(values_of(estimate), (std::vector<double>{0.45, 0.46}));
  EXPECT_TRUE(std::isnan(values_of(f.openDataSet("/summary/max_contact_force"))[0]));
}

// A summary-only file (output.content: summary): no channels, only root attributes and /summary.
TEST(TraceWriter, WithoutChannelsWritesOnlyAttributesAndSummary) {
  const fs::path file = fresh_folder("no_channels") / "run.h5";
  TraceWriter writer(file, {}, {});
  EXPECT_EQ(writer.row_size(), 0u);
  writer.set_attribute("format", std::string("aic-trace"));
  writer.write_summary({{"rms_tracking_error", {0.25}, true, "m", "sqrt(mean |x~|^2)"}});
  writer.close("completed", "");
  const TraceFile f(file);
  EXPECT_EQ(f.datasets(), std::vector<std::string>{"/summary/rms_tracking_error"});
  EXPECT_EQ(f.attribute("format"), "aic-trace");
  EXPECT_EQ(f.attribute("status"), "completed");
}

TEST(TraceWriter, BadSummaryEntriesAreRejected) {
  const fs::path file = fresh_folder("bad_summary") / "run.h5";
  TraceWriter writer(file, test_channels(), {});
  EXPECT_THROW(writer.write_summary({{"x", {1.0, 2.0}, true, "", ""}}), IoError);
  EXPECT_THROW(writer.write_summary({{"a/b", {1.0}, true, "", ""}}), IoError);
  writer.write_summary({{"x", {1.0}, true, "", ""}});
  EXPECT_THROW(writer.write_summary({{"x", {1.0}, true, "", ""}}), IoError);
  // Twice in the call that creates /summary.
  const fs::path other = fresh_folder("bad_summary_once") / "run.h5";
  TraceWriter once(other, test_channels(), {});
  try {
    once.write_summary({{"y", {1.0}, true, "", ""}, {"y", {2.0}, true, "", ""}});
    ADD_FAILURE() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()),
              "trace '" + other.string() + "': summary entry 'y' written twice");
  }
}

// The vector entries of /summary get a labelled axis, a dimension scale in /summary that entries
// of the same dimension share, so that netCDF readers (xarray) open the group; the reader of
// traces leaves the scales out, as it leaves out the groups' column labels.
TEST(TraceWriter, SummaryVectorsGetLabelledAxesSharedByDimension) {
  const fs::path file = fresh_folder("summary_axes") / "run.h5";
  TraceWriter writer(file, test_channels(), {});
  write_rows(writer, 1);
  writer.write_summary(
      {{"final_kinematic_estimate", {0.45, 0.46}, false, "m", "theta_k"},
       {"kinematic_estimate_error", {1e-3, 2e-3}, false, "m", "error"},
       {"max_torque", {10.0, 2.0, 1.0}, false, "N m", "per joint"},
       {"steps", {100.0}, true, "1", "steps"}},
      {{"/summary/final_kinematic_estimate", "kinematic_parameter", {"theta_k1", "theta_k2"}},
       {"/summary/kinematic_estimate_error", "kinematic_parameter", {"theta_k1", "theta_k2"}},
       {"/summary/max_torque", "joint", {"q1", "q2", "q3"}}});
  writer.close("completed", "");
  {
    H5::H5File f(file.string(), H5F_ACC_RDONLY);
    const H5::DataSet scale = f.openDataSet("/summary/kinematic_parameter");
    EXPECT_GT(H5DSis_scale(scale.getId()), 0);
    for (const char* name :
         {"/summary/final_kinematic_estimate", "/summary/kinematic_estimate_error"}) {
      EXPECT_GT(H5DSis_attached(f.openDataSet(name).getId(), scale.getId(), 0), 0) << name;
    }
    EXPECT_EQ(H5DSget_num_scales(f.openDataSet("/summary/max_torque").getId(), 0), 1);
    EXPECT_EQ(H5DSget_num_scales(f.openDataSet("/summary/steps").getId(), 0), -1);  // scalar
  }
  const TraceFile reader(file);
  const auto names = reader.datasets();
  EXPECT_EQ(std::count(names.begin(), names.end(), "/summary/joint"), 0);
  EXPECT_EQ(std::count(names.begin(), names.end(), "/summary/kinematic_parameter"), 0);
  EXPECT_EQ(std::count(names.begin(), names.end(), "/summary/max_torque"), 1);
}

TEST(TraceWriter, SummaryAxesThatDoNotFitAreRejectedBeforeAnythingIsWritten) {
  const std::vector<SummaryEntry> entries{{"estimate", {0.45, 0.46}, false, "m", ""},
                                          {"other", {1.0, 2.0}, false, "m", ""},
                                          {"steps", {100.0}, true, "1", ""}};
  const auto rejected = [&entries](const std::vector<ColumnAxis>& axes) {
    const fs::path file = fresh_folder("summary_axes_bad") / "run.h5";
    TraceWriter writer(file, test_channels(), {});
    try {
      writer.write_summary(entries, axes);
    } catch (const IoError& e) {
      // Nothing was written: the same entries go in afterwards without the bad axes.
      writer.write_summary(entries);
      return std::string(e.what()).substr(file.string().size() + 10);
    }
    return std::string("no error");
  };
  // One label short, one too many, and just right (below).
  EXPECT_EQ(rejected({{"/summary/estimate", "p", {"a"}}}),
            "summary dimension 'p' of '/summary/estimate': 1 labels for 2 values");
  EXPECT_EQ(rejected({{"/summary/estimate", "p", {"a", "b", "c"}}}),
            "summary dimension 'p' of '/summary/estimate': 3 labels for 2 values");
  EXPECT_EQ(rejected({{"/summary/steps", "p", {"a"}}}),
            "summary dimension 'p' of '/summary/steps': no vector summary entry");
  EXPECT_EQ(rejected({{"/summary/missing", "p", {"a", "b"}}}),
            "summary dimension 'p' of '/summary/missing': no vector summary entry");
  EXPECT_EQ(rejected({{"/summary/estimate", "other", {"a", "b"}}}),
            "summary dimension 'other' of '/summary/estimate': the name of a summary entry");
  EXPECT_EQ(rejected({{"/summary/estimate", "a/b", {"a", "b"}}}),
            "summary dimension 'a/b' of '/summary/estimate': not a valid name");
  EXPECT_EQ(rejected({{"/summary/estimate", "p", {"a", "b"}}, {"/summary/other", "p", {"a", "c"}}}),
            "summary dimension 'p' of '/summary/other': other labels than another entry's of "
            "that dimension");
  EXPECT_EQ(rejected({{"/summary/estimate", "p", {"a", "b"}}, {"/summary/other", "p", {"a", "b"}}}),
            "no error");
}

TEST(TraceWriter, TemporaryFileIsRenamedOnClose) {
  const fs::path file = fresh_folder("rename") / "run.h5";
  TraceWriter writer(file, test_channels(), {});
  const fs::path temporary = writer.temporary_path();
  EXPECT_EQ(temporary, temporary_path_for(file));
  // `<final>.tmp-<pid>.<tid>@<host>`, on the main thread too (its tid is the pid).
  const std::string prefix =
      file.string() + ".tmp-" + std::to_string(::getpid()) + "." + std::to_string(::gettid()) + "@";
  EXPECT_EQ(temporary.string().substr(0, prefix.size()), prefix);
  EXPECT_GT(temporary.string().size(), prefix.size());  // the host name follows
  EXPECT_EQ(temporary.string().find('@', prefix.size()), std::string::npos);
  // Another thread of the process has another name: its own thread id.
  fs::path other;
  std::thread([&] { other = temporary_path_for(file); }).join();
  EXPECT_NE(other, temporary);
  EXPECT_EQ(other.string().substr(other.string().find('@')),
            temporary.string().substr(temporary.string().find('@')));
  EXPECT_TRUE(fs::exists(temporary));
  EXPECT_FALSE(fs::exists(file));
  write_rows(writer, 3);
  writer.close("completed", "");
  EXPECT_FALSE(fs::exists(temporary));
  EXPECT_TRUE(fs::exists(file));
  EXPECT_THROW(writer.next_row(), IoError);
}

TEST(TraceWriter, DestructorWithoutCloseLeavesNoFileBehind) {
  const fs::path folder = fresh_folder("abandoned");
  const fs::path file = folder / "run.h5";
  for (bool background : {false, true}) {
    {
      TraceWriter writer(file, test_channels(), WriterOptions{4, 4, 8, 0, background});
      write_rows(writer, 10);
    }
    {  // uncompressed, rows handed to the writing thread while the writer is destroyed
      TraceWriter writer(file, test_channels(), WriterOptions{4, 0, 2, 0, background});
      write_rows(writer, 10);
    }
    EXPECT_FALSE(fs::exists(file));
    EXPECT_TRUE(fs::is_empty(folder));
  }
}

TEST(TraceWriter, MissingFolderIsAnErrorAndCreatesNothing) {
  const fs::path folder = fresh_folder("missing");
  const fs::path file = folder / "absent" / "run.h5";
  try {
    TraceWriter writer(file, test_channels(), {});
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write trace '" + file.string() + "': folder '" +
                                         (folder / "absent").string() + "' does not exist");
  }
  EXPECT_TRUE(fs::is_empty(folder));
}

TEST(TraceWriter, ParentThatIsAFileIsAnError) {
  const fs::path folder = fresh_folder("not_a_folder");
  std::ofstream(folder / "plain") << "x";
  const fs::path file = folder / "plain" / "run.h5";
  try {
    TraceWriter writer(file, test_channels(), {});
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write trace '" + file.string() + "': '" +
                                         (folder / "plain").string() + "' is not a folder");
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(folder), fs::directory_iterator()), 1);
}

TEST(TraceWriter, HdfFailureIsAWriteErrorNamingTheFileAndLeavesOtherFilesAlone) {
  const fs::path folder = fresh_folder("hdf5_failure");
  const fs::path file = folder / "run.h5";
  // Something else already occupies the temporary name: the library cannot create the file.
  const fs::path temporary = temporary_path_for(file);
  fs::create_directory(temporary);
  try {
    TraceWriter writer(file, test_channels(), {});
    FAIL() << "no error";
  } catch (const WriteError& e) {
    EXPECT_EQ(std::string(e.what()),
              "cannot write trace '" + file.string() + "': is a directory (creating the file)");
    EXPECT_EQ(e.error_number(), EISDIR);
  }
  EXPECT_TRUE(fs::is_directory(temporary));
  EXPECT_FALSE(fs::exists(file));
}

TEST(TraceWriter, OutputPathThatIsAFolderIsAnErrorBeforeAnythingIsCreated) {
  const fs::path folder = fresh_folder("output_is_folder");
  const fs::path file = folder / "run.h5";
  fs::create_directory(file);
  try {
    TraceWriter writer(file, test_channels(), {});
    FAIL() << "no error";
  } catch (const OutputPathError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write trace '" + file.string() + "': it is a folder");
  }
  EXPECT_EQ(std::distance(fs::directory_iterator(folder), fs::directory_iterator()), 1);
  EXPECT_TRUE(fs::is_empty(file));
}

// The pid of a process that has ended (its parent has reaped it).
pid_t ended_process() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  int status = 0;
  ::waitpid(pid, &status, 0);
  return pid;
}

TEST(TraceWriter, AbandonedTemporariesOfEndedProcessesOnThisHostAreRemovedAndNoOthers) {
  const fs::path folder = fresh_folder("abandoned_temporaries");
  const fs::path file = folder / "run.h5";
  const std::string own = temporary_path_for(file).filename().string();
  const std::string host = own.substr(own.find('@') + 1);
  const std::string dead = std::to_string(ended_process());
  const std::string live = "1";  // init runs as long as the machine does
  // The agreed form and the three older ones.
  const std::vector<std::string> removed = {"run.h5.tmp-" + dead + ".4242@" + host,
                                            "run.h5.tmp-" + dead + "@" + host,
                                            "run.h5.tmp-" + dead + ".4242", "run.h5.tmp-" + dead};
  const std::vector<std::string> kept = {"run.h5.tmp-" + live + "@" + host,
                                         "run.h5.tmp-" + live,
                                         "run.h5.tmp-" + live + ".4242",
                                         "run.h5.tmp-" + dead + ".4242@another-host",
                                         "run.h5.tmp-" + dead + ".4242x",
                                         "run.h5.tmp-" + dead + ".",
                                         "run.h5.tmp-" + live + ".4242@" + host,
                                         "run.h5.tmp-" + dead + ".4242x@" + host,
                                         "run.h5.tmp-" + dead + ".@" + host,
                                         "run.h5.tmp-" + dead + "@another-host",
                                         "other.h5.tmp-" + dead + "@" + host,
                                         "run.h5.tmp-" + dead + "x",
                                         "run.h5.tmp-",
                                         "run.h5"};
  for (const auto& name : removed) std::ofstream(folder / name) << "x";
  for (const auto& name : kept) std::ofstream(folder / name) << "x";
  fs::create_directory(folder / ("run.h5.tmp-" + dead + "@" + host + ".d"));

  std::vector<std::string> gone;
  for (const auto& p : remove_abandoned_temporaries(file)) gone.push_back(p.filename().string());
  std::sort(gone.begin(), gone.end());
  std::vector<std::string> expected = removed;
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(gone, expected);
  for (const auto& name : kept) EXPECT_TRUE(fs::exists(folder / name)) << name;
  for (const auto& name : removed) EXPECT_FALSE(fs::exists(folder / name)) << name;

  // A writer does the same before it creates its own file.
  std::ofstream(folder / removed[0]) << "x";
  TraceWriter writer(file, test_channels(), {});
  EXPECT_FALSE(fs::exists(folder / removed[0]));
  for (const auto& name : kept) EXPECT_TRUE(fs::exists(folder / name)) << name;
}

// aic-batch's log.txt and result.json go through the same protocol as a trace.
TEST(WriteAtomically, ReplacesTheFileThroughATemporaryAndRemovesAbandonedOnes) {
  const fs::path folder = fresh_folder("write_atomically");
  const fs::path file = folder / "result.json";
  const std::string own = temporary_path_for(file).filename().string();
  const std::string host = own.substr(own.find('@') + 1);
  const std::string abandoned = "result.json.tmp-" + std::to_string(ended_process()) + ".7@" + host;
  const std::string live = "result.json.tmp-1.7@" + host;
  std::ofstream(folder / abandoned) << "x";
  std::ofstream(folder / live) << "x";
  std::ofstream(file) << "old";
  ASSERT_EQ(write_atomically(file, "{\"status\": \"completed\"}\n"), 0);
  std::ifstream in(file);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "{\"status\": \"completed\"}\n");
  EXPECT_FALSE(fs::exists(folder / abandoned));
  EXPECT_TRUE(fs::exists(folder / live));
  EXPECT_FALSE(fs::exists(folder / own));
  // A folder that is gone: the operating system's error, nothing written.
  EXPECT_EQ(write_atomically(folder / "gone" / "result.json", "x"), ENOENT);
  EXPECT_FALSE(fs::exists(folder / "gone"));
}

// Lowers the file-size limit of this process for one scope, with SIGXFSZ ignored so that a
// write past the limit fails with EFBIG.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    ::getrlimit(RLIMIT_FSIZE, &saved_);
    previous_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit lowered = saved_;
    lowered.rlim_cur = bytes;
    ::setrlimit(RLIMIT_FSIZE, &lowered);
  }
  ~FileSizeLimit() {
    ::setrlimit(RLIMIT_FSIZE, &saved_);
    std::signal(SIGXFSZ, previous_);
  }

 private:
  rlimit saved_{};
  void (*previous_)(int) = nullptr;
};

TEST(TraceWriter, FailedWriteIsAWriteErrorWithTheReasonAndLeavesTheOldFileUntouched) {
  const fs::path folder = fresh_folder("file_size_limit");
  const fs::path file = folder / "run.h5";
  std::ofstream(file) << "the previous trace";
  // On the writer's own thread the failure is met there and rethrown at the caller's next
  // operation: a row, the summary or the close.
  for (bool background : {false, true}) {
    for (std::size_t rows : {20000, 300}) {
      TraceWriter writer(file, test_channels(), WriterOptions{64, 0, 8, 0, background});
      FileSizeLimit limit(rows == 20000 ? 32 * 1024 : 4 * 1024);
      try {
        write_rows(writer, rows);
        writer.write_summary({{"x", {1.0}, true, "", ""}});
        writer.close("completed", "");
        ADD_FAILURE() << "no error";
      } catch (const WriteError& e) {
        const std::string prefix = "cannot write trace '" + file.string() + "': file too large (";
        EXPECT_EQ(std::string(e.what()).substr(0, prefix.size()), prefix)
            << e.what() << (background ? " (background)" : "");
        EXPECT_EQ(e.error_number(), EFBIG);
      }
      EXPECT_TRUE(writer.closed());
      EXPECT_FALSE(fs::exists(writer.temporary_path()));
      // Once failed, the writer says so again, not that it was closed.
      if (background) {
        EXPECT_THROW(writer.next_row(), WriteError);
      }
    }
  }
  EXPECT_FALSE(hdf5_left_damaged());
  EXPECT_EQ(std::distance(fs::directory_iterator(folder), fs::directory_iterator()), 1);
  std::ifstream in(file);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "the previous trace");
}

TEST(TraceWriter, UnwritableFolderIsAnErrorAndCreatesNothing) {
  if (::geteuid() == 0) GTEST_SKIP() << "permissions do not bind the super-user";
  const fs::path folder = fresh_folder("read_only");
  fs::permissions(folder, fs::perms::owner_read | fs::perms::owner_exec);
  const fs::path file = folder / "run.h5";
  try {
    TraceWriter writer(file, test_channels(), {});
    ADD_FAILURE() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), "cannot write trace '" + file.string() + "': folder '" +
                                         folder.string() + "' is not writable: permission denied");
  }
  fs::permissions(folder, fs::perms::owner_all);
  EXPECT_TRUE(fs::is_empty(folder));
}

TEST(TraceWriter, RowsAcrossSeveralChunksAreAllWritten) {
  for (int level : {0, 4}) {
    const fs::path file = fresh_folder("chunks" + std::to_string(level)) / "run.h5";
    TraceWriter writer(file, test_channels(), WriterOptions{4, level});
    write_rows(writer, 11);  // two full chunks and a partial one
    writer.close("interrupted", "signal 2 at t = 1 s");
    check_rows(file, 11);
  }
}

TEST(TraceWriter, RowBufferIsAllocatedOnce) {
  const fs::path file = fresh_folder("buffer") / "run.h5";
  TraceWriter writer(file, test_channels(), WriterOptions{3, 0, 1, 0});
  const double* first = writer.next_row().data();
  writer.next_row();
  writer.next_row();
  EXPECT_EQ(writer.next_row().data(), first);  // after a flush the same memory is reused
  writer.close("completed", "");
}

// On the writer's own thread: the caller fills one buffer while the thread writes the other,
// two buffers allocated once; every row is in the file, in order.
TEST(TraceWriter, WritingThreadAlternatesTwoBuffers) {
  const fs::path file = fresh_folder("buffer_thread") / "run.h5";
  {
    TraceWriter writer(file, test_channels(), WriterOptions{3, 0, 1, 0, true});
    const double* first = writer.next_row().data();
    writer.next_row();
    writer.next_row();
    const double* second = writer.next_row().data();
    EXPECT_NE(second, first);
    writer.next_row();
    writer.next_row();
    EXPECT_EQ(writer.next_row().data(), first);
    writer.next_row();
    writer.next_row();
    EXPECT_EQ(writer.next_row().data(), second);
    writer.close("completed", "");
  }
  TraceWriter writer(file, test_channels(), WriterOptions{3, 0, 2, 0, true});
  write_rows(writer, 100);
  writer.close("completed", "");
  check_rows(file, 100);
}

// Two chunks a write. Uncompressed, the buffer holds one chunk (3 rows), written as soon as it is
// full and then reused, and the datasets are flushed every two chunks; compressed, it holds both
// chunks (6 rows), written at once. Either way the file holds every row in order, in chunks of 3.
TEST(TraceWriter, SeveralChunksAWriteKeepEveryRowInOrder) {
  for (const int level : {0, 1}) {
    const std::size_t buffered = level == 0 ? 3 : 6;
    const fs::path file = fresh_folder("buffer2_" + std::to_string(level)) / "run.h5";
    {
      TraceWriter writer(file, test_channels(), WriterOptions{3, level, 2, 0});
      const double* first = writer.next_row().data();
      for (std::size_t i = 1; i < buffered; ++i)
        EXPECT_NE(writer.next_row().data(), first) << "level " << level;
      EXPECT_EQ(writer.next_row().data(), first) << "level " << level;
      writer.close("completed", "");
    }
    TraceWriter writer(file, test_channels(), WriterOptions{3, level, 2, 0});
    write_rows(writer, 11);
    writer.close("completed", "");
    check_rows(file, 11);
  }
}

TEST(TraceWriter, RowOfTheWrongSizeIsRejected) {
  const fs::path file = fresh_folder("row_size") / "run.h5";
  TraceWriter writer(file, test_channels(), {});
  const std::vector<double> short_row(7, 0.0);
  try {
    writer.append(short_row);
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), "trace '" + file.string() + "': a row has 8 values, got 7");
  }
}

TEST(TraceWriter, InvalidChannelDeclarationsAreRejectedBeforeAnyFileExists) {
  const fs::path folder = fresh_folder("channels");
  const fs::path file = folder / "run.h5";
  auto expect_rejected = [&](std::vector<ChannelSpec> channels, const std::string& message) {
    try {
      TraceWriter writer(file, std::move(channels), {});
      ADD_FAILURE() << "no error for " << message;
    } catch (const IoError& e) {
      EXPECT_EQ(std::string(e.what()), "trace '" + file.string() + "': " + message);
    }
  };
  expect_rejected({{"/a", 1, false, "", ""}, {"/a", 1, false, "", ""}},
                  "channel '/a': declared twice");
  expect_rejected({{"a", 1, false, "", ""}},
                  "channel 'a': path must be absolute, like /group/name");
  expect_rejected({{"/a", 2, false, "", ""}},
                  "channel '/a': a 1-D channel has exactly one column, got 2");
  expect_rejected({{"/a", 0, true, "", ""}}, "channel '/a': needs at least one column");
  expect_rejected({{"/a", 1, true, "", ""}, {"/a/b", 1, true, "", ""}},
                  "channel '/a' is also a group of channel '/a/b'");
  EXPECT_TRUE(fs::is_empty(folder));
}

std::vector<ColumnAxis> test_axes() {
  return {{"/joint/position", "joint", {"q1", "q2"}},
          {"/estimate/dynamic", "dynamic_parameter", {"d1", "d2", "d3", "d4", "d5"}}};
}

std::vector<std::string> labels_of(const H5::DataSet& d) {
  const auto n = static_cast<std::size_t>(d.getSpace().getSimpleExtentNpoints());
  std::vector<char*> text(n, nullptr);
  const H5::StrType type = d.getStrType();  // variable-length UTF-8
  d.read(text.data(), type);
  std::vector<std::string> labels(text.begin(), text.end());
  H5::DataSet::vlenReclaim(text.data(), type, d.getSpace());
  return labels;
}

TEST(TraceWriter, DimensionScalesAttachTimeToAxisZeroAndLabelsToAxisOne) {
  const fs::path file = fresh_folder("scales") / "run.h5";
  {
    TraceWriter writer(file, test_channels(), {4, 0});
    writer.add_dimension_scales("/time", test_axes());
    write_rows(writer, 10);
    writer.close("completed", "");
  }
  check_rows(file, 10);  // the data are unchanged
  H5::H5File f(file.string(), H5F_ACC_RDONLY);
  const H5::DataSet time = f.openDataSet("/time");
  EXPECT_GT(H5DSis_scale(time.getId()), 0);
  char name[16] = {};
  ASSERT_GT(H5DSget_scale_name(time.getId(), name, sizeof name), 0);
  EXPECT_STREQ(name, "time");
  for (const char* path : {"/joint/position", "/estimate/dynamic"}) {
    const H5::DataSet d = f.openDataSet(path);
    EXPECT_GT(H5DSis_attached(d.getId(), time.getId(), 0), 0) << path;
    EXPECT_EQ(H5DSget_num_scales(d.getId(), 0), 1) << path;
    EXPECT_EQ(H5DSget_num_scales(d.getId(), 1), 1) << path;
  }
  // Each group holding a channel links the same time dataset (no copy); the root keeps /time.
  for (const char* link : {"/joint/time", "/estimate/time"}) {
    H5O_info_t a, b;
    ASSERT_GE(H5Oget_info_by_name(f.getId(), "/time", &a, H5P_DEFAULT), 0);
    ASSERT_GE(H5Oget_info_by_name(f.getId(), link, &b, H5P_DEFAULT), 0);
    EXPECT_EQ(a.addr, b.addr) << link;
    EXPECT_EQ(values_of(f.openDataSet(link)), values_of(time)) << link;
  }
  const H5::DataSet joint = f.openDataSet("/joint/joint");
  EXPECT_GT(H5DSis_scale(joint.getId()), 0);
  EXPECT_EQ(labels_of(joint), (std::vector<std::string>{"q1", "q2"}));
  EXPECT_GT(H5DSis_attached(f.openDataSet("/joint/position").getId(), joint.getId(), 1), 0);
  const H5::DataSet dynamic = f.openDataSet("/estimate/dynamic_parameter");
  EXPECT_EQ(labels_of(dynamic), (std::vector<std::string>{"d1", "d2", "d3", "d4", "d5"}));
  EXPECT_GT(H5DSis_attached(f.openDataSet("/estimate/dynamic").getId(), dynamic.getId(), 1), 0);
  // The reader lists the traces and /time, not the scales or the links of /time.
  EXPECT_EQ(TraceFile(file).datasets(),
            (std::vector<std::string>{"/estimate/dynamic", "/joint/position", "/time"}));
}

TEST(TraceWriter, BadDimensionScalesAreRejected) {
  const fs::path folder = fresh_folder("bad_scales");
  const fs::path file = folder / "run.h5";
  auto expect_rejected = [&](std::vector<ChannelSpec> channels, const std::string& time,
                             const std::vector<ColumnAxis>& axes, std::size_t rows,
                             const std::string& message) {
    TraceWriter writer(file, std::move(channels), {4, 0});
    write_rows(writer, rows);
    try {
      writer.add_dimension_scales(time, axes);
      ADD_FAILURE() << "no error for " << message;
    } catch (const IoError& e) {
      EXPECT_EQ(std::string(e.what()),
                "trace '" + writer.temporary_path().string() + "': " + message);
    }
  };
  const std::string prefix = "dimension '";
  expect_rejected(test_channels(), "/clock", {}, 0, "dimension scales: no channel '/clock'");
  expect_rejected(test_channels(), "/joint/position", {}, 0,
                  "dimension scales: time channel '/joint/position' must be 1-D");
  expect_rejected(test_channels(), "/time", {}, 1,
                  "dimension scales must be added before the first row");
  expect_rejected(test_channels(), "/time", {{"/joint/position", "joint", {"q1"}}}, 0,
                  "dimension 'joint' of channel '/joint/position': 1 labels for 2 columns");
  expect_rejected(test_channels(), "/time", {{"/joint/position", "a/b", {"q1", "q2"}}}, 0,
                  "dimension 'a/b' of channel '/joint/position': not a valid name");
  expect_rejected(test_channels(), "/time", {{"/time", "t", {"t"}}}, 0,
                  "dimension 't' of channel '/time': 1 labels for 0 columns");
  expect_rejected(
      {{"/time", 1, false, "s", ""}, {"/a/x", 2, true, "", ""}, {"/a/y", 2, true, "", ""}}, "/time",
      {{"/a/x", "axis", {"1", "2"}}, {"/a/y", "axis", {"1", "3"}}}, 0,
      "dimension 'axis' of channel '/a/y': other labels than another channel of "
      "the group");
  expect_rejected(
      {{"/time", 1, false, "s", ""}, {"/a/x", 2, true, "", ""}, {"/a/y", 2, true, "", ""}}, "/time",
      {{"/a/x", "y", {"1", "2"}}}, 0, "dimension 'y' of channel '/a/x': '/a/y' is taken");
  expect_rejected({{"/time", 1, false, "s", ""}, {"/a/time", 1, false, "", ""}}, "/time", {}, 0,
                  "dimension scales: '/a/time' is already taken (the time axis is linked "
                  "there)");
  EXPECT_TRUE(fs::is_empty(folder));  // every writer above was discarded
}

TEST(TraceReader, ReadsAttributesDatasetsAndShapes) {
  const fs::path file = fresh_folder("reader") / "run.h5";
  {
    TraceWriter writer(file, test_channels(), WriterOptions{2, 4});
    writer.set_attribute("format", std::string("aic-trace"));
    writer.set_attribute("format_version", std::int64_t{1});
    write_rows(writer, 5);
    writer.write_summary({{"steps", {50.0}, true, "", "RK4 steps"}});
    writer.close("completed", "");
  }
  const TraceFile trace = open_trace(file);
  EXPECT_EQ(trace.attribute("format"), "aic-trace");
  EXPECT_EQ(trace.attribute("status"), "completed");
  EXPECT_EQ(trace.attribute("status_message"), "");
  EXPECT_EQ(trace.integer_attributes().at("format_version"), 1);
  EXPECT_THROW(trace.attribute("missing"), IoError);
  EXPECT_EQ(trace.datasets(), (std::vector<std::string>{"/estimate/dynamic", "/joint/position",
                                                        "/summary/steps", "/time"}));
  const DatasetData q = trace.read("/joint/position");
  EXPECT_EQ(q.shape, (std::vector<std::size_t>{5, 2}));
  EXPECT_EQ(q.units, "rad");
  EXPECT_EQ(q.values[2 * 4 + 1], test_row(4)[2]);
  const DatasetData steps = trace.read("/summary/steps");
  EXPECT_TRUE(steps.shape.empty());
  EXPECT_EQ(steps.values, (std::vector<double>{50.0}));
  EXPECT_FALSE(trace.has_dataset("/joint"));
  try {
    trace.read("/nothing");
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ": no dataset /nothing");
  }
  try {
    (void)open_trace(file.string() + ".absent");
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() + ".absent: no such file");
  }
}

// Found by tests/fuzz/fuzz_trace: a file of a few KB declaring a dataset of 2^29 float32 values
// whose chunks were never written (they read as the fill value) made read() allocate 4 GiB.
// Every value declared must be stored (at most 1032 values' bytes per stored byte, deflate's
// limit); just inside that, a chunk written as zeros and deflated, it reads.
TEST(TraceReader, RefusesADatasetThatDeclaresMoreValuesThanTheFileStores) {
  const fs::path file = fresh_folder("reader-unwritten") / "run.h5";
  {
    H5::H5File f(file.string(), H5F_ACC_TRUNC);
    (void)f.createGroup("/a");
    H5::DSetCreatPropList chunked;
    const hsize_t chunk = 64;
    chunked.setChunk(1, &chunk);
    const hsize_t huge = hsize_t{1} << 29;
    (void)f.createDataSet("/a/c", H5::PredType::IEEE_F32LE, H5::DataSpace(1, &huge), chunked);
    const hsize_t past_addressing[2] = {hsize_t{1} << 62, 4};
    H5::DSetCreatPropList chunked2;
    const hsize_t chunk2[2] = {64, 4};
    chunked2.setChunk(2, chunk2);
    (void)f.createDataSet("/a/d", H5::PredType::IEEE_F64LE, H5::DataSpace(2, past_addressing),
                          chunked2);
    H5::DSetCreatPropList deflated;
    const hsize_t block = 1 << 16;
    deflated.setChunk(1, &block);
    deflated.setDeflate(9);
    const H5::DataSet zeros =
        f.createDataSet("/a/zeros", H5::PredType::IEEE_F64LE, H5::DataSpace(1, &block), deflated);
    const std::vector<double> values(block, 0.0);
    zeros.write(values.data(), H5::PredType::NATIVE_DOUBLE);
  }
  const TraceFile trace = open_trace(file);
  try {
    (void)trace.read("/a/c");
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() +
                                         ": dataset /a/c declares 536870912 values but the "
                                         "file stores 0 bytes of them (a damaged file)");
  }
  try {
    (void)trace.read("/a/d");
    FAIL() << "no error";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()), file.string() +
                                         ": dataset /a/d declares more values than can be "
                                         "addressed");
  }
  EXPECT_EQ(trace.read("/a/zeros").values, std::vector<double>(1 << 16, 0.0));
}

}  // namespace
}  // namespace aic::io
