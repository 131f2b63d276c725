// e0 under an initial stress (e_control friction: sample_e_control.hpp, docs/soil-samples.md
// "e0 under an initial stress"), on the main job's demo make-up at 100 kPa (27 grains of 13
// balls, seed 7: examples/soil/prepare_e0_stress.yaml with other e0):
//  - a reachable e0 is met within e_tolerance by the sample after the grains' friction is
//    restored, every wall within the servo tolerance of the target, at rest by both criteria
//    measured afresh; the evaluations (mu_c, e) are those of a bisection and are in the
//    record; the same input gives the same sample and evaluations bit for bit;
//  - an e0 looser than the bracket's loose end is an InputError at sample.e0 that names e0 and
//    e at both ends of the bracket, after those two evaluations only.
// The window that the bracket reaches is a property of each placement (docs/soil-samples.md,
// "Map": the placement depends on e0), so it is not asserted: the first test asserts that e0
// lies between the e of its two ends (the precondition of the search) and the tolerances that
// the input declares; the second that e0 is beyond both ends by more than the tolerance.
#include "test_sample_fixture.hpp"

#include "clastic/core/error.hpp"
#include "clastic/core/input.hpp"
#include "clastic/core/record.hpp"
#include "clastic/dem/engine/measures.hpp"
#include "clastic/dem/samples/sample_prepare.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <unistd.h>

using namespace clastic;
using namespace clastic::dem;

namespace {

constexpr double kTarget = 1e5;

template <class T> bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

bool same_state(const System& a, const System& b) {
  bool walls = a.walls.size() == b.walls.size();
  for (std::size_t k = 0; walls && k < a.walls.size(); ++k)
    walls = a.walls[k].point == b.walls[k].point &&
            a.wall_states()[k].stress == b.wall_states()[k].stress;
  return walls && same_bits(a.balls.x, b.balls.x) && same_bits(a.balls.v, b.balls.v) &&
         same_bits(a.balls.w, b.balls.w) && same_bits(a.bonds.us, b.bonds.us) &&
         same_bits(a.bonds.alive, b.bonds.alive) &&
         same_bits(a.shear_history(), b.shear_history()) && a.dt() == b.dt() &&
         a.step_count() == b.step_count();
}

bool same_evaluations(const CompactionSearch& a, const CompactionSearch& b) {
  if (a.evaluations.size() != b.evaluations.size() || a.best != b.best) return false;
  for (std::size_t k = 0; k < a.evaluations.size(); ++k) {
    const auto &x = a.evaluations[k], &y = b.evaluations[k];
    if (std::memcmp(&x.friction, &y.friction, sizeof(double)) != 0 ||
        std::memcmp(&x.e, &y.e, sizeof(double)) != 0 ||
        std::memcmp(&x.e_compaction, &y.e_compaction, sizeof(double)) != 0 || x.steps != y.steps)
      return false;
  }
  return true;
}

/// The demo make-up (examples/soil/prepare_demo.yaml) at 100 kPa, e_control friction, with a
/// rest criterion 10 x looser in velocity (kinetic_tolerance 1e-6) to keep the test short: each
/// compaction ends where its creep at the stress falls below 1e-6 d per step instead of 1e-7
/// (on a 20-grain trial: 90,200 steps instead of 243,000, e 0.3477 against 0.3481).
PrepareSetup stressed_setup(double e0, double e_tolerance) {
  const std::string yaml =
      fmt::format("grain: {{lattice: hcp, cutoff_ratio: 1.0, ball_diameter: 1.0e-4, seed: 7}}\n"
                  "bond_strength: {{scheme: flaws, normal_strength: 5, shear_strength: 5}}\n"
                  "sample:\n"
                  "  n_grains: 27\n"
                  "  e0: {}\n"
                  "  initial_stress: {}\n"
                  "  e_tolerance: {}\n"
                  "  kinetic_tolerance: 1.0e-6\n"
                  "  expansion_steps: 2000\n"
                  "  relax_steps: 4000\n",
                  e0, kTarget, e_tolerance);
  auto f = InputFile::parse(yaml, "stressed_sample.yaml");
  return read_prepare_setup(*f);
}

} // namespace

