// Sample preparation as the seed paper does it (sample_prepare.hpp, docs/soil-samples.md), on
// 20 grains of 13 balls (test_sample_fixture.hpp):
//  - initial_stress 0 (the paper's setting): the sample stays in the box of e0, e = e0 to
//    rounding, every ball inside the box, no bond broken, at rest by both criteria, its contacts
//    counted, the same bit for bit for a seed, and its file steps like it;
//  - initial_stress > 0 with e_control none: the servo walls carry the stress, the sample is at
//    rest, the wall stress equals the Love-Weber stress, and the walls moved in the direction
//    the stage-3 wall stresses ask for;
//  - the same sample for any thread count.
// Each preparation runs once in the test case that checks it (ctest runs each case in a process
// of its own).
#include "test_sample_fixture.hpp"

#include "clastic/core/record.hpp"
#include "clastic/dem/crush/crush.hpp"
#include "clastic/dem/engine/measures.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include <unistd.h>

using namespace clastic;
using namespace clastic::dem;
using sample_test::kSmallGrainBalls;
using sample_test::kSmallGrainBonds;

namespace {

template <class T> bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

/// The same state bit for bit, value by value: balls, bonds, contacts and their shear history,
/// walls, time step and clock. (Not the save_state bytes: they hold the padding of the structs
/// written whole, which is not initialised and differs from run to run.)
bool same_state(const System& a, const System& b) {
  bool walls = a.walls.size() == b.walls.size();
  for (std::size_t k = 0; walls && k < a.walls.size(); ++k)
    walls = a.walls[k].point == b.walls[k].point && a.walls[k].servo == b.walls[k].servo &&
            a.wall_states()[k].stress == b.wall_states()[k].stress;
  return walls && same_bits(a.balls.x, b.balls.x) && same_bits(a.balls.v, b.balls.v) &&
         same_bits(a.balls.w, b.balls.w) && same_bits(a.balls.f, b.balls.f) &&
         same_bits(a.balls.t, b.balls.t) && same_bits(a.bonds.us, b.bonds.us) &&
         same_bits(a.bonds.alive, b.bonds.alive) &&
         same_bits(a.bonds.normal_strength, b.bonds.normal_strength) &&
         same_bits(a.pairs().i, b.pairs().i) && same_bits(a.pairs().j, b.pairs().j) &&
         same_bits(a.shear_history(), b.shear_history()) && a.dt() == b.dt() &&
         a.step_count() == b.step_count() && a.time() == b.time();
}

std::string temp_path(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("clastic_test_" + std::to_string(::getpid()) + "_" + name))
      .string();
}

