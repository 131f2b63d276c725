// Malformed scenes get their messages (file:line, key, value, allowed), and a good scene builds
// the effects its sections name and nothing else.
#include "clastic/dem/io/scene.hpp"

#include <gtest/gtest.h>

#include <string>

using namespace clastic;
using namespace clastic::dem;

namespace {

const std::string kBase = R"(particles:
  lo: [0, 0, 0]
  hi: [0.01, 0.01, 0.01]
  balls:
    - [0.002, 0.005, 0.005, 0.001]
    - [0.005, 0.005, 0.005, 0.001]
contact: {kn: 1.0e4}
run: {steps: 10}
)";

std::string message_of(const std::string& text) {
  try {
    (void)read_scene(*InputFile::parse(text, "scene.yaml"));
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

} // namespace

TEST(Scene, GoodSceneEnablesOnlyNamedEffects) {
  const Scene sc = read_scene(*InputFile::parse(kBase, "scene.yaml"));
  EXPECT_EQ(sc.system.balls.size(), 2u);
  const Effects& fx = sc.system.effects();
  EXPECT_TRUE(fx.contact);
  EXPECT_FALSE(fx.tangential || fx.viscous || fx.gravity || fx.local_damping || fx.bonds);
  EXPECT_TRUE(sc.system.walls.empty());
  EXPECT_EQ(sc.run.n_steps, 10);
  const Scene g =
      read_scene(*InputFile::parse(kBase + "gravity: {}\ndamping: {alpha: 0.5}\n", "s"));
  EXPECT_TRUE(g.system.effects().gravity);
  EXPECT_TRUE(g.system.effects().local_damping);
}

TEST(Scene, UnknownKeyNamed) {
  const std::string m = message_of(kBase + "gravty: {gz: -9.81}\n");
  EXPECT_NE(m.find("gravty"), std::string::npos) << m;
  EXPECT_NE(m.find("scene.yaml:9"), std::string::npos) << m;
  const std::string m2 = message_of(kBase + "damping: {alpa: 0.5}\n");
  EXPECT_NE(m2.find("alpa"), std::string::npos) << m2;
}

TEST(Scene, TheOldBondStrengthKeyNamesItsNewName) {
  // Glossary: one name per quantity; `tensile_strength` of earlier scenes is `normal_strength`.
  const std::string m =
      message_of(kBase + "bonds: {kn: 1.0e4, ks: 1.0e4, tensile_strength: 1, shear_strength: 1}\n");
  EXPECT_NE(m.find("scene.yaml:9"), std::string::npos) << m;
  EXPECT_NE(m.find("bonds.tensile_strength"), std::string::npos) << m;
  EXPECT_NE(m.find("renamed to bonds.normal_strength"), std::string::npos) << m;
}

TEST(Scene, BadValueNamedWithAllowedRange) {
  const std::string m = message_of(kBase + "damping: {alpha: 1.5}\n");
  EXPECT_NE(m.find("damping.alpha"), std::string::npos) << m;
  EXPECT_NE(m.find("1.5"), std::string::npos) << m;
  const std::string m2 =
      message_of(std::string(kBase).replace(kBase.find("kn: 1.0e4"), 9, "kn: -3"));
  EXPECT_NE(m2.find("contact.kn"), std::string::npos) << m2;
  const std::string m3 = message_of(
      std::string(kBase).replace(kBase.find("{kn: 1.0e4}"), 11, "{kn: 1.0e4, friction: 0.5}"));
  EXPECT_NE(m3.find("ks > 0"), std::string::npos) << m3; // contact.kt was renamed ks (issue 18)
}

TEST(Scene, OverlappingBallsAreImpossibleGeometryNamingThem) {
  std::string t = kBase;
  t.replace(t.find("0.005, 0.005, 0.005"), 19, "0.0035, 0.005, 0.005");
  const std::string m = message_of(t);
  EXPECT_NE(m.find("impossible geometry"), std::string::npos) << m;
  EXPECT_NE(m.find("balls 0 and 1"), std::string::npos) << m;
}

TEST(Scene, IncompatibleSectionsNameBoth) {
  const std::string m = message_of(kBase + "gravity: {}\nperiodic: {rate_x: -1}\n");
  EXPECT_NE(m.find("gravity"), std::string::npos) << m;
  EXPECT_NE(m.find("periodic"), std::string::npos) << m;
  const std::string m2 = message_of(kBase + "time: {dt: 0, density_scaling: true}\n");
  EXPECT_NE(m2.find("density_scaling"), std::string::npos) << m2;
  EXPECT_NE(m2.find("automatic time step"), std::string::npos) << m2;
}

TEST(Scene, MissingFileNamed) {
  const std::string m = message_of("particles: {file: no_such_balls.csv}\ncontact: {kn: 1}\n"
                                   "run: {steps: 1}\n");
  EXPECT_NE(m.find("no_such_balls.csv"), std::string::npos) << m;
  EXPECT_NE(m.find("not found"), std::string::npos) << m;
  EXPECT_NE(m.find("particles.file"), std::string::npos) << m;
}

TEST(Scene, GeneratedBallsDoNotOverlapAndAreReproducible) {
  const std::string t = R"(particles:
  lo: [0, 0, 0]
  hi: [0.02, 0.02, 0.02]
  generate: {n: 200, radius_min: 0.0008, radius_max: 0.001, seed: 5}
contact: {kn: 1.0e4}
run: {steps: 1}
)";
  const Scene a = read_scene(*InputFile::parse(t, "g.yaml"));
  const Scene b = read_scene(*InputFile::parse(t, "g.yaml"));
  ASSERT_EQ(a.system.balls.size(), 200u);
  for (std::size_t i = 0; i < 200; ++i) {
    EXPECT_EQ(a.system.balls.x[i], b.system.balls.x[i]);
    for (int k = 0; k < 3; ++k) {
      EXPECT_GE(a.system.balls.x[i][k] - a.system.balls.r[i], 0.0);
      EXPECT_LE(a.system.balls.x[i][k] + a.system.balls.r[i], 0.02);
    }
    for (std::size_t j = i + 1; j < 200; ++j)
      EXPECT_GE(norm(a.system.balls.x[i] - a.system.balls.x[j]),
                a.system.balls.r[i] + a.system.balls.r[j]);
  }
  // A box too full for the request is an input error naming n.
  std::string full = t;
  full.replace(full.find("n: 200"), 6, "n: 9000");
  EXPECT_NE(message_of(full).find("particles.generate.n"), std::string::npos) << message_of(full);
}