TEST(PrepareE0Stress, ReachableE0IsMetAtTheStressAfterTheFrictionIsRestored) {
  // e0 = 0.25 with the default e_tolerance 0.005.
  const double e0 = 0.25, tol = 0.005;
  const PrepareSetup su = stressed_setup(e0, tol);
  std::vector<CompactionEvaluation> logged;
  const PreparedSample p =
      prepare_sample(su, {}, [&](const CompactionEvaluation& ev) { logged.push_back(ev); });
  const System& sys = p.sample.system;
  const CompactionSearch& c = p.compaction;
  const double mu_max = su.sample.compaction_friction_max;
  {
    SCOPED_TRACE("the search: the two ends, then midpoints of a bracket around e0");
    ASSERT_GE(c.evaluations.size(), 2u);
    EXPECT_TRUE(c.reachable);
    EXPECT_EQ(c.evaluations[0].friction, mu_max);
    EXPECT_EQ(c.evaluations[1].friction, 0.0);
    const double e_hi = c.evaluations[0].e, e_lo = c.evaluations[1].e;
    EXPECT_LT(std::min(e_hi, e_lo), e0) << "e0 must lie inside the window for this test";
    EXPECT_GT(std::max(e_hi, e_lo), e0) << "e0 must lie inside the window for this test";
    // Frictionless compaction packs denser than at the grains' friction (random close against
    // random loose packing): the orientation the bracket is expected to have.
    EXPECT_LT(e_lo, e_hi);
    double a = 0, b = mu_max, ea = e_lo;
    for (std::size_t k = 2; k < c.evaluations.size(); ++k) {
      EXPECT_EQ(c.evaluations[k].friction, 0.5 * (a + b)) << k;
      if ((c.evaluations[k].e - e0) * (ea - e0) > 0) {
        a = c.evaluations[k].friction;
        ea = c.evaluations[k].e;
      } else {
        b = c.evaluations[k].friction;
      }
    }
    EXPECT_LE(long(c.evaluations.size()), su.sample.compaction_evaluations);
    for (const auto& ev : c.evaluations)
      EXPECT_TRUE(ev.converged) << ev.friction;
    ASSERT_EQ(logged.size(), c.evaluations.size());
    for (std::size_t k = 0; k < logged.size(); ++k)
      EXPECT_EQ(logged[k].e, c.evaluations[k].e);
  }
  {
    SCOPED_TRACE("e0 met by the sample kept, after the grains' friction is restored");
    EXPECT_TRUE(c.met);
    const double e = macro_void_ratio(p.sample);
    EXPECT_LE(std::abs(e - e0), tol);
    EXPECT_EQ(e, c.kept().e);
    for (const auto& ev : c.evaluations)
      EXPECT_GE(std::abs(ev.e - e0), std::abs(e - e0)) << "a closer evaluation was not kept";
    // The grains' own contact law, not the compaction's.
    EXPECT_EQ(friction_of(sys.contact_law()), friction_of(su.grain.material.contact));
    EXPECT_EQ(std::get<LinearContact>(sys.contact_law()).ks,
              std::get<LinearContact>(su.grain.material.contact).ks);
    EXPECT_TRUE(sys.effects().tangential);
    // The time step within the critical one of the restored law (kt on: a step left from a
    // frictionless compaction would exceed it).
    EXPECT_LT(sys.dt(), sys.critical_time_step());
  }
  {
    SCOPED_TRACE("at the stress: every wall within stress_tolerance, servo-controlled");
    for (const auto& w : sys.walls) {
      EXPECT_TRUE(w.servo);
      EXPECT_EQ(w.target, kTarget);
    }
    for (const auto& ws : sys.wall_states()) {
      EXPECT_NEAR(ws.stress, kTarget, su.sample.stress_tolerance * kTarget);
      EXPECT_GT(ws.n_contacts, 0);
    }
  }
  {
    SCOPED_TRACE("at rest by both criteria, measured afresh (sample_prepare.hpp definitions)");
    sample_test::expect_at_rest(sys, su, p.sample.ball_diameter, /*require_contacts=*/true);
    ASSERT_EQ(p.stages.size(), 4u);
    for (const auto& st : p.stages)
      EXPECT_TRUE(st.converged) << st.name;
  }
  {
    SCOPED_TRACE("record: every evaluation's mu_c and e, the kept one");
    const std::string path = (std::filesystem::temp_directory_path() /
                              ("clastic_test_" + std::to_string(::getpid()) + "_e0stress.h5"))
                                 .string();
    {
      RecordWriter w(path, "sample");
      write_prepare_record(w, su, p);
      w.commit();
    }
    RecordReader r(path);
    const auto mu = r.reals("e_control/compaction_friction");
    const auto e = r.reals("e_control/e_macro");
    const auto ec = r.reals("e_control/e_compaction");
    ASSERT_EQ(mu.size(), c.evaluations.size());
    ASSERT_EQ(e.size(), c.evaluations.size());
    ASSERT_EQ(ec.size(), c.evaluations.size());
    for (std::size_t k = 0; k < mu.size(); ++k) {
      EXPECT_EQ(mu[k], c.evaluations[k].friction);
      EXPECT_EQ(e[k], c.evaluations[k].e);
      EXPECT_EQ(ec[k], c.evaluations[k].e_compaction);
    }
    EXPECT_EQ(r.reals("summary/compaction_friction").at(0), c.kept().friction);
    EXPECT_EQ(r.reals("summary/e_macro").at(0), macro_void_ratio(p.sample));
    std::filesystem::remove(path);
  }
  {
    SCOPED_TRACE("deterministic: the same input gives the same evaluations and sample bit for bit");
    const PreparedSample again = prepare_sample(su);
    EXPECT_TRUE(same_evaluations(again.compaction, c));
    EXPECT_TRUE(same_state(again.sample.system, sys));
  }
}