/// Checks shared by both samples: make-up, stages, strong bonds, final strengths, equilibrium.
void expect_well_made(const PreparedSample& p, const PrepareSetup& su) {
  const Sample& s = p.sample;
  const System& sys = s.system;
  const int n = su.sample.n_grains;
  {
    SCOPED_TRACE("every stage reaches its equilibrium criterion");
    ASSERT_EQ(p.stages.size(), 4u);
    for (const auto& st : p.stages)
      EXPECT_TRUE(st.converged) << st.name;
    for (std::size_t k = 1; k < 4; ++k) {
      EXPECT_LT(p.stages[k].residual, su.sample.tolerance) << p.stages[k].name;
      EXPECT_LE(p.stages[k].kinetic_energy, p.stages[k].kinetic_limit) << p.stages[k].name;
      EXPECT_GT(p.stages[k].kinetic_limit, 0.0);
    }
  }
  {
    SCOPED_TRACE("grains, balls, bonds, walls");
    EXPECT_EQ(s.n_grains, n);
    EXPECT_EQ(sys.balls.size(), std::size_t(n) * kSmallGrainBalls);
    EXPECT_EQ(sys.bonds.size(), std::size_t(n) * kSmallGrainBonds);
    EXPECT_DOUBLE_EQ(s.grain_diameter, 3 * s.ball_diameter); // HCP cutoff d: D = 3 d
    long wrong_grain = 0;
    for (std::size_t b = 0; b < sys.balls.size(); ++b)
      wrong_grain += sys.balls.grain[b] != std::int32_t(b / kSmallGrainBalls);
    EXPECT_EQ(wrong_grain, 0);
    for (int a = 0; a < 3; ++a) {
      EXPECT_EQ(sys.walls[std::size_t(2 * a)].normal[a], 1.0);
      EXPECT_EQ(sys.walls[std::size_t(2 * a + 1)].normal[a], -1.0);
    }
  }
  {
    SCOPED_TRACE("at rest now: both equilibrium criteria, measured afresh");
    sample_test::expect_at_rest(sys, su, s.ball_diameter, /*require_contacts=*/false);
  }
  {
    SCOPED_TRACE("strong bonds break nothing; final strengths are the scheme's");
    EXPECT_EQ(p.stages[2].bonds_broken, 0);
    std::size_t k = 0;
    long mismatched = 0;
    for (int g = 0; g < n; ++g) {
      const BondStrengths bs =
          draw_bond_strengths(su.bonds, kSmallGrainBonds, population_seed(su.seed, g));
      for (std::size_t b = 0; b < std::size_t(kSmallGrainBonds); ++b, ++k)
        mismatched += sys.bonds.normal_strength[k] != bs.normal_strength[b] ||
                      sys.bonds.shear_strength[k] != bs.shear_strength[b] ||
                      sys.bonds.grain[k] != g;
    }
    EXPECT_EQ(mismatched, 0);
    EXPECT_EQ(long(sys.bonds.size() - sys.bonds.n_intact()), p.stages[3].bonds_broken);
  }
  {
    SCOPED_TRACE("contacts as reported: recounted from the pair list and the walls");
    long gg = 0, wall = 0;
    for (std::size_t q = 0; q < sys.pairs().size(); ++q) {
      const auto i = sys.pairs().i[q], j = sys.pairs().j[q];
      const double rs = sys.balls.r[i] + sys.balls.r[j];
      gg += norm(sys.pair_separation(q)) < rs && sys.balls.grain[i] != sys.balls.grain[j];
    }
    for (const auto& ws : sys.wall_states())
      wall += ws.n_contacts;
    EXPECT_EQ(p.contacts.grain_grain, gg);
    EXPECT_EQ(p.contacts.wall, wall);
  }
}

/// Servo walls at the initial stress, each with contacts, and the Love-Weber stress equal to
/// the walls' mean.
void expect_servo_equilibrium(const System& sys, const PrepareSetup& su, double target) {
  {
    SCOPED_TRACE("every wall at the initial stress");
    for (const auto& ws : sys.wall_states()) {
      EXPECT_NEAR(ws.stress, target, su.sample.stress_tolerance * target);
      EXPECT_GT(ws.n_contacts, 0);
    }
  }
  {
    SCOPED_TRACE("wall stress = Love-Weber stress with the wall contacts");
    // In static equilibrium the Love-Weber sum over every contact equals the boundary average
    // (Christoffersen et al. 1981); out of balance by the unbalanced ratio (< 0.5 %) and the
    // kinetic part (negligible at rest), 2 % bounds the difference.
    const Vec3 L = box_size(sys);
    const Measures m = measure(sys, L.x * L.y * L.z);
    double wall_mean = 0;
    for (const auto& ws : sys.wall_states())
      wall_mean += ws.stress / 6;
    const double p_lw = (m.stress[0] + m.stress[1] + m.stress[2] + m.stress_walls[0] +
                         m.stress_walls[1] + m.stress_walls[2]) /
                        3;
    EXPECT_NEAR(p_lw, wall_mean, 0.02 * target);
  }
}

} // namespace

