// Declared parameters: every kind of bad input is rejected with file:line, key, value and what
// is allowed; defaults apply only to absent keys.
#include "clastic/core/input.hpp"
#include "clastic/core/params.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <map>

using namespace clastic;

namespace {

const ParamTable& table() {
  static const ParamTable t("material", "test table",
                            {positive("lambda", "-", 0.2, "NCL slope"),
                             real("nu", "-", 0.25, -1, 0.5, "Poisson ratio", true, true),
                             integer("n", 10, 1, 100, "count"), boolean("flag", false, "a switch"),
                             choice("law", {"a", "b"}, "a", "which law"),
                             positive("kappa", "-", std::nullopt, "required")});
  return t;
}

std::string error_of(const std::string& yaml) {
  auto f = InputFile::parse(yaml, "case.yaml");
  try {
    (void)f->root().child("material").read(table());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST(Params, ReadsValuesAndDefaults) {
  auto f =
      InputFile::parse("material:\n  kappa: 0.02\n  n: 7\n  flag: true\n  law: b\n", "ok.yaml");
  const auto v = f->root().child("material").read(table());
  EXPECT_DOUBLE_EQ(v.real("kappa"), 0.02);
  EXPECT_DOUBLE_EQ(v.real("lambda"), 0.2);
  EXPECT_FALSE(v.given("lambda"));
  EXPECT_TRUE(v.given("kappa"));
  EXPECT_EQ(v.integer("n"), 7);
  EXPECT_TRUE(v.boolean("flag"));
  EXPECT_EQ(v.text("law"), "b");
  EXPECT_EQ(v.where("kappa").line, 2);
}

TEST(Params, UnknownKeyNamesFileLineKeyAndChoices) {
  const auto msg = error_of("material:\n  kappa: 0.02\n  lamda: 0.3\n");
  EXPECT_NE(msg.find("case.yaml:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("material.lamda"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key"), std::string::npos) << msg;
  EXPECT_NE(msg.find("lambda"), std::string::npos) << msg;
}

TEST(Params, ARenamedKeyNamesItsNewName) {
  static const ParamTable t =
      ParamTable("contact", "renamed keys", {positive("ks", "N/m", 1.0, "shear stiffness")})
          .renamed("kt", "ks");
  auto f = InputFile::parse("sim:\n  contact:\n    kt: 5.0\n", "old.yaml");
  std::string msg;
  try {
    (void)f->root().child("sim").child("contact").read(t);
  } catch (const InputError& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("old.yaml:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("sim.contact.kt"), std::string::npos) << msg;
  EXPECT_NE(msg.find("renamed"), std::string::npos) << msg;
  EXPECT_NE(msg.find("renamed to sim.contact.ks"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("unknown key"), std::string::npos) << msg;
  // The new name reads; a rename to an undeclared name or of a declared one is a logic error.
  auto g = InputFile::parse("contact:\n  ks: 5.0\n", "new.yaml");
  EXPECT_DOUBLE_EQ(g->root().child("contact").read(t).real("ks"), 5.0);
  EXPECT_THROW((void)ParamTable("c", "", {positive("ks", "N/m", 1.0, "")}).renamed("kt", "kx"),
               std::logic_error);
  EXPECT_THROW((void)ParamTable("c", "", {positive("ks", "N/m", 1.0, "")}).renamed("ks", "ks"),
               std::logic_error);
  EXPECT_NE(t.markdown().find("`kt` -> `ks`"), std::string::npos);
}

TEST(Params, OutOfRangeNamesValueAndBounds) {
  const auto msg = error_of("material:\n  kappa: 0.02\n  nu: 0.5\n");
  EXPECT_NE(msg.find("case.yaml:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'0.5'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("out of range"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(-1, 0.5)"), std::string::npos) << msg;
}

TEST(Params, WrongTypes) {
  EXPECT_NE(error_of("material:\n  kappa: soft\n").find("not a number"), std::string::npos);
  EXPECT_NE(error_of("material:\n  kappa: 1\n  n: 2.5\n").find("not an integer"),
            std::string::npos);
  EXPECT_NE(error_of("material:\n  kappa: 1\n  flag: maybe\n").find("not a boolean"),
            std::string::npos);
  EXPECT_NE(error_of("material:\n  kappa: 1\n  law: c\n").find("one of: a, b"), std::string::npos);
  EXPECT_NE(error_of("material:\n  kappa: [1, 2]\n").find("expected a scalar"), std::string::npos);
  EXPECT_NE(error_of("material:\n  kappa: .nan\n").find("not a finite number"), std::string::npos);
}

namespace {

// A table with an unbounded closed interval (an infinity would be in range but for the
// finiteness rule) and a parameter that defaults to another one.
const ParamTable& open_table() {
  static const ParamTable t = [] {
    ParamSpec y = real("M_y", "-", std::nullopt, 0.0, 3.0, "defaults to M", true);
    y.same_as = "M";
    return ParamTable("material", "test table",
                      {real("ocr", "-", 1.0, 1.0, std::numeric_limits<double>::infinity(), "ratio"),
                       real("M", "-", 1.25, 0.0, 3.0, "ratio", true), y});
  }();
  return t;
}

std::string open_error(const std::string& yaml) {
  try {
    (void)InputFile::parse(yaml, "t.yaml")->root().child("material").read(open_table());
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST(Params, NoNumberIsInfiniteOrNaN) {
  for (const char* v : {".inf", "-.inf", ".nan"}) {
    const std::string msg = open_error(std::string("material:\n  ocr: ") + v + "\n");
    EXPECT_NE(msg.find("t.yaml:2"), std::string::npos) << msg;
    EXPECT_NE(msg.find("not a finite number"), std::string::npos) << msg;
  }
}

TEST(Params, SameAsTakesTheOtherValueWhenAbsent) {
  const auto in = InputFile::parse("material:\n  M: 1.1\n", "t.yaml");
  const ParamValues v = in->root().child("material").read(open_table());
  EXPECT_EQ(v.real("M_y"), 1.1);
  EXPECT_FALSE(v.given("M_y"));
  EXPECT_EQ(open_table().defaults().real("M_y"), 1.25);
  EXPECT_EQ(open_table().find("M_y")->default_str(), "= M");
  EXPECT_NE(open_error("material:\n  M_y: 0\n").find("(0, 3]"), std::string::npos);
}

TEST(Params, ValuesFromAMapGoThroughTheSameChecks) {
  const ParamValues v = table().values({{"kappa", 0.05}, {"n", 3}}, {{"law", "b"}}, "mat", "opt");
  EXPECT_EQ(v.real("kappa"), 0.05);
  EXPECT_EQ(v.integer("n"), 3);
  EXPECT_EQ(v.text("law"), "b");
  EXPECT_TRUE(v.given("kappa"));
  EXPECT_FALSE(v.given("lambda"));
  EXPECT_EQ(v.real("lambda"), 0.2);
  const auto err = [](const std::map<std::string, double>& r,
                      const std::map<std::string, std::string>& t) {
    try {
      (void)table().values(r, t, "mat", "opt");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(err({}, {}).find("mat.kappa"), std::string::npos); // required
  EXPECT_NE(err({{"kappa", 1}, {"kapa", 1}}, {}).find("unknown parameter"), std::string::npos);
  EXPECT_NE(err({{"kappa", -1}}, {}).find("out of range"), std::string::npos);
  EXPECT_NE(err({{"kappa", 1}, {"n", 2.5}}, {}).find("not an integer"), std::string::npos);
  EXPECT_NE(err({{"kappa", std::numeric_limits<double>::quiet_NaN()}}, {}).find("not a finite"),
            std::string::npos);
  EXPECT_NE(err({{"kappa", 1}}, {{"law", "c"}}).find("one of: a, b"), std::string::npos);
  EXPECT_NE(err({{"kappa", 1}}, {{"flag", "maybe"}}).find("not a boolean"), std::string::npos);
  EXPECT_NE(err({{"kappa", 1}}, {{"kappa", "x"}}).find("numeric parameter"), std::string::npos);
  EXPECT_NE(err({{"kappa", 1}, {"law", 1}}, {}).find("not a numeric parameter"), std::string::npos);
}

TEST(Params, MissingRequiredAndMissingSection) {
  EXPECT_NE(error_of("material:\n  lambda: 0.3\n").find("required parameter is missing"),
            std::string::npos);
  EXPECT_NE(error_of("other: {}\n").find("required section is missing"), std::string::npos);
}

TEST(Params, YamlSyntaxErrorHasLine) {
  try {
    (void)InputFile::parse("material:\n  kappa: [1, 2\n", "bad.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("YAML syntax"), std::string::npos) << e.what();
  }
}

TEST(Params, RelationErrorPointsAtTheKey) {
  auto f = InputFile::parse("material:\n  kappa: 0.3\n  lambda: 0.2\n", "rel.yaml");
  const auto v = f->root().child("material").read(table());
  try {
    v.require(v.real("lambda") > v.real("kappa"), "lambda", "must exceed kappa", "lambda > 0.3");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 3);
    EXPECT_EQ(e.key(), "material.lambda");
    EXPECT_EQ(e.value(), "0.2");
  }
}

TEST(Params, MarkdownListsEveryParameter) {
  const auto md = table().markdown();
  for (const auto& s : table().specs())
    EXPECT_NE(md.find("`" + s.name + "`"), std::string::npos);
}
