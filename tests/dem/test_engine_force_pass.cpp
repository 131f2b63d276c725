// The vectorised force pass (System::contact_pass, linear_contact_batch) against the scalar
// kernel and pass it replaces: the same IEEE operations in the same order, so bitwise equal
// results, for every combination of the viscous and tangential effects, for a ball whose listed
// pairs overflow one batch, and for any number of threads.
#include "clastic/core/error.hpp"
#include "clastic/dem/engine/contact_linear_batch.hpp"
#include "clastic/dem/engine/system.hpp"

#include "dem_fixtures.hpp"

#include <gtest/gtest.h>
#include <omp.h>

#include <random>
#include <string>
#include <vector>

using namespace clastic::dem;

namespace {

constexpr LinearContact kLaw{2000.0, 2000.0 * 2 / 7, 2.0e4, 1.0e4, 0.5};
constexpr double kDt = 1e-6;

// Random touching contacts; the shear history is drawn up to 4x the length at which the spring
// alone reaches the Coulomb limit, so that both sticking and sliding lanes occur.
template <bool V, bool T> void check_batch(std::uint64_t seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  const int m = ContactBatch::kSize - 3; // a partial batch: the tail lanes must not matter
  ContactBatch b;
  struct In {
    Vec3 d, vi, vj, wi, wj, u;
    double ri, rj, meff;
  };
  std::vector<In> in(m);
  for (int k = 0; k < m; ++k) {
    In& c = in[k];
    c.ri = 0.5e-3 * (0.8 + 0.4 * pos(g));
    c.rj = 0.5e-3 * (0.8 + 0.4 * pos(g));
    Vec3 dir{u(g), u(g), u(g)};
    dir = dir * (1.0 / norm(dir));
    const double overlap = 1e-5 * pos(g) + 1e-9; // up to 1 % of a radius
    c.d = (c.ri + c.rj - overlap) * dir;
    c.vi = {0.01 * u(g), 0.01 * u(g), 0.01 * u(g)};
    c.vj = {0.01 * u(g), 0.01 * u(g), 0.01 * u(g)};
    c.wi = {10 * u(g), 10 * u(g), 10 * u(g)};
    c.wj = {10 * u(g), 10 * u(g), 10 * u(g)};
    const double slip_len = kLaw.friction * kLaw.kn * overlap / kLaw.ks;
    c.u = (4 * slip_len * pos(g)) * Vec3{u(g), u(g), u(g)};
    c.meff = 0.5 * 1.309e-6 * (0.5 + pos(g));
    b.dx[k] = c.d.x, b.dy[k] = c.d.y, b.dz[k] = c.d.z, b.rs[k] = c.ri + c.rj;
    const Vec3 vr = c.vi - c.vj, ws = c.ri * c.wi + c.rj * c.wj;
    b.vx[k] = vr.x, b.vy[k] = vr.y, b.vz[k] = vr.z;
    b.wx[k] = ws.x, b.wy[k] = ws.y, b.wz[k] = ws.z;
    b.ux[k] = c.u.x, b.uy[k] = c.u.y, b.uz[k] = c.u.z;
    b.meff[k] = c.meff;
  }
  linear_contact_batch<V, T>(kLaw, kDt, m, b);
  int n_slip = 0;
  for (int k = 0; k < m; ++k) {
    const In& c = in[k];
    Vec3 us = c.u;
    ContactForce cf;
    ASSERT_TRUE(
        (linear_contact<V, T>(kLaw, c.d, c.ri, c.rj, c.vi, c.vj, c.wi, c.wj, c.meff, kDt, us, cf)));
    // Bitwise: EXPECT_EQ on doubles compares exactly.
    EXPECT_EQ(b.fx[k], cf.f.x) << k;
    EXPECT_EQ(b.fy[k], cf.f.y) << k;
    EXPECT_EQ(b.fz[k], cf.f.z) << k;
    if constexpr (T) {
      EXPECT_EQ(b.tx[k], cf.nxft.x) << k;
      EXPECT_EQ(b.ty[k], cf.nxft.y) << k;
      EXPECT_EQ(b.tz[k], cf.nxft.z) << k;
      EXPECT_EQ(b.ux[k], us.x) << k;
      EXPECT_EQ(b.uy[k], us.y) << k;
      EXPECT_EQ(b.uz[k], us.z) << k;
      // Sliding: |F_t| = |n x F_t| sits on mu |F_n| (to rounding).
      if (std::abs(norm(cf.nxft) - kLaw.friction * std::abs(cf.fn)) < 1e-9 * std::abs(cf.fn))
        ++n_slip;
    }
  }
  if constexpr (T) {
    EXPECT_GT(n_slip, m / 10) << "too few sliding contacts to test the Coulomb branch";
    EXPECT_LT(n_slip, m - m / 10) << "too few sticking contacts";
  }
}

// A loose periodic packing with a large skin: the first balls list more than one batch of
// pairs (j > i within r_i + r_j + skin), so contact_pass splits them over batches.
System packing(bool energy) {
  System s;
  const double l = 9.6e-3; // 3 cells of 3 mm after the 4 % compression
  s.box = clastic::dem::testing::periodic_cube(l);
  s.balls = clastic::dem::testing::random_balls(1500, s.box, 0.15e-3, 0.25e-3, 41, 10.0);
  s.set_contact_law(kLaw);
  s.set_time_step(kDt);
  s.set_skin(2.5e-3);
  // Compress 4 % in 300 steps; at up to 10 m/s balls travel half the skin in 125 steps, so
  // the list is rebuilt (history carried over) while contacts form, slide and open.
  s.set_box_velocity(-0.04 * l / (300 * kDt) * Vec3{1, 1, 1});
  s.set_energy_tracking(energy);
  s.set_min_parallel(0);
  return s;
}

void expect_same_state(const System& a, const System& b) {
  ASSERT_EQ(a.balls.size(), b.balls.size());
  for (std::size_t k = 0; k < a.balls.size(); ++k) {
    ASSERT_EQ(a.balls.x[k], b.balls.x[k]) << k;
    ASSERT_EQ(a.balls.v[k], b.balls.v[k]) << k;
    ASSERT_EQ(a.balls.w[k], b.balls.w[k]) << k;
    ASSERT_EQ(a.balls.f[k], b.balls.f[k]) << k;
    ASSERT_EQ(a.balls.t[k], b.balls.t[k]) << k;
  }
  ASSERT_EQ(a.pairs().size(), b.pairs().size());
  for (std::size_t q = 0; q < a.pairs().size(); ++q) {
    ASSERT_EQ(a.shear_history()[q], b.shear_history()[q]) << q;
    ASSERT_EQ(a.pair_reaction()[q].f, b.pair_reaction()[q].f) << q;
    ASSERT_EQ(a.pair_reaction()[q].t, b.pair_reaction()[q].t) << q;
  }
}

std::size_t max_pairs_per_ball(const System& s) {
  std::size_t most = 0;
  for (std::size_t b = 0; b + 1 < s.pairs().first.size(); ++b)
    most = std::max<std::size_t>(most, s.pairs().first[b + 1] - s.pairs().first[b]);
  return most;
}

std::size_t n_touching(const System& s) {
  std::size_t c = 0;
  for (const auto& rq : s.pair_reaction())
    c += rq.f == Vec3{} ? 0 : 1;
  return c;
}

} // namespace

