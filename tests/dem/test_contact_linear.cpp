// The linear contact kernel on its own: symmetry in the pair, the Coulomb limit, incremental
// shear rotated into the contact plane.
#include "clastic/dem/engine/contact_linear.hpp"

#include <gtest/gtest.h>

using namespace clastic::dem;

namespace {
constexpr LinearContact kLaw{2000.0, 2000.0 * 2 / 7, 2.0e4, 1.0e4, 0.5};
constexpr double kMeff = 0.5 * 1.309e-6;
constexpr double kDt = 1e-6;
} // namespace

TEST(LinearContact, SwappingThePairFlipsForcesAndKeepsTorques) {
  // Pair (i, j) and (j, i) must give opposite forces and the same torques on each ball
  // (a bond law of LAMMPS depended on the order; docs/architecture.md, "Kernels symmetric in
  // the pair").
  const Vec3 d{0.9e-3, 0.1e-3, -0.05e-3};
  const Vec3 vi{0.01, -0.02, 0.003}, vj{-0.004, 0.001, 0.02};
  const Vec3 wi{3, -1, 2}, wj{-2, 4, 1};
  const double ri = 0.5e-3, rj = 0.45e-3;
  Vec3 s_ij{}, s_ji{};
  for (int step = 0; step < 5; ++step) {
    ContactForce a, b;
    ASSERT_TRUE((linear_contact<true, true>(kLaw, d, ri, rj, vi, vj, wi, wj, kMeff, kDt, s_ij, a)));
    ASSERT_TRUE(
        (linear_contact<true, true>(kLaw, -d, rj, ri, vj, vi, wj, wi, kMeff, kDt, s_ji, b)));
    // Bitwise: every operation is mirrored exactly (negation is exact in IEEE arithmetic),
    // except sums of three terms taken in a different order; allow 4 ulp-scale relative error.
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(a.f[k], -b.f[k], 1e-14 * norm(a.f)) << k;
      // Torque on i: -ri nxft(a); as first member of the swapped pair j is i: -ri nxft(b).
      EXPECT_NEAR(a.nxft[k], b.nxft[k], 1e-14 * norm(a.nxft) + 1e-300) << k;
      EXPECT_NEAR(s_ij[k], -s_ji[k], 1e-14 * norm(s_ij)) << k;
    }
  }
}

TEST(LinearContact, NormalForceIsSpringPlusDashpotWithoutClamp) {
  const double ri = 0.5e-3, rj = 0.5e-3, delta = 1e-6;
  const Vec3 d{ri + rj - delta, 0, 0};
  Vec3 s{};
  ContactForce c;
  // Separating at 1 m/s: the dashpot pulls more than the spring pushes (no clamp).
  ASSERT_TRUE(
      (linear_contact<true, false>(kLaw, d, ri, rj, {1, 0, 0}, {}, {}, {}, kMeff, kDt, s, c)));
  const double expected = kLaw.kn * delta - kMeff * kLaw.gamma_n * 1.0;
  // The overlap r_i + r_j - |d| cancels: its rounding is ~eps (r_i + r_j) = 2.2e-19 m, i.e.
  // kn * 2.2e-19 = 4.4e-16 N on the spring term; 1e-15 N bounds it.
  EXPECT_NEAR(c.fn, expected, 1e-15);
  EXPECT_LT(c.fn, 0.0);
  EXPECT_DOUBLE_EQ(c.f.x, c.fn);
}

TEST(LinearContact, ShearSpringSlipsAtTheCoulombLimitAndStaysInThePlane) {
  const double r = 0.5e-3, delta = 2e-6;
  const Vec3 d{0, 0, 2 * r - delta}; // n = +z
  const LinearContact law{kLaw.kn, kLaw.ks, 0, 0, kLaw.friction};
  Vec3 s{};
  const Vec3 vi{0.01, 0.0, 0.0}; // steady sliding of i over j along x
  const double fn = law.kn * delta;
  double last_ft = 0;
  for (int step = 0; step < 2000; ++step) {
    ContactForce c;
    ASSERT_TRUE((linear_contact<false, true>(law, d, r, r, vi, {}, {}, {}, kMeff, kDt, s, c)));
    const double ft = std::hypot(c.f.x, c.f.y);
    EXPECT_LE(ft, law.friction * fn * (1 + 1e-12));
    EXPECT_EQ(s.z, 0.0);   // rotated into the contact plane
    EXPECT_LT(c.f.x, 0.0); // opposes the sliding
    last_ft = ft;
  }
  // Elastic until kt u = mu Fn (u = v t): 0.01 m/s reaches 1.75e-6 m in 175 steps < 2000.
  EXPECT_NEAR(last_ft, law.friction * fn, 1e-12 * fn);
  EXPECT_NEAR(std::abs(s.x), law.friction * fn / law.ks, 1e-12 * std::abs(s.x));
}