TEST(PrepareE0Stress, TooLooseE0IsAnInputErrorNamingBothEndsOfTheBracket) {
  // e0 = 0.5 (the paper's, and the demo's at zero stress): far looser than grains of 13 balls
  // with friction 0.5 hold at 100 kPa. The error must come after the two ends and name them.
  const double e0 = 0.5;
  const PrepareSetup su = stressed_setup(e0, 0.005);
  std::vector<CompactionEvaluation> logged;
  try {
    (void)prepare_sample(su, {}, [&](const CompactionEvaluation& ev) { logged.push_back(ev); });
    FAIL() << "an unreachable e0 gave a sample";
  } catch (const InputError& err) {
    const std::string msg = err.what();
    ASSERT_EQ(logged.size(), 2u) << msg;
    EXPECT_EQ(logged[0].friction, su.sample.compaction_friction_max);
    EXPECT_EQ(logged[1].friction, 0.0);
    EXPECT_LT(std::max(logged[0].e, logged[1].e) + su.sample.e_tolerance, e0);
    // The file and line of e0 (line 5 of the text), the key, the value, both ends.
    EXPECT_NE(msg.find("stressed_sample.yaml:5"), std::string::npos) << msg;
    EXPECT_EQ(err.key(), "sample.e0");
    EXPECT_EQ(err.value(), "0.5");
    EXPECT_NE(msg.find(fmt::format("e = {:.4f} with friction 0", logged[1].e)), std::string::npos)
        << msg;
    EXPECT_NE(msg.find(fmt::format("e = {:.4f} with compaction_friction_max", logged[0].e)),
              std::string::npos)
        << msg;
    EXPECT_NE(err.allowed().find(fmt::format("e0 <= {:.4f}", std::max(logged[0].e, logged[1].e) +
                                                                 su.sample.e_tolerance)),
              std::string::npos)
        << msg;
  }
}