TEST(SamplePrepare, ZeroInitialStressLeavesTheSampleAtRestInTheE0Box) {
  const PrepareSetup su = sample_test::small_setup(20, 5, 0.0);
  const PreparedSample p = prepare_sample(su);
  expect_well_made(p, su);
  const System& sys = p.sample.system;
  const double d = p.sample.ball_diameter;
  {
    SCOPED_TRACE("e = e0: the walls never left the e0 box");
    // e0 -> edge (cube root) -> box volume -> e: a few roundings of 1e-16 each.
    EXPECT_NEAR(macro_void_ratio(p.sample), 0.5, 1e-12);
    for (const auto& w : sys.walls)
      EXPECT_FALSE(w.servo);
    const double edge = box_edge_for(20, p.sample.grain_diameter, 0.5);
    const Vec3 L = box_size(sys);
    for (int a = 0; a < 3; ++a)
      EXPECT_EQ(L[a], edge);
  }
  {
    SCOPED_TRACE("every ball inside the box");
    // A ball may press into a wall by delta = F / kn_wall. At rest with no applied stress the
    // only wall forces are those the frictional grains lock in; 1e-3 d (a force of kn 1e-4 m
    // 1e-3 = 0.4 N, 8 % of the unflawed bond strength) bounds them loosely and still catches
    // any ball past a wall (a ball that left the box is a whole d beyond it).
    long outside = 0;
    double deepest = 0;
    for (std::size_t b = 0; b < sys.balls.size(); ++b)
      for (int a = 0; a < 3; ++a) {
        const double x = sys.balls.x[b][a], r = sys.balls.r[b];
        const double lo = sys.walls[std::size_t(2 * a)].point[a];
        const double hi = sys.walls[std::size_t(2 * a + 1)].point[a];
        outside += !(x > lo && x < hi);
        deepest = std::max({deepest, lo - (x - r), (x + r) - hi});
      }
    EXPECT_EQ(outside, 0);
    EXPECT_LT(deepest, 1e-3 * d);
  }
  {
    SCOPED_TRACE("no bond broken anywhere");
    EXPECT_EQ(sys.bonds.n_intact(), sys.bonds.size());
  }
  {
    SCOPED_TRACE("record: the contacts and the criterion");
    const std::string path = temp_path("e0box.h5");
    {
      RecordWriter w(path, "sample");
      write_prepare_record(w, su, p);
      w.commit();
    }
    RecordReader r(path);
    EXPECT_EQ(r.layout_problems(), std::vector<std::string>{}); // docs/records.md, layout 2
    EXPECT_EQ(r.integers("summary/n_grain_contacts").at(0), std::int64_t(p.contacts.grain_grain));
    EXPECT_EQ(r.integers("summary/n_wall_contacts").at(0), std::int64_t(p.contacts.wall));
    EXPECT_EQ(r.integer_attribute("/", "seed"), std::int64_t(p.sample.seed));
    EXPECT_EQ(r.shape("final/bonds/ball_id"),
              (std::vector<std::size_t>{p.sample.system.bonds.size(), 2}));
    EXPECT_EQ(r.reals("summary/e_macro").at(0), macro_void_ratio(p.sample));
    EXPECT_EQ(r.reals("stages/kinetic_energy_limit").size(), 4u);
    std::filesystem::remove(path);
  }
  {
    SCOPED_TRACE("deterministic by seed: a second preparation is the same bit for bit");
    const PreparedSample again = prepare_sample(su);
    EXPECT_TRUE(same_state(again.sample.system, sys));
  }
  {
    SCOPED_TRACE("sample file round trip: the loaded sample is the same state bit for bit");
    const std::string path = temp_path("e0box.sample");
    write_sample(path, p.sample);
    const Sample back = read_sample(path);
    std::filesystem::remove(path);
    EXPECT_TRUE(same_state(back.system, sys));
    EXPECT_EQ(macro_void_ratio(back), macro_void_ratio(p.sample));
  }
}

TEST(SamplePrepare, ServoWallsCarryTheInitialStressAtRest) {
  // e_control none: the servo walls alone, from the e0 box at the grains' friction (the friction
  // control that meets e0 is tested in test_prepare_e0_stress.cpp).
  const double target = 1e5;
  PrepareSetup su = sample_test::small_setup(20, 5, target);
  su.sample.e_control = SampleSpec::EControl::None;
  const PreparedSample p = prepare_sample(su);
  expect_well_made(p, su);
  expect_servo_equilibrium(p.sample.system, su, target);
  {
    SCOPED_TRACE("the walls moved as the stage-3 stresses ask: e moves away from e0 one way");
    // The servo moves a wall inward while its stress is below the target and outward above it
    // (walls.hpp). Where every wall of the e0 box carried less than the target at the end of
    // stage 3, the box closes (e < e0); where every wall carried more, it opens (e > e0).
    const auto& h = p.history;
    std::size_t last3 = 0;
    for (std::size_t r = 0; r < h.stage.size(); ++r)
      if (h.stage[r] == 2) last3 = r;
    int below = 0, above = 0;
    for (std::size_t k = 0; k < 6; ++k) {
      below += h.sigma_wall[6 * last3 + k] < target;
      above += h.sigma_wall[6 * last3 + k] > target;
    }
    const double e = macro_void_ratio(p.sample);
    EXPECT_TRUE(below == 6 || above == 6) << "mixed stage-3 wall stresses: the test needs a "
                                             "sample whose e0 box is loose or tight";
    if (below == 6) {
      EXPECT_LT(e, 0.5);
    }
    if (above == 6) {
      EXPECT_GT(e, 0.5);
    }
    EXPECT_NEAR(p.history.e_macro.back(), e, 1e-12); // the last check is the final state
  }
}

