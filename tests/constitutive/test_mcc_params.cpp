// The material table's relations added with the MCC implementation: kappa_star belongs to the
// hyperelastic law only, and pc_floor must exceed p_floor (the apex state p_floor I must lie
// inside the smallest ellipse). Messages name file:line, key, value and what is allowed.
#include "clastic/constitutive/mcc.hpp"
#include "clastic/core/error.hpp"
#include "clastic/core/input.hpp"

#include <gtest/gtest.h>

using namespace clastic;
using namespace clastic::constitutive;

namespace {

std::string error_of(const std::string& yaml) {
  auto f = InputFile::parse(yaml, "mat.yaml");
  try {
    (void)mcc_parameters_from(f->root().child("material").read(mcc_param_table()));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST(MccParams, KappaStarOnlyForHyperelastic) {
  const auto msg = error_of("material:\n  elasticity: constant_poisson\n  kappa_star: 0.01\n");
  EXPECT_NE(msg.find("mat.yaml:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("kappa_star"), std::string::npos) << msg;
  EXPECT_NE(msg.find("hyperelastic"), std::string::npos) << msg;
}

TEST(MccParams, PcFloorMustExceedPFloor) {
  const auto msg = error_of("material:\n  p_floor: 10\n  pc_floor: 5\n");
  EXPECT_NE(msg.find("pc_floor"), std::string::npos) << msg;
  EXPECT_NE(msg.find("p_floor"), std::string::npos) << msg;
  EXPECT_NE(msg.find("mat.yaml:3"), std::string::npos) << msg;
}

TEST(MccParams, HyperelasticReadsKappaStar) {
  auto f = InputFile::parse(
      "material:\n  elasticity: hyperelastic\n  kappa_star: 0.015\n  g_ratio: 40\n", "ok.yaml");
  const MccParameters p = mcc_parameters_from(f->root().child("material").read(mcc_param_table()));
  EXPECT_EQ(p.elasticity, Elasticity::Hyperelastic);
  EXPECT_DOUBLE_EQ(p.kappa_star, 0.015);
  EXPECT_DOUBLE_EQ(p.g_ratio, 40);
  EXPECT_GT(p.pc_floor, p.p_floor); // defaults satisfy the relation
}

// The integrator's `method` is now `scheme` (`method` is the glossary's optimisation method of a
// calibration start): the old key names the new one, the new one reads.
TEST(MccParams, IntegratorMethodWasRenamedScheme) {
  auto bad = InputFile::parse("integrator:\n  method: explicit\n", "int.yaml");
  try {
    (void)bad->root().child("integrator").read(integrator_param_table());
    ADD_FAILURE() << "integrator.method was accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "int.yaml:2: integrator.method: this key was renamed to "
                           "integrator.scheme");
  }
  auto good = InputFile::parse("integrator:\n  scheme: explicit\n", "int.yaml");
  const StepOptions o =
      step_options_from(good->root().child("integrator").read(integrator_param_table()));
  EXPECT_EQ(o.integrator, Integrator::Explicit);
}
