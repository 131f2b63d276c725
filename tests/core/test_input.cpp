// Input reading (core/src/input.cpp, docs/input-checks.md): duplicate keys name both lines,
// non-scalar keys are input errors, lists of reals are finite, and echoed values are clipped;
// stale temporary files of dead processes are removed (core/src/files.cpp).
#include "clastic/core/files.hpp"
#include "clastic/core/input.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <unistd.h>

using namespace clastic;

namespace {

std::string parse_error(const std::string& text) {
  try {
    (void)InputFile::parse(text, "in.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

bool has(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

} // namespace

TEST(Input, DuplicateTopLevelKeyNamesBothLines) {
  const std::string m = parse_error("a: 1\nb: {x: 1}\na: 2\n");
  EXPECT_TRUE(has(m, "in.yaml:3")) << m;
  EXPECT_TRUE(has(m, "a: duplicate key (first given at line 1)")) << m;
}

TEST(Input, DuplicateNestedKeyNamesPathAndBothLines) {
  const std::string m = parse_error("s:\n  kn: 1\n  mu: 0.5\n  kn: 2\n");
  EXPECT_TRUE(has(m, "in.yaml:4")) << m;
  EXPECT_TRUE(has(m, "s.kn: duplicate key (first given at line 2)")) << m;
  // In a flow mapping inside a list too.
  const std::string m2 = parse_error("walls:\n  - {kn: 1}\n  - {kn: 1,\n     kn: 3}\n");
  EXPECT_TRUE(has(m2, "in.yaml:4")) << m2;
  EXPECT_TRUE(has(m2, "walls[1].kn: duplicate key (first given at line 3)")) << m2;
  // The same key in two different mappings is no duplicate.
  EXPECT_EQ(parse_error("a: {kn: 1}\nb: {kn: 1}\n"), "no error");
}

TEST(Input, NonScalarKeysAreInputErrors) {
  const std::string m = parse_error("material: {M: 1.25, []}\n");
  EXPECT_TRUE(has(m, "material = '<list>': a mapping key must be a scalar")) << m;
  const std::string m2 = parse_error("? {a: 1}\n: 3\n");
  EXPECT_TRUE(has(m2, "'<mapping>': a mapping key must be a scalar")) << m2;
}

// An alias inside its own anchor makes a cycle: an input error, not a stack overflow (the key
// check used to recurse without end: found by FuzzInputs.SceneFiles, which inserted the line
// `&a [*a, *a]`). Nesting of a sane depth still reads.
TEST(Input, RecursiveAliasIsAnInputErrorNotACrash) {
  for (const std::string text : {"a: &x [*x]\n", "&a [*a, *a]\n", "a: &m {b: *m}\n"}) {
    const std::string m = parse_error(text);
    EXPECT_TRUE(has(m, "in.yaml:")) << text << " -> " << m;
    EXPECT_TRUE(has(m, "nested more than 256 levels deep")) << text << " -> " << m;
  }
  std::string deep = "a: ";
  for (int k = 0; k < 100; ++k)
    deep += "[";
  for (int k = 0; k < 100; ++k)
    deep += "]";
  EXPECT_EQ(parse_error(deep + "\n"), "no error");
}

// Aliases share nodes, so a document of a few hundred bytes can stand for a tree of 9^9 nodes
// ("billion laughs"); walking it would hang a run before it starts. The key check counts every
// node once per use and stops at 10^7: an input error in about a second, not a hang; an alias
// tree just under the budget (9^7 = 4.8e6 nodes) still reads.
TEST(Input, AliasExpansionBeyondTheNodeBudgetIsAnInputError) {
  auto laughs = [](int levels) {
    std::string t = "l0: &l0 [x, x, x, x, x, x, x, x, x]\n";
    for (int k = 1; k < levels; ++k) {
      const std::string prev = "*l" + std::to_string(k - 1);
      t += "l" + std::to_string(k) + ": &l" + std::to_string(k) + " [";
      for (int j = 0; j < 9; ++j)
        t += (j ? ", " : "") + prev;
      t += "]\n";
    }
    return t;
  };
  const std::string m = parse_error(laughs(9));
  EXPECT_TRUE(has(m, "in.yaml")) << m;
  EXPECT_TRUE(has(m, "more than 10^7 YAML nodes")) << m;
  EXPECT_EQ(parse_error(laughs(7)), "no error");
}

TEST(Input, RealListsRejectNanAndInfinity) {
  for (const std::string bad : {".nan", ".inf", "-.inf"}) {
    const auto f = InputFile::parse("s:\n  v: [1, " + bad + ", 3]\n", "in.yaml");
    try {
      (void)f->root().child("s").reals("v", 3);
      FAIL() << bad << " accepted";
    } catch (const InputError& e) {
      const std::string m = e.what();
      EXPECT_TRUE(has(m, "in.yaml:2")) << m;
      EXPECT_TRUE(has(m, "s.v = '" + bad + "': not a finite number")) << m;
    }
  }
  // Beyond the double range: yaml-cpp's conversion itself fails.
  try {
    (void)InputFile::parse("s:\n  v: [1e999, 2, 3]\n", "in.yaml")->root().child("s").reals("v", 3);
    ADD_FAILURE() << "1e999 accepted";
  } catch (const InputError& e) {
    EXPECT_TRUE(has(e.what(), "s.v = '1e999': not a number")) << e.what();
  }
  const auto ok = InputFile::parse("s:\n  v: [1, -2.5e3, 3]\n", "in.yaml");
  EXPECT_EQ(ok->root().child("s").reals("v", 3), (std::vector<double>{1, -2.5e3, 3}));
}

TEST(Input, HugeValueIsClippedInTheMessage) {
  const std::string huge(10'000'000, 'x');
  const InputError e({"in.yaml", 1, 1}, "key", huge, "not a number", "real numbers");
  const std::string m = e.what();
  EXPECT_LT(m.size(), 400u) << m.substr(0, 400);
  EXPECT_TRUE(has(m, "... (10000000 characters)")) << m;
  EXPECT_EQ(e.value().size(), huge.size()); // the value itself is kept whole
}

TEST(Input, TableScalarsAreAlwaysFinite) {
  // No table allows NaN or an infinity, not even one with a closed infinite bound (a value that
  // means "no limit" needs its own key): core/src/params.cpp, in_range.
  const ParamTable t(
      "s", "test",
      {real("finite", "m", 0.0, -1e30, 1e30, "a finite value"),
       positive("pos", "m", 1.0, "open (0, inf)"),
       real("limit", "Pa", 0.0, 0.0, std::numeric_limits<double>::infinity(), "closed [0, inf]")});
  auto error_of = [&](const std::string& text) {
    try {
      (void)InputFile::parse(text, "in.yaml")->root().child("s").read(t);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  for (const std::string key : {"finite", "pos", "limit"}) {
    EXPECT_TRUE(
        has(error_of("s: {" + key + ": .nan}"), "s." + key + " = '.nan': not a finite number"))
        << key;
    EXPECT_TRUE(
        has(error_of("s: {" + key + ": .inf}"), "s." + key + " = '.inf': not a finite number"))
        << key;
  }
  EXPECT_TRUE(
      has(error_of("s: {pos: -.inf}"), "s.pos = '-.inf': not a finite number; allowed: (0, inf)"));
  EXPECT_EQ(error_of("s: {limit: 1.0e300}"), "no error");
}

// Stale temporary files (docs/input-checks.md): `.NAME.part-PID` of a process that no longer
// runs and untouched for the minimum age is removed; one of a live process (this one), a
// recent one, and other files stay.
TEST(Files, StalePartsOfDeadProcessesAreRemoved) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("clastic_parts_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // Linux PIDs never exceed 2^22 (pid_max's ceiling): 4194400 is no running process.
  const std::string dead = "4194400", alive = std::to_string(::getpid());
  const auto old = fs::file_time_type::clock::now() - std::chrono::hours(2);
  auto make = [&](const std::string& name, bool aged) {
    std::ofstream(dir / name) << "x";
    if (aged) fs::last_write_time(dir / name, old);
  };
  make(".rec.h5.part-" + dead, true);   // stale: removed
  make(".run.ckpt.part-" + dead, true); // stale: removed
  make(".rec.h5.part-" + alive, true);  // this process: kept
  make(".new.h5.part-" + dead, false);  // too recent (another machine?): kept
  make("rec.h5.part-" + dead, true);    // not a hidden temporary: kept
  make(".rec.h5.part-12ab", true);      // not a PID: kept
  EXPECT_EQ(remove_stale_parts(dir.string(), std::chrono::seconds(600)), 2u);
  EXPECT_FALSE(fs::exists(dir / (".rec.h5.part-" + dead)));
  EXPECT_FALSE(fs::exists(dir / (".run.ckpt.part-" + dead)));
  for (const std::string& kept : {".rec.h5.part-" + alive, ".new.h5.part-" + dead,
                                  "rec.h5.part-" + dead, std::string(".rec.h5.part-12ab")})
    EXPECT_TRUE(fs::exists(dir / kept)) << kept;
  // write_text_atomic cleans the folder it writes into.
  make(".other.part-" + dead, true);
  write_text_atomic((dir / "out.txt").string(), "content");
  EXPECT_FALSE(fs::exists(dir / (".other.part-" + dead)));
  fs::remove_all(dir);
}