TEST(SamplePrepare, DragOnGrainsInFlightShortensTheStrongBondStageOfALooseBox) {
  // initial_stress 0: the strong-bond stage cycles until grains that no contact slows have
  // drifted to rest (docs/soil-samples.md, "Grains in flight"). relax_drag 1e5 1/s slows them
  // (speed x exp(-1) in 1e-5 s, about 3000 steps here): the stage ends in a fraction of the
  // steps, the sample is well made and at rest by both criteria, e = e0, and the drag is gone
  // from the sample's engine (a protocol setting: the laboratory must not inherit it).
  PrepareSetup su = sample_test::small_setup(20, 5, 0.0);
  const PreparedSample plain = prepare_sample(su);
  su.sample.relax_drag = 1e5;
  const PreparedSample p = prepare_sample(su);
  expect_well_made(p, su);
  EXPECT_NEAR(macro_void_ratio(p.sample), 0.5, 1e-12);
  EXPECT_EQ(p.sample.system.drag(), 0.0);
  EXPECT_LT(p.stages[2].steps, plain.stages[2].steps / 3)
      << "with drag " << p.stages[2].steps << ", without " << plain.stages[2].steps;
  EXPECT_GE(p.stages[2].steps, su.sample.relax_steps); // the stiffness ramp runs whole
}

TEST(SamplePrepare, HertzMindlinGrainsComeToRestAtTheInitialStress) {
  // grain.law hertz_mindlin (quartz-like E = 7e10 Pa, nu 0.25): the preparation's stiffness
  // ramp scales Young's modulus, its frictionless stages drop the friction only, the walls are
  // of the balls' material and the servo gain and rest criterion count the law's free
  // stiffness (contact_law.hpp). The checks are the linear sample's: every stage at rest, the
  // strengths the scheme's, every wall at the stress, wall stress = Love-Weber stress.
  const double target = 1e5;
  std::string y = sample_test::small_sample_yaml(12, 5, target);
  y.replace(y.find("grain:\n"), 7,
            "grain:\n  law: hertz_mindlin\n  young_modulus: 7.0e10\n  poisson_ratio: 0.25\n");
  auto f = InputFile::parse(y, "small_hertz.yaml");
  PrepareSetup su = read_prepare_setup(*f);
  su.sample.e_control = SampleSpec::EControl::None;
  const PreparedSample p = prepare_sample(su);
  expect_well_made(p, su);
  const System& sys = p.sample.system;
  ASSERT_TRUE(std::holds_alternative<HertzMindlinContact>(sys.contact_law()));
  const auto& law = std::get<HertzMindlinContact>(sys.contact_law());
  EXPECT_EQ(law.young, 7.0e10); // the ramp ends at the grains' own modulus
  EXPECT_EQ(law.friction, 0.5); // and friction
  expect_servo_equilibrium(sys, su, target);
}

namespace {
System sample_on(int threads, std::uint64_t seed) {
  omp_set_num_threads(threads);
  PreparedSample p = sample_test::quick_sample(seed, 64);
  omp_set_num_threads(omp_get_num_procs());
  return std::move(p.sample.system);
}
} // namespace

TEST(SamplePrepare, SameSeedGivesTheSameSampleForAnyThreadCount) {
  // Stages cut short (quick_sample): the comparison needs every kind of step, not equilibrium.
  const System one = sample_on(1, 9), two = sample_on(2, 9);
  EXPECT_TRUE(same_state(one, two));
  EXPECT_FALSE(same_state(one, sample_on(1, 10)));
}