TEST(EngineContactBatch, BitwiseEqualToTheScalarKernel) {
  check_batch<false, false>(1);
  check_batch<true, false>(2);
  check_batch<false, true>(3);
  check_batch<true, true>(4);
}

TEST(EngineForcePass, BatchedPassEqualsTheScalarPassBitwise) {
  // With the energy ledger on, System runs the scalar per-pair pass (force_pass); without it
  // the batched one (contact_pass). Nothing else differs: the states must agree bit for bit.
  const int saved = omp_get_max_threads();
  omp_set_num_threads(2);
  System a = packing(false), b = packing(true);
  a.init();
  b.init();
  ASSERT_GT(max_pairs_per_ball(a), std::size_t(ContactBatch::kSize));
  a.run(200);
  b.run(200);
  omp_set_num_threads(saved);
  clastic::dem::testing::expect_threads(a, 2);
  clastic::dem::testing::expect_threads(b, 2);
  EXPECT_GT(a.n_rebuilds(), 1);
  EXPECT_GT(n_touching(a), std::size_t(100)); // a loose gas, but contacts to compare
  EXPECT_GT(b.energy().friction, 0.0);        // sliding happened
  expect_same_state(a, b);
}

TEST(EngineForcePass, BatchedPassIsThreadCountIndependent) {
  const int saved = omp_get_max_threads();
  System a = packing(false), b = packing(false);
  omp_set_num_threads(1);
  a.init();
  a.run(200);
  omp_set_num_threads(2);
  b.init();
  b.run(200);
  omp_set_num_threads(saved);
  clastic::dem::testing::expect_threads(b, 2);
  expect_same_state(a, b);
}

