// HDF5 records: layout, glossary enforcement, atomic commit.
#include "clastic/core/files.hpp"
#include "clastic/core/input.hpp"
#include "clastic/core/record.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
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

// Record layout 2 (docs/records.md): integer quantities as int64, ball pairs n x 2, one
// /breaks layout, the root attribute layout_version.
TEST(Record, IntegerQuantitiesAreStoredAsInt64) {
  const std::string path = own_dir() + "ints.h5";
  {
    RecordWriter w(path, "lab");
    // An integer quantity held as doubles (a series column) is stored as the integers it holds.
    w.write("series/step", std::vector<double>{0, 20, 40});
    w.write("series/p", std::vector<double>{1.5, 2.5, 3.5});
    w.write("final/bonds/ball_id", std::vector<std::int64_t>{0, 1, 1, 2, 4, 7}, 3, 2);
    w.attribute("/", "n_balls", std::int64_t(351));
    w.attribute("/", "sample_seed", std::int64_t(-3)); // the bits of a uint64 seed >= 2^63
    w.attribute("/", "run_seconds", 1.25);
    w.commit();
  }
  RecordReader r(path);
  EXPECT_EQ(r.integer_attribute("/", "layout_version"), kRecordLayout);
  EXPECT_EQ(r.integers("series/step"), (std::vector<std::int64_t>{0, 20, 40}));
  EXPECT_EQ(r.reals("series/step"), (std::vector<double>{0, 20, 40})); // read as reals too
  EXPECT_EQ(r.shape("final/bonds/ball_id"), (std::vector<std::size_t>{3, 2}));
  EXPECT_EQ(r.integers("final/bonds/ball_id"), (std::vector<std::int64_t>{0, 1, 1, 2, 4, 7}));
  EXPECT_EQ(r.integer_attribute("/", "n_balls"), 351);
  EXPECT_EQ(static_cast<std::uint64_t>(r.integer_attribute("/", "sample_seed")),
            std::uint64_t(0xFFFFFFFFFFFFFFFDULL));
  // Reals are not integers: a clear error naming the file and what was asked for.
  try {
    (void)r.integers("series/p");
    ADD_FAILURE() << "float64 read as integers";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("series/p"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)r.integer_attribute("/", "run_seconds"), IoError);
  EXPECT_EQ(r.datasets(),
            (std::vector<std::string>{"final/bonds/ball_id", "series/p", "series/step"}));
  EXPECT_EQ(r.layout_problems(), std::vector<std::string>{});
}

TEST(Record, WritingAgainstTheGlossaryStorageIsALogicError) {
  RecordWriter w(own_dir() + "bad_storage.h5", "lab");
  EXPECT_THROW(w.write("series/step", std::vector<double>{1.5}), std::logic_error);
  EXPECT_THROW(w.write("series/n_contacts", std::vector<double>{std::nan("")}), std::logic_error);
  EXPECT_THROW(w.write("series/p", std::vector<std::int64_t>{1}), std::logic_error);
  EXPECT_THROW(w.write("series/p", std::vector<std::string>{"1"}), std::logic_error);
  EXPECT_THROW(w.write("stages/stage_name", std::vector<double>{1}), std::logic_error);
  EXPECT_THROW(w.write("breaks/ball_id", std::vector<std::int64_t>{1, 2, 3}, 2, 2),
               std::logic_error);
}

TEST(Record, LayoutProblemsNameEveryDeparture) {
  const std::string path = own_dir() + "departures.h5";
  {
    RecordWriter w(path, "dem_run");
    w.write("breaks/step", std::vector<std::int64_t>{5, 9});
    w.write("breaks/ball_id", std::vector<std::int64_t>{0, 1, 2, 3}); // flat, not 2 x 2
    w.write("breaks/force", std::vector<double>{1, 2, 3, 4}, 2, 2);   // not a /breaks column
    w.commit();
  }
  const auto bad = RecordReader(path).layout_problems();
  const auto has = [&](const std::string& s) {
    return std::any_of(bad.begin(), bad.end(),
                       [&](const std::string& b) { return b.find(s) != std::string::npos; });
  };
  EXPECT_TRUE(has("breaks/ball_id: ball pairs not n x 2"));
  EXPECT_TRUE(has("breaks/force: not a /breaks column"));
  EXPECT_TRUE(has("breaks: no normal_force"));
  EXPECT_TRUE(has("breaks: no time"));
}

// A record of layout 1 (no layout_version: every record before it), written here by HDF5
// directly: its kind can be read, its data cannot, with a message naming the file, the dataset
// and the converter.
TEST(Record, OlderLayoutIsRefusedNamingTheConverter) {
  const std::string path = own_dir() + "layout1.h5";
  {
    RecordWriter w(path, "lab");
    w.write("series/step", std::vector<double>{0, 1});
    w.commit();
  }
  {
    const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(f, 0);
    ASSERT_GE(H5Adelete(f, "layout_version"), 0);
    H5Fclose(f);
  }
  RecordReader r(path);
  EXPECT_EQ(r.attribute("/", "kind"), "lab");
  try {
    (void)r.reals("series/step");
    ADD_FAILURE() << "layout 1 read";
  } catch (const IoError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("series/step"), std::string::npos) << m;
    EXPECT_NE(m.find("written by an older clastic; convert with clastic-upgrade-records"),
              std::string::npos)
        << m;
  }
  EXPECT_FALSE(RecordReader(path).layout_problems().empty());
}