TEST(LinearContact, RelativeVelocityIncludesBothSpins) {
  // Two balls touching along x, both spinning about z: the contact points move in y with
  // r_i w_i + r_j w_j (n x (r_i w_i + r_j w_j), n = +x), and the shear grows accordingly.
  const double ri = 0.5e-3, rj = 0.3e-3;
  const Vec3 d{ri + rj - 1e-7, 0, 0};
  const Vec3 wi{0, 0, 10}, wj{0, 0, 20};
  Vec3 s{};
  ContactForce c;
  ASSERT_TRUE((linear_contact<false, true>(kLaw, d, ri, rj, {}, {}, wi, wj, kMeff, kDt, s, c)));
  // n x w = x x z = -y: the contact point of i moves towards -y.
  EXPECT_NEAR(s.y, -kDt * (ri * 10 + rj * 20), 1e-20);
  EXPECT_EQ(s.x, 0.0);
}

TEST(LinearContact, ViscousSlipLeavesTheSpringTheLimitLessTheDashpot) {
  // With a tangential dashpot, sliding puts the total F_t = -kt u - m_eff gamma_t v_t on the
  // Coulomb limit, and the history is rescaled so that it stays there (contact_linear.hpp; the
  // rescale of LAMMPS pair gran/hooke/history, whose shear history holds the spring's part):
  // after each slipping step the spring alone holds kt |u| = mu Fn - m_eff gamma_t |v_t|,
  // along the sliding. When the sliding stops the dashpot's share goes: F_t = -kt u, below the
  // limit by m_eff gamma_t |v_t|. Closed forms, not the kernel against itself.
  const double r = 0.5e-3, delta = 2e-6;
  const Vec3 d{0, 0, 2 * r - delta}; // n = +z
  const LinearContact law{kLaw.kn, kLaw.ks, 0, 1.0e4, kLaw.friction};
  const double fn = law.kn * delta, lim = law.friction * fn, v = 0.01;
  const double dash = kMeff * law.gamma_t * v; // 6.5e-5 N: 3 % of the limit
  Vec3 s{};
  int slipping = 0;
  for (int step = 0; step < 2000; ++step) {
    ContactForce c;
    ASSERT_TRUE(
        (linear_contact<true, true>(law, d, r, r, {v, 0, 0}, {}, {}, {}, kMeff, kDt, s, c)));
    const double ft = std::hypot(c.f.x, c.f.y);
    EXPECT_LE(ft, lim * (1 + 1e-12));
    EXPECT_LT(c.f.x, 0.0);
    if (ft > lim * (1 - 1e-12)) { // a slipping step
      ++slipping;
      EXPECT_NEAR(law.ks * s.x, lim - dash, 1e-12 * lim) << "step " << step;
    } else { // elastic: u = v (step + 1) dt, F_t = -kt u - m_eff gamma_t v
      EXPECT_NEAR(s.x, v * (step + 1) * kDt, 1e-12 * v * (step + 1) * kDt) << "step " << step;
      EXPECT_NEAR(c.f.x, -law.ks * s.x - dash, 1e-12 * lim) << "step " << step;
    }
    EXPECT_EQ(s.y, 0.0);
    EXPECT_EQ(s.z, 0.0);
  }
  // Elastic until kt u + m_eff gamma_t v = mu Fn: about 170 steps of the 2000.
  EXPECT_GT(slipping, 1500);
  // The sliding stops: the spring's force alone, below the limit by the dashpot's share, held.
  for (int step = 0; step < 3; ++step) {
    ContactForce c;
    ASSERT_TRUE((linear_contact<true, true>(law, d, r, r, {}, {}, {}, {}, kMeff, kDt, s, c)));
    EXPECT_NEAR(c.f.x, -(lim - dash), 1e-12 * lim) << "stopped, step " << step;
  }
}
