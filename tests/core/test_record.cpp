// HDF5 records: layout, glossary enforcement, atomic commit.
#include "clastic/core/files.hpp"
#include "clastic/core/input.hpp"
#include "clastic/core/record.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace clastic;
namespace fs = std::filesystem;

TEST(Record, WritesReadableLayoutAndRenamesOnCommit) {
  const std::string path = "record_test/out.h5";
  fs::remove_all("record_test");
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
  const std::string path = "record_test/text.h5";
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
  const std::string path = "record_test/aborted.h5";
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
  RecordWriter w("record_test/bad.h5", "element_test");
  const std::vector<double> x = {1.0};
  EXPECT_THROW(w.write("series/pressure_kpa", x), std::logic_error);
}

TEST(Record, CsvIsAtomicWithUnitsInHeader) {
  write_csv_atomic("record_test/a.csv", {"p", "eps_v"}, {{1.0, 2.0}, {0.1, 0.2}});
  std::ifstream in("record_test/a.csv");
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "p[Pa],eps_v");
}

TEST(Record, MissingFileIsAnIoError) {
  EXPECT_THROW(RecordReader("record_test/none.h5"), IoError);
}
