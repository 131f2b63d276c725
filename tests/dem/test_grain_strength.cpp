// Bond strengths: the flaw scheme's statistics against their closed forms, the user
// distributions' moments, determinism, and the declared `bond_strength` section.
#include "clastic/core/input.hpp"
#include "clastic/dem/engine/random.hpp"
#include "clastic/dem/grains/grain_strength.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

using namespace clastic;
using namespace clastic::dem;

namespace {

BondStrengthSpec scheme(StrengthScheme s) {
  BondStrengthSpec b;
  b.scheme = s;
  return b;
}

std::string error_of(const std::string& yaml) {
  auto f = InputFile::parse(yaml, "grain.yaml");
  try {
    (void)bond_strength_spec_from(f->root().child("bond_strength"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

} // namespace

TEST(BondStrength, ConstantGivesEveryBondTheSameStrengths) {
  auto b = scheme(StrengthScheme::Constant);
  b.normal_strength = 3.0;
  b.shear_strength = 2.0;
  const auto s = draw_bond_strengths(b, 228, 1);
  for (std::size_t i = 0; i < 228; ++i) {
    EXPECT_EQ(s.normal_strength[i], 3.0);
    EXPECT_EQ(s.shear_strength[i], 2.0);
    EXPECT_EQ(s.flawed[i], 0);
  }
}

TEST(BondStrength, FlawSchemeHasTheMeanAndSpreadOfItsTwoLevelDraw) {
  // Per grain p ~ U(a, b); K flawed bonds of n given p are Binomial(n, 1 - p). The flawed
  // fraction F = K / n then has
  //   E F   = 1 - (a + b) / 2 = 0.3
  //   Var F = E[p (1 - p)] / n + Var p = 0.18 / 228 + 0.03 = 0.0307895   (a, b = 0.4, 1)
  // (E p(1-p) = E p - E p^2 = 0.7 - 0.52). Over G = 2000 grains the mean has standard error
  // sqrt(Var F / G) = 0.0039: accept 4 of them. The sample variance has standard error about
  // sqrt((mu4 - sigma^4) / G) with mu4 ~ (b - a)^4 / 80 (the uniform dominates): 6.0e-4;
  // accept 0.0025. A scheme drawing every bond independently with p = 0.7 would give Var F
  // = 0.21 / 228 = 0.0009, far outside.
  const auto b = scheme(StrengthScheme::Flaws);
  const std::size_t n = 228;
  const int G = 2000;
  double sum = 0, sum2 = 0, sum_p = 0;
  for (int g = 0; g < G; ++g) {
    const auto s = draw_bond_strengths(b, n, derive_seed(99, std::uint64_t(g)));
    EXPECT_GE(s.unflawed_probability, 0.4);
    EXPECT_LT(s.unflawed_probability, 1.0);
    int k = 0;
    for (std::size_t i = 0; i < n; ++i) {
      k += s.flawed[i];
      const double x = s.flawed[i] ? 0.05 : 1.0;
      EXPECT_EQ(s.normal_strength[i], x * b.normal_strength);
      EXPECT_EQ(s.shear_strength[i], x * b.shear_strength);
    }
    const double f = double(k) / double(n);
    sum += f;
    sum2 += f * f;
    sum_p += s.unflawed_probability;
  }
  const double mean = sum / G, var = (sum2 - G * mean * mean) / (G - 1);
  EXPECT_NEAR(mean, 0.3, 4 * std::sqrt(0.0307895 / G));
  EXPECT_NEAR(var, 0.0307895, 0.0025);
  EXPECT_NEAR(sum_p / G, 0.7, 4 * std::sqrt(0.03 / G));
}

TEST(BondStrength, WeibullNormalAndListFactorsHaveTheirMoments) {
  const std::size_t n = 20000;
  {
    // Weibull(m, 1): mean Gamma(1 + 1/m), variance Gamma(1 + 2/m) - mean^2.
    auto b = scheme(StrengthScheme::Weibull);
    b.weibull_modulus = 4.0;
    b.normal_strength = 1.0;
    b.shear_strength = 1.0;
    const auto s = draw_bond_strengths(b, n, 3);
    const double mu = std::tgamma(1.25), var = std::tgamma(1.5) - mu * mu;
    double m = 0;
    for (double x : s.normal_strength)
      m += x / double(n);
    EXPECT_NEAR(m, mu, 4.5 * std::sqrt(var / double(n)));
    EXPECT_EQ(s.normal_strength, s.shear_strength) << "one factor for both by default";
  }
  {
    // cv = 0.2: truncation at 0 removes 3e-7 of the mass, negligible here.
    auto b = scheme(StrengthScheme::Normal);
    b.normal_strength = 1.0;
    b.shear_strength = 1.0;
    b.independent_shear = true;
    const auto s = draw_bond_strengths(b, n, 4);
    double m = 0, v = 0;
    for (double x : s.normal_strength)
      m += x / double(n);
    for (double x : s.normal_strength)
      v += (x - m) * (x - m) / double(n - 1);
    EXPECT_NEAR(m, 1.0, 4.5 * 0.2 / std::sqrt(double(n)));
    EXPECT_NEAR(std::sqrt(v), 0.2, 4.5 * 0.2 / std::sqrt(2.0 * double(n)));
    EXPECT_NE(s.normal_strength, s.shear_strength);
    for (double x : s.normal_strength)
      EXPECT_GT(x, 0.0);
  }
  {
    auto b = scheme(StrengthScheme::List);
    b.factors = {0.5, 1.0, 2.0, 4.0};
    b.normal_strength = 1.0;
    const auto s = draw_bond_strengths(b, n, 5);
    std::map<double, int> count;
    for (double x : s.normal_strength)
      ++count[x];
    EXPECT_EQ(count.size(), 4u);
    for (const auto& [x, k] : count)
      EXPECT_NEAR(k, n / 4.0, 4.5 * std::sqrt(n * 0.25 * 0.75)) << x;
  }
}

TEST(BondStrength, SameSeedSameStrengths) {
  const auto b = scheme(StrengthScheme::Flaws);
  const auto x = draw_bond_strengths(b, 228, 42), y = draw_bond_strengths(b, 228, 42);
  const auto z = draw_bond_strengths(b, 228, 43);
  EXPECT_EQ(x.normal_strength, y.normal_strength);
  EXPECT_EQ(x.unflawed_probability, y.unflawed_probability);
  EXPECT_NE(x.flawed, z.flawed);
}

TEST(BondStrengthParams, ReadsTheSectionAndItsList) {
  auto f = InputFile::parse("bond_strength:\n  scheme: list\n  normal_strength: 2\n"
                            "  factors: [1, 0.5]\n",
                            "ok.yaml");
  const auto s = bond_strength_spec_from(f->root().child("bond_strength"));
  EXPECT_EQ(s.scheme, StrengthScheme::List);
  EXPECT_EQ(s.normal_strength, 2.0);
  EXPECT_EQ(s.factors, (std::vector<double>{1.0, 0.5}));
  auto g = InputFile::parse("bond_strength:\n  unflawed_min: 0.5\n", "ok.yaml");
  const auto t = bond_strength_spec_from(g->root().child("bond_strength"));
  EXPECT_EQ(t.scheme, StrengthScheme::Flaws);
  EXPECT_EQ(t.unflawed_min, 0.5);
  EXPECT_EQ(t.flaw_factor, 0.05);
}

TEST(BondStrengthParams, BadInputNamesLineKeyValueAndWhatIsAllowed) {
  auto msg = error_of("bond_strength:\n  unflawed_min: 0.8\n  unflawed_max: 0.6\n");
  EXPECT_NE(msg.find("grain.yaml:2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("exceeds unflawed_max"), std::string::npos) << msg;
  msg = error_of("bond_strength:\n  scheme: constant\n  flaw_factor: 0.1\n");
  EXPECT_NE(msg.find("grain.yaml:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("not used by scheme: constant"), std::string::npos) << msg;
  msg = error_of("bond_strength:\n  scheme: list\n");
  EXPECT_NE(msg.find("needs a list of factors"), std::string::npos) << msg;
  msg = error_of("bond_strength:\n  scheme: list\n  factors: [1,\n    -2]\n");
  EXPECT_NE(msg.find("grain.yaml:4"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'-2'"), std::string::npos) << msg;
  msg = error_of("bond_strength:\n  factors: [1]\n");
  EXPECT_NE(msg.find("remove it, or set scheme: list"), std::string::npos) << msg;
  msg = error_of("bond_strength:\n  scheme: gamma\n");
  EXPECT_NE(msg.find("one of: constant, flaws, weibull, normal, list"), std::string::npos) << msg;
  msg = error_of("bond_strength:\n  flaw_factor: 1.5\n");
  EXPECT_NE(msg.find("out of range"), std::string::npos) << msg;
}