// remove_unresisted_spin (sample_prepare.hpp) against its definition: the spin that none of a
// ball's interactions carrying a tangential force can act on is removed, the rest is kept bit
// for bit. A spin removed whole is exactly zero; a projection on a normal along an axis is exact
// but for the rounding of the unit normal (d / |d|: a few ulp), so those components are compared
// to 1e-12 of the spin and the energies to 1e-12 relative.
namespace {

constexpr double kR = 0.5e-4; // the grains' ball radius [m]

/// Balls of radius kR at `x` with spins `w`, bonds (a, b) at zero force (their current
/// distance, ks > 0), the grains' contact law with friction `mu`; init() builds the pair list.
System spin_system(const std::vector<Vec3>& x, const std::vector<Vec3>& w,
                   const std::vector<std::array<std::uint32_t, 2>>& bonds, double mu) {
  System s;
  for (std::size_t k = 0; k < x.size(); ++k)
    s.balls.add(std::int64_t(k), x[k], kR, 2650);
  for (const auto& [a, b] : bonds)
    s.bonds.add(a, b, norm(x[a] - x[b]), 4e6, 4e6, 1, 1);
  s.set_contact_law({4e6, 4e6, 0, 0, mu});
  s.set_time_step(1e-9);
  s.set_skin(1e-5);
  s.init();
  for (std::size_t k = 0; k < x.size(); ++k)
    s.balls.w[k] = w[k];
  return s;
}

double spin_energy(const System& s, const std::vector<std::size_t>& balls) {
  double e = 0;
  for (std::size_t b : balls)
    e += 0.5 * dot(s.balls.w[b], s.balls.w[b]) / s.balls.inv_i[b];
  return e;
}

const Vec3 kSpin{1e3, -2e3, 3e3}; // rad/s

void expect_spin(const Vec3& w, const Vec3& expected) {
  const double tol = 1e-12 * norm(kSpin);
  EXPECT_NEAR(w.x, expected.x, tol);
  EXPECT_NEAR(w.y, expected.y, tol);
  EXPECT_NEAR(w.z, expected.z, tol);
}

} // namespace

TEST(PrepareFreeSpin, ABallWithNothingThatResistsItsSpinLosesAllOfIt) {
  // Apart (no contact, no bond): nothing acts on either spin.
  System apart = spin_system({{0, 0, 0}, {4 * kR, 0, 0}}, {kSpin, -1.0 * kSpin}, {}, 0.5);
  const double e0 = spin_energy(apart, {0, 1});
  EXPECT_NEAR(remove_unresisted_spin(apart), e0, 1e-12 * e0);
  EXPECT_EQ(apart.balls.w[0], Vec3{});
  EXPECT_EQ(apart.balls.w[1], Vec3{});
  // Touching but frictionless (the compaction at mu_c = 0): a contact without tangential force
  // exerts no torque, so the spins are as free as apart.
  System smooth = spin_system({{0, 0, 0}, {0, 0, 1.9 * kR}}, {kSpin, kSpin}, {}, 0.0);
  ASSERT_EQ(smooth.pairs().size(), 1u);
  const double e1 = spin_energy(smooth, {0, 1});
  EXPECT_NEAR(remove_unresisted_spin(smooth), e1, 1e-12 * e1);
  EXPECT_EQ(smooth.balls.w[0], Vec3{});
  EXPECT_EQ(smooth.balls.w[1], Vec3{});
}

TEST(PrepareFreeSpin, OnlyTheTwistAboutALoneBondOrContactIsRemoved) {
  // An L of three bonded balls: ball 0 held by two bonds at right angles keeps its spin; balls
  // 1 and 2, each on one bond (along x and y), lose the component along it (n x w = 0 there).
  System ell = spin_system({{0, 0, 0}, {2 * kR, 0, 0}, {0, 2 * kR, 0}}, {kSpin, kSpin, kSpin},
                           {{0, 1}, {0, 2}}, 0.5);
  const double i1 = 1.0 / ell.balls.inv_i[1], i2 = 1.0 / ell.balls.inv_i[2];
  const double twist = 0.5 * i1 * kSpin.x * kSpin.x + 0.5 * i2 * kSpin.y * kSpin.y;
  EXPECT_NEAR(remove_unresisted_spin(ell), twist, 1e-12 * twist);
  EXPECT_EQ(ell.balls.w[0], kSpin);
  expect_spin(ell.balls.w[1], {0, kSpin.y, kSpin.z});
  expect_spin(ell.balls.w[2], {kSpin.x, 0, kSpin.z});
  // A frictional contact along z (no bond): the twist about z goes, rolling about x and y stays.
  System rough = spin_system({{0, 0, 0}, {0, 0, 1.9 * kR}}, {kSpin, kSpin}, {}, 0.5);
  ASSERT_TRUE(rough.effects().tangential);
  const double ez = 0.5 * (1.0 / rough.balls.inv_i[0]) * kSpin.z * kSpin.z * 2;
  EXPECT_NEAR(remove_unresisted_spin(rough), ez, 1e-12 * ez);
  expect_spin(rough.balls.w[0], {kSpin.x, kSpin.y, 0});
  expect_spin(rough.balls.w[1], {kSpin.x, kSpin.y, 0});
}
