#include <gtest/gtest.h>

#include <H5Cpp.h>

#include <cmath>
#include <fstream>

#include "aic/compare/error.hpp"
#include "aic/compare/trace.hpp"
#include "aic/simulation/trace_format.hpp"
#include "trace_writer.hpp"

namespace aic::compare {
namespace {

using testing::make_trace;
using testing::TraceSpec;

class ReadTraceTest : public ::testing::Test {
 protected:
  std::string write(const TraceSpec& spec, const std::string& name = "t.h5") {
    const auto file = dir_.file(name);
    testing::write_trace(file, spec);
    return file.string();
  }
  static std::string error_of(const std::string& file) {
    try {
      (void)read_trace(file);
    } catch (const Error& e) {
      return e.what();
    }
    return "(no error)";
  }
  testing::TempDir dir_;
};

// Found by tests/fuzz/fuzz_trace: a dataset whose chunks were never written reads as its fill
// value, so a file of a few KB could declare 2^29 rows and have read_trace allocate gigabytes
// before the row count was compared with /time. Every value declared must be stored (at most
// 1032 values' bytes per stored byte, deflate's limit), and rows x columns must be addressable.
TEST_F(ReadTraceTest, RefusesADatasetThatDeclaresMoreValuesThanTheFileStores) {
  const std::string file = write(make_trace(5));
  {
    H5::H5File h5(file, H5F_ACC_RDWR);
    H5::DSetCreatPropList chunked;
    const hsize_t chunk[2] = {64, 1};
    chunked.setChunk(2, chunk);
    const hsize_t huge[2] = {hsize_t{1} << 29, 1};
    (void)h5.createDataSet("/a", H5::PredType::IEEE_F32LE, H5::DataSpace(2, huge), chunked);
  }
  EXPECT_EQ(error_of(file), file +
                                ": dataset /a declares 536870912 values but the file stores 0 "
                                "bytes of them (a damaged file)");
  {
    H5::H5File h5(file, H5F_ACC_RDWR);
    h5.unlink("/a");
    H5::DSetCreatPropList chunked;
    const hsize_t chunk[2] = {64, 4};
    chunked.setChunk(2, chunk);
    const hsize_t past_addressing[2] = {hsize_t{1} << 62, 4};
    (void)h5.createDataSet("/b", H5::PredType::IEEE_F64LE, H5::DataSpace(2, past_addressing),
                           chunked);
  }
  EXPECT_EQ(error_of(file), file + ": dataset /b declares more values than can be addressed");
  {
    H5::H5File h5(file, H5F_ACC_RDWR);
    h5.unlink("/b");
    H5::Group summary = h5.openGroup("/summary");
    H5::DSetCreatPropList chunked;
    const hsize_t chunk = 64;
    chunked.setChunk(1, &chunk);
    const hsize_t huge = hsize_t{1} << 29;
    (void)summary.createDataSet("big", H5::PredType::IEEE_F64LE, H5::DataSpace(1, &huge), chunked);
  }
  EXPECT_EQ(error_of(file), file +
                                ": dataset /summary/big declares 536870912 values but the "
                                "file stores 0 bytes of them (a damaged file)");
}

TEST_F(ReadTraceTest, ReadsAttributesTimeAndTraceDatasetsSortedByPath) {
  TraceSpec spec = make_trace(11);
  spec.status = "diverged";
  spec.status_message = "q not finite";
  const TraceFile trace = read_trace(write(spec));
  EXPECT_EQ(trace.attributes.format, "aic-trace");
  EXPECT_EQ(trace.attributes.format_version, 1);
  EXPECT_EQ(trace.attributes.status, "diverged");
  EXPECT_EQ(trace.attributes.status_message, "q not finite");
  EXPECT_EQ(trace.attributes.software_version, "0.1.0");
  EXPECT_EQ(trace.attributes.source_revision, "abc123");
  EXPECT_EQ(trace.attributes.scenario, spec.scenario);
  ASSERT_EQ(trace.time.size(), 11u);
  EXPECT_DOUBLE_EQ(trace.time[10], spec.time[10]);
  ASSERT_EQ(trace.datasets.size(), 3u);
  EXPECT_EQ(trace.datasets[0].path, "/error/tracking");
  EXPECT_EQ(trace.datasets[1].path, "/joint/position");
  EXPECT_EQ(trace.datasets[2].path, "/lyapunov/V");
  const TraceDataset* position = trace.find("/joint/position");
  ASSERT_NE(position, nullptr);
  EXPECT_EQ(position->rows, 11u);
  EXPECT_EQ(position->columns, 2u);
  EXPECT_DOUBLE_EQ(position->at(7, 1), std::cos(spec.time[7]));
  EXPECT_EQ(trace.find("/summary/rms_tracking_error"), nullptr);
  EXPECT_EQ(trace.find("/time"), nullptr);
}

TEST_F(ReadTraceTest, MissingFileIsAnError) {
  const std::string file = dir_.file("absent.h5").string();
  EXPECT_EQ(error_of(file), file + ": no such file");
}

TEST_F(ReadTraceTest, DirectoryIsAnError) {
  EXPECT_EQ(error_of(dir_.path().string()),
            dir_.path().string() + ": is a directory, not a trace file");
}

TEST_F(ReadTraceTest, TextFileIsNotHdf5) {
  const auto file = dir_.file("notes.h5");
  std::ofstream(file) << "format: aic-trace\n";
  EXPECT_EQ(error_of(file.string()), file.string() + ": not an HDF5 file");
}

TEST_F(ReadTraceTest, Hdf5WithoutFormatAttributeIsNotATrace) {
  TraceSpec spec = make_trace(5);
  spec.format.reset();
  const std::string file = write(spec);
  EXPECT_EQ(error_of(file),
            file + ": not an aic-trace file (the root attribute 'format' is missing)");
}

TEST_F(ReadTraceTest, OtherFormatIsNotATrace) {
  TraceSpec spec = make_trace(5);
  spec.format = "something-else";
  const std::string file = write(spec);
  EXPECT_EQ(error_of(file),
            file + ": not an aic-trace file (format is 'something-else', expected 'aic-trace')");
}

// The version the runner writes (simulation::kTraceFormatVersion) is the newest read; one past
// it, and one before the oldest, are refused.
TEST_F(ReadTraceTest, UnsupportedFormatVersionIsAnError) {
  ASSERT_EQ(simulation::kTraceFormatVersion, 5);
  ASSERT_EQ(simulation::kOldestTraceFormatVersion, 1);
  TraceSpec spec = make_trace(5);
  spec.format_version = simulation::kTraceFormatVersion + 1;
  const std::string file = write(spec);
  EXPECT_EQ(error_of(file), file +
                                ": unsupported format_version 6 (this aic-compare reads "
                                "versions 1 to 5)");
  spec.format_version = simulation::kOldestTraceFormatVersion - 1;
  const std::string old = write(spec);
  EXPECT_EQ(error_of(old), old +
                               ": unsupported format_version 0 (this aic-compare reads "
                               "versions 1 to 5)");
}

TEST_F(ReadTraceTest, EveryFormatVersionFromTheOldestToTheWrittenOneIsRead) {
  for (long long version = simulation::kOldestTraceFormatVersion;
       version <= simulation::kTraceFormatVersion; ++version) {
    TraceSpec spec = make_trace(5);
    spec.format_version = version;
    EXPECT_EQ(read_trace(write(spec)).attributes.format_version, version);
  }
}

TEST_F(ReadTraceTest, TimeNotStrictlyIncreasingIsAnError) {
  TraceSpec spec = make_trace(5);
  spec.time[3] = spec.time[2];
  const std::string file = write(spec);
  EXPECT_EQ(error_of(file),
            file + ": /time is not strictly increasing at row 3 (t = 0.02 after 0.02)");
}

TEST_F(ReadTraceTest, TimeNotFiniteIsAnError) {
  TraceSpec spec = make_trace(5);
  spec.time[4] = std::nan("");
  const std::string file = write(spec);
  EXPECT_EQ(error_of(file), file + ": /time is not finite at row 4");
}

TEST_F(ReadTraceTest, EmptyTimeIsAnError) {
  TraceSpec spec = make_trace(0);
  const std::string file = write(spec);
  EXPECT_EQ(error_of(file), file + ": /time has no samples");
}

TEST_F(ReadTraceTest, DatasetWithOtherRowCountThanTimeIsAnError) {
  TraceSpec spec = make_trace(5);
  spec.dataset("/lyapunov/V").values.push_back(1.0);
  const std::string file = write(spec);
  EXPECT_EQ(error_of(file), file + ": dataset /lyapunov/V has 6 rows but /time has 5");
}

TEST_F(ReadTraceTest, MissingTimeIsAnError) {
  const std::string file = write(make_trace(5));
  {
    H5::H5File h5(file, H5F_ACC_RDWR);
    h5.unlink("time");
  }
  EXPECT_EQ(error_of(file), file + ": the dataset /time is missing");
}

TEST_F(ReadTraceTest, ThreeDimensionalDatasetIsAnError) {
  const std::string file = write(make_trace(5));
  {
    H5::H5File h5(file, H5F_ACC_RDWR);
    const hsize_t dims[3] = {5, 2, 2};
    h5.createDataSet("cube", H5::PredType::IEEE_F64LE, H5::DataSpace(3, dims));
  }
  EXPECT_EQ(error_of(file),
            file + ": dataset /cube has rank 3 (a trace is N or N x k, time along the first axis)");
}

TEST_F(ReadTraceTest, IntegerDatasetIsReadAsNumbersAndAStringDatasetIsNotNumeric) {
  const std::string file = write(make_trace(3));
  {
    H5::H5File h5(file, H5F_ACC_RDWR);
    const hsize_t rows = 3;
    const int counts[3] = {1, 2, 3};
    h5.createDataSet("counts", H5::PredType::STD_I32LE, H5::DataSpace(1, &rows))
        .write(counts, H5::PredType::NATIVE_INT);
  }
  const TraceFile trace = read_trace(file);
  const TraceDataset* counts = trace.find("/counts");
  ASSERT_NE(counts, nullptr);
  EXPECT_EQ(counts->values, (std::vector<double>{1.0, 2.0, 3.0}));
  {
    H5::H5File h5(file, H5F_ACC_RDWR);
    const hsize_t rows = 3;
    const H5::StrType text(H5::PredType::C_S1, 4);
    const char labels[3][4] = {"abc", "def", "ghi"};
    h5.createDataSet("labels", text, H5::DataSpace(1, &rows)).write(labels, text);
  }
  EXPECT_EQ(error_of(file), file + ": dataset /labels is not numeric");
}

TEST_F(ReadTraceTest, RootAttributesOfTheWrongTypeAreErrors) {
  const std::string file = write(make_trace(3));
  {
    H5::H5File h5(file, H5F_ACC_RDWR);
    h5.removeAttr("status");
    const double one = 1.0;
    h5.createAttribute("status", H5::PredType::IEEE_F64LE, H5::DataSpace(H5S_SCALAR))
        .write(H5::PredType::NATIVE_DOUBLE, &one);
  }
  EXPECT_EQ(error_of(file), file + ": root attribute 'status' is not a string");
  {
    H5::H5File h5(file, H5F_ACC_RDWR);
    h5.removeAttr("format_version");
    const H5::StrType text(H5::PredType::C_S1, 2);
    h5.createAttribute("format_version", text, H5::DataSpace(H5S_SCALAR)).write(text, "2");
  }
  EXPECT_EQ(error_of(file), file + ": the root attribute 'format_version' is not an integer");
  {
    H5::H5File h5(file, H5F_ACC_RDWR);
    h5.removeAttr("format_version");
  }
  EXPECT_EQ(error_of(file), file + ": the root attribute 'format_version' is missing");
}

}  // namespace
}  // namespace aic::compare