// For both passes (batched; scalar with the ledger on): the packing run 200 steps on one thread,
// and on three threads by `three` (which sets b up, inits and runs it 200 steps), must end in
// the same state bit for bit, ledgers included.
template <class Run> void expect_three_threads_match_one(Run&& three) {
  const int saved = omp_get_max_threads();
  for (const bool energy : {false, true}) {
    SCOPED_TRACE(energy ? "scalar pass (energy ledger on)" : "batched pass");
    System a = packing(energy), b = packing(energy);
    omp_set_num_threads(1);
    a.init();
    a.run(200);
    omp_set_num_threads(3);
    three(b);
    omp_set_num_threads(saved);
    clastic::dem::testing::expect_threads(b, 3);
    expect_same_state(a, b);
    if (energy) {
      EXPECT_EQ(a.energy().friction, b.energy().friction);
      EXPECT_EQ(a.energy().viscous, b.energy().viscous);
    }
  }
}

// Three ranges of balls: the random packing lists pairs whose second member lies one or two
// ranges beyond the first's (cross pairs evaluated before the barrier, their reactions summed
// first by the later range).
TEST(EngineForcePass, ThreeThreadsGiveTheOneThreadStateForBothPasses) {
  expect_three_threads_match_one([](System& b) {
    b.init();
    // Pairs spanning more than one range exist (a third of the balls per range).
    std::size_t far = 0;
    const std::size_t third = b.balls.size() / 3;
    for (std::size_t q = 0; q < b.pairs().size(); ++q)
      far += (b.pairs().j[q] / third) >= (b.pairs().i[q] / third) + 2 ? 1 : 0;
    EXPECT_GT(far, std::size_t(0));
    b.run(200);
  });
}

// The thread ranges move for speed (set_thread_balance), so the state must not depend on them:
// an empty range, a range of a few balls and a range holding nearly all, and ranges changed in
// mid-run.
TEST(EngineForcePass, UnevenEmptyAndMovedThreadRangesGiveTheOneThreadState) {
  expect_three_threads_match_one([](System& b) {
    const std::size_t n = b.balls.size();
    b.set_thread_split({0, 0, 7, n});
    b.init();
    b.run(70);
    EXPECT_EQ(b.thread_split(), (std::vector<std::size_t>{0, 0, 7, n}));
    b.set_thread_split({0, n - 40, n - 40, n});
    b.run(70);
    b.set_thread_split({0, n / 5, n / 2, n});
    b.run(60);
  });
}

TEST(EngineForcePass, AThreadSplitThatDoesNotCoverTheBallsIsRejected) {
  System s = packing(false);
  const std::size_t n = s.balls.size();
  for (const auto& bad :
       {std::vector<std::size_t>{0}, std::vector<std::size_t>{1, n},
        std::vector<std::size_t>{0, n - 1}, std::vector<std::size_t>{0, 9, 5, n}}) {
    try {
      s.set_thread_split(bad);
      ADD_FAILURE() << "accepted a split of " << bad.size() << " entries";
    } catch (const clastic::NumericalError& e) {
      EXPECT_NE(std::string(e.what()).find("thread split"), std::string::npos) << e.what();
    }
  }
}
