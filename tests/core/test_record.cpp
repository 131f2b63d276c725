// HDF5 records: layout, glossary enforcement, atomic commit.
#include "clastic/core/files.hpp"
#include "clastic/core/input.hpp"
#include "clastic/core/record.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace clastic;
namespace fs = std::filesystem;

namespace {
// Each test writes in a folder of its own, emptied first: ctest runs these tests as parallel
// processes, and a shared folder emptied by one test vanished under another's writer (seen once
// in CI: "cannot create the HDF5 file").
std::string own_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path d = fs::path("record_test") / info->name();
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string() + "/";
}
} // namespace

TEST(Record, WritesReadableLayoutAndRenamesOnCommit) {
  const std::string path = own_dir() + "out.h5";
  auto input = InputFile::parse("material:\n  kappa: 0.02\n", "in.yaml");
  {
    RecordWriter w(path, "element_test");
    w.provenance(input.get(), "clastic element-test in.yaml");
    const std::vector<double> p = {1.0, 2.0, 3.0};
    w.write("series/p", p);
    const std::vector<double> s(12, 0.5);
    w.write("series/sigma", s, 2, 6);
    EXPECT_FALSE(fs::exists(path)) << "visible before commit";
    EXPECT_TRUE(fs::exists(w.temporary_path()));
    w.commit();
  }
  ASSERT_TRUE(fs::exists(path));
  RecordReader r(path);
  EXPECT_EQ(r.reals("series/p"), (std::vector<double>{1.0, 2.0, 3.0}));
  EXPECT_EQ(r.shape("series/sigma"), (std::vector<std::size_t>{2, 6}));
  EXPECT_EQ(r.attribute("/series/p", "unit"), "Pa");
  EXPECT_EQ(r.attribute("/", "kind"), "element_test");
  EXPECT_EQ(r.attribute("/", "input_text"), input->text());
  EXPECT_EQ(r.attribute("/", "sign_convention"), "compression positive");
  EXPECT_NE(r.attribute("/", "clastic_version").find('.'), std::string::npos);
}

TEST(Record, EmptyAndLongTextAttributesRoundTrip) {
  const std::string path = own_dir() + "text.h5";
  const std::string long_text(100000, 'x');
  {
    RecordWriter w(path, "element_test");
    w.attribute("/", "empty", std::string());
    w.attribute("/", "long", long_text);
    w.commit();
  }
  RecordReader r(path);
  EXPECT_EQ(r.attribute("/", "empty"), "");
  EXPECT_EQ(r.attribute("/", "long"), long_text);
}

TEST(Record, UncommittedWriterLeavesNothing) {
  const std::string path = own_dir() + "aborted.h5";
  std::string tmp;
  {
    RecordWriter w(path, "element_test");
    tmp = w.temporary_path();
    const std::vector<double> p = {1.0};
    w.write("series/p", p);
  } // e.g. an exception unwound past the writer
  EXPECT_FALSE(fs::exists(path));
  EXPECT_FALSE(fs::exists(tmp));
}

TEST(Record, RejectsNamesOutsideTheGlossary) {
  RecordWriter w(own_dir() + "bad.h5", "element_test");
  const std::vector<double> x = {1.0};
  EXPECT_THROW(w.write("series/pressure_kpa", x), std::logic_error);
}

TEST(Record, CsvIsAtomicWithUnitsInHeader) {
  const std::string path = own_dir() + "a.csv";
  write_csv_atomic(path, {"p", "eps_v"}, {{1.0, 2.0}, {0.1, 0.2}});
  std::ifstream in(path);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "p[Pa],eps_v");
}

TEST(Record, MissingFileIsAnIoError) {
  EXPECT_THROW(RecordReader(own_dir() + "none.h5"), IoError);
}
