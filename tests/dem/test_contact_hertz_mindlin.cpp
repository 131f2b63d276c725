// The Hertz-Mindlin law of the contact-law slot (contact_hertz_mindlin.hpp) against closed
// forms: F_n = 4/3 E* sqrt(R*) delta^1.5 (Hertz 1882; Johnson 1985, sec. 4.2), the impact
// duration t_c = 2.868 (m*^2 / (R* E*^2 v0))^(1/5) (Johnson 1985, sec. 11.4) for two balls and
// a ball on a wall, the declared restitution with Tsuji damping, the Mindlin tangential
// stiffness 8 G* sqrt(R* delta); symmetry under swapping the pair; batch == scalar bitwise;
// a scene run and a checkpoint resume with the law chosen in the scene file.
#include "clastic/dem/engine/contact_law.hpp"
#include "clastic/dem/engine/system.hpp"
#include "clastic/dem/io/checkpoint.hpp"
#include "clastic/dem/io/run.hpp"
#include "clastic/dem/io/scene.hpp"

#include <fmt/format.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <numbers>
#include <random>

using namespace clastic;
using namespace clastic::dem;

namespace {

constexpr double kE = 7.0e10, kNu = 0.25;
const double kEstar = kE / (2 * (1 - kNu * kNu));
const double kGstar = kE / (4 * (2 - kNu) * (1 + kNu));

double mass(double r, double rho) {
  return rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
}

struct Impact {
  double duration = 0, restitution = 0;
};

// Ball 0 (and ball 1, or a wall at z = 0 when wall is true) approach at relative speed v0; the
// contact's start and end are interpolated between steps as in test_impact.cpp.
Impact run_impact(const HertzMindlinContact& law, double ri, double rj, double v0, double dt,
                  bool wall) {
  System s;
  if (wall) {
    s.balls.add(0, {0, 0, ri + 1e-7}, ri, 2500.0, {0, 0, -v0});
    Wall w;
    w.point = {0, 0, 0};
    w.normal = {0, 0, 1};
    w.kn = 1e6;
    s.walls.push_back(w);
  } else {
    s.balls.add(0, {0, 0, 0}, ri, 2500.0, {0.5 * v0, 0, 0});
    s.balls.add(1, {ri + rj + 1e-7, 0, 0}, rj, 2000.0, {-0.5 * v0, 0, 0});
  }
  s.set_contact_law(law);
  s.set_time_step(dt);
  s.set_skin(0.2 * ri);
  s.init();
  auto overlap = [&] {
    return wall ? ri - s.balls.x[0].z : ri + rj - norm(s.balls.x[1] - s.balls.x[0]);
  };
  auto speed = [&] { return wall ? -s.balls.v[0].z : s.balls.v[0].x - s.balls.v[1].x; };
  double t_start = -1, t_end = -1, prev = overlap();
  const double v_before = speed();
  for (int k = 0; k < 2000000 && t_end < 0; ++k) {
    s.step();
    const double now = overlap();
    if (prev <= 0 && now > 0) t_start = s.time() - dt * now / (now - prev);
    if (prev > 0 && now <= 0) t_end = s.time() - dt * now / (now - prev);
    prev = now;
  }
  s.run(10);
  return {t_end - t_start, -speed() / v_before};
}

double hertz_duration(double mstar, double rstar, double v0) {
  return 2.868 * std::pow(mstar * mstar / (rstar * kEstar * kEstar * v0), 0.2);
}

} // namespace

TEST(ContactHertzMindlin, NormalForceIsHertzOverlapToTheThreeHalves) {
  const auto law = HertzMindlinContact::make(kE, kNu, 1.0, 0.0);
  const double ri = 1e-3, rj = 0.6e-3, rstar = ri * rj / (ri + rj);
  for (double delta : {1e-8, 1e-7, 1e-6, 1e-5}) {
    Vec3 shear{};
    ContactForce c;
    ASSERT_TRUE((law.pair<false, false, false>({ri + rj - delta, 0, 0}, ri, rj, {}, {}, {}, {}, 1.0,
                                               1e-8, shear, c)));
    const double ref = 4.0 / 3.0 * kEstar * std::sqrt(rstar) * std::pow(delta, 1.5);
    // delta = (ri + rj) - |d| loses the last bits of |d| ~ 1.6e-3: relative 1e-16 / delta.
    EXPECT_NEAR(c.fn / ref, 1.0, 1e-15 * (ri + rj) / delta + 1e-14) << delta;
    EXPECT_NEAR(c.f.x, c.fn, 1e-15 * c.fn);
  }
}

TEST(ContactHertzMindlin, TangentialStiffnessIsMindlin) {
  const auto law = HertzMindlinContact::make(kE, kNu, 1.0, 0.5);
  const double ri = 1e-3, rj = 1e-3, rstar = 0.5e-3, delta = 2e-6, dt = 1e-8;
  // One step of tangential velocity v along y: F_t = -k_t v dt, k_t = 8 G* sqrt(R* delta).
  Vec3 shear{};
  ContactForce c;
  const double v = 1e-3;
  ASSERT_TRUE((law.pair<false, true, false>({ri + rj - delta, 0, 0}, ri, rj, {0, v, 0}, {}, {}, {},
                                            1.0, dt, shear, c)));
  const double kt = 8 * kGstar * std::sqrt(rstar * delta);
  EXPECT_NEAR(-c.f.y / (v * dt) / kt, 1.0, 1e-9);
  EXPECT_NEAR(law.tangential_stiffness(delta, rstar) / kt, 1.0, 1e-15);
  EXPECT_NEAR(law.normal_stiffness(delta, rstar) / (2 * kEstar * std::sqrt(rstar * delta)), 1.0,
              1e-15);
  // Coulomb: a large slip is capped at mu F_n.
  Vec3 s2{};
  ASSERT_TRUE((law.pair<false, true, false>({ri + rj - delta, 0, 0}, ri, rj, {0, 1e3, 0}, {}, {},
                                            {}, 1.0, dt, s2, c)));
  EXPECT_NEAR(std::abs(c.f.y), 0.5 * c.fn, 1e-12 * c.fn);
}

TEST(ContactHertzMindlin, SwappingThePairFlipsForcesAndKeepsTorques) {
  const auto law = HertzMindlinContact::make(kE, kNu, 0.7, 0.4);
  const double ri = 1e-3, rj = 0.7e-3;
  const Vec3 d{1.2e-3, 0.8e-3, 0.5e-3}; // |d| < ri + rj
  const Vec3 vi{0.1, -0.2, 0.05}, vj{-0.03, 0.1, 0.2}, wi{10, -5, 3}, wj{-4, 8, 1};
  Vec3 si{1e-4, 2e-4, -1e-4}, sj = -1.0 * si;
  ContactForce a, b;
  ASSERT_TRUE((law.pair<true, true, false>(d, ri, rj, vi, vj, wi, wj, 1e-6, 1e-8, si, a)));
  ASSERT_TRUE((law.pair<true, true, false>(-1.0 * d, rj, ri, vj, vi, wj, wi, 1e-6, 1e-8, sj, b)));
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(a.f[k], -b.f[k], 1e-12 * norm(a.f));
    // torque on i: -ri nxft_a; on i as second member of the swapped pair: -ri nxft_b.
    EXPECT_NEAR(a.nxft[k], b.nxft[k], 1e-12 * norm(a.nxft));
    EXPECT_NEAR(si[k], -sj[k], 1e-12 * norm(si));
  }
}

TEST(ContactHertzMindlin, BatchEqualsScalarBitwise) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int v = 0; v < 2; ++v)
    for (int t = 0; t < 2; ++t) {
      const auto law = HertzMindlinContact::make(kE, kNu, v ? 0.6 : 1.0, t ? 0.3 : 0.0);
      ContactBatch b;
      std::vector<Vec3> shear(125), d(125), vr(125), ws(125);
      std::vector<double> ri(125), rj(125), meff(125);
      const int m = 125;
      for (int k = 0; k < m; ++k) {
        ri[k] = 1e-3 * (1 + 0.3 * u(rng)), rj[k] = 1e-3 * (1 + 0.3 * u(rng));
        const Vec3 dir{u(rng), u(rng), u(rng)};
        d[k] = (ri[k] + rj[k] - 1e-5 * (1.1 + u(rng))) * (1.0 / norm(dir)) * dir;
        vr[k] = {u(rng), u(rng), u(rng)};
        ws[k] = {1e-3 * u(rng), 1e-3 * u(rng), 1e-3 * u(rng)};
        // some histories far beyond the Coulomb limit (sliding lanes), some small (sticking)
        shear[k] = (k % 2 ? 1e3 : 1e-2) * Vec3{u(rng), u(rng), u(rng)};
        meff[k] = 1e-5 * (1 + 0.5 * u(rng));
        b.dx[k] = d[k].x, b.dy[k] = d[k].y, b.dz[k] = d[k].z, b.rs[k] = ri[k] + rj[k];
        b.vx[k] = vr[k].x, b.vy[k] = vr[k].y, b.vz[k] = vr[k].z;
        b.wx[k] = ws[k].x, b.wy[k] = ws[k].y, b.wz[k] = ws[k].z;
        b.meff[k] = meff[k];
        b.rr[k] = ri[k] * rj[k] / (ri[k] + rj[k]);
        b.ux[k] = shear[k].x, b.uy[k] = shear[k].y, b.uz[k] = shear[k].z;
      }
      const double dt = 1e-7;
      int sliding = 0;
      // Spins as the scalar kernel forms them: r_i w_i + r_j w_j with w_j = 0.
      ContactBatch b2 = b;
      for (int k = 0; k < m; ++k) {
        const Vec3 wi = ws[k] * (1.0 / ri[k]);
        const Vec3 wsk = ri[k] * wi + rj[k] * Vec3{};
        b2.wx[k] = wsk.x, b2.wy[k] = wsk.y, b2.wz[k] = wsk.z;
        b2.ux[k] = shear[k].x, b2.uy[k] = shear[k].y, b2.uz[k] = shear[k].z;
      }
      if (v && t) law.batch<true, true>(dt, m, b2);
      if (v && !t) law.batch<true, false>(dt, m, b2);
      if (!v && t) law.batch<false, true>(dt, m, b2);
      if (!v && !t) law.batch<false, false>(dt, m, b2);
      for (int k = 0; k < m; ++k) {
        const Vec3 wi = ws[k] * (1.0 / ri[k]);
        Vec3 s = shear[k];
        ContactForce c;
        bool ok = false;
        if (v && t)
          ok =
              law.pair<true, true, false>(d[k], ri[k], rj[k], vr[k], {}, wi, {}, meff[k], dt, s, c);
        if (v && !t)
          ok = law.pair<true, false, false>(d[k], ri[k], rj[k], vr[k], {}, wi, {}, meff[k], dt, s,
                                            c);
        if (!v && t)
          ok = law.pair<false, true, false>(d[k], ri[k], rj[k], vr[k], {}, wi, {}, meff[k], dt, s,
                                            c);
        if (!v && !t)
          ok = law.pair<false, false, false>(d[k], ri[k], rj[k], vr[k], {}, wi, {}, meff[k], dt, s,
                                             c);
        ASSERT_TRUE(ok);
        const double got[] = {b2.fx[k], b2.fy[k], b2.fz[k]};
        for (int a = 0; a < 3; ++a)
          EXPECT_EQ(std::memcmp(&got[a], &c.f[a], 8), 0) << k << " " << a;
        if (t) {
          const double tq[] = {b2.tx[k], b2.ty[k], b2.tz[k]};
          const double us[] = {b2.ux[k], b2.uy[k], b2.uz[k]};
          for (int a = 0; a < 3; ++a) {
            EXPECT_EQ(std::memcmp(&tq[a], &c.nxft[a], 8), 0) << k;
            EXPECT_EQ(std::memcmp(&us[a], &s[a], 8), 0) << k;
          }
          sliding += dot(s, s) < dot(shear[k], shear[k]) ? 1 : 0;
        }
      }
      if (t) {
        EXPECT_GT(sliding, 10);
        EXPECT_LT(sliding, m - 10);
      }
    }
}

TEST(ContactHertzMindlin, ImpactDurationOfTwoBallsAndOfABallOnAWall) {
  const auto law = HertzMindlinContact::make(kE, kNu, 1.0, 0.0);
  const double ri = 1e-3, rj = 0.8e-3, v0 = 0.1;
  const double mi = mass(ri, 2500), mj = mass(rj, 2000);
  const double mstar = mi * mj / (mi + mj), rstar = ri * rj / (ri + rj);
  const double tc = hertz_duration(mstar, rstar, v0);
  const auto two = run_impact(law, ri, rj, v0, tc / 4000, false);
  // 2.868 is the closed form's constant to 4 digits (3.2181 (3/4)^(2/5) = 2.8683): 2e-4; the
  // step's error (Verlet, crossings interpolated) is O((dt / t_c)^2) ~ 1e-7.
  EXPECT_NEAR(two.duration / tc, 1.0, 2e-4);
  EXPECT_NEAR(two.restitution, 1.0, 1e-6);
  // Ball on a wall: R* = r, m* = m (the wall of infinite radius and mass).
  const double tw = hertz_duration(mi, ri, v0);
  const auto wall = run_impact(law, ri, 0, v0, tw / 4000, true);
  EXPECT_NEAR(wall.duration / tw, 1.0, 2e-4);
  EXPECT_NEAR(wall.restitution, 1.0, 1e-6);
}

TEST(ContactHertzMindlin, RestitutionWithDampingIsTheDeclaredOne) {
  const double ri = 1e-3, rj = 0.8e-3;
  for (double e : {0.9, 0.5, 0.2}) {
    const auto law = HertzMindlinContact::make(kE, kNu, e, 0.0);
    for (double v0 : {0.05, 1.0}) {
      const double mi = mass(ri, 2500), mj = mass(rj, 2000);
      const double tc = hertz_duration(mi * mj / (mi + mj), ri * rj / (ri + rj), v0);
      // alpha(e) is solved to ~1e-6 (RK4 at 1e-3 of the contact, the exit interpolated); the
      // DEM step of t_c / 4000 adds O(dt / t_c) = 2.5e-4 at the contact's ends (the dashpot
      // grows as delta^(1/4), which a step resolves to first order only): 1e-3 bounds both,
      // and the restitution does not depend on v0 (Tsuji et al. 1992).
      const auto two = run_impact(law, ri, rj, v0, tc / 4000, false);
      EXPECT_NEAR(two.restitution, e, 1e-3) << e << " " << v0;
      const auto wall = run_impact(law, ri, 0, v0, hertz_duration(mi, ri, v0) / 4000, true);
      EXPECT_NEAR(wall.restitution, e, 1e-3) << e << " " << v0;
    }
  }
}

namespace {
std::string hertz_scene() {
  std::string balls;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        balls += fmt::format("    - [{}, {}, {}, 0.001, 0.02, 0, -0.5]\n", 0.004 + 0.0021 * i,
                             0.004 + 0.0021 * j, 0.0015 + 0.0021 * k);
  return "particles:\n  lo: [0, 0, 0]\n  hi: [0.02, 0.02, 0.02]\n  balls:\n" + balls +
         R"(contact: {law: hertz_mindlin, young_modulus: 1.0e8, poisson_ratio: 0.3, restitution: 0.6, friction: 0.4}
walls:
  - {point: [0, 0, 0], normal: [0, 0, 1], kn: 1.0e4, friction: 0.5}
gravity: {gz: -9.81}
time: {dt: 0}
run: {steps: 3000, measure_every: 50, checkpoint_every: 600}
)";
}
template <class T> bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}
} // namespace

TEST(ContactHertzMindlin, SceneChoosesTheLawAndOldKeysAreRenamed) {
  const Scene sc = read_scene(*InputFile::parse(hertz_scene(), "h.yaml"));
  ASSERT_TRUE(std::holds_alternative<HertzMindlinContact>(sc.system.contact_law()));
  EXPECT_TRUE(sc.system.effects().viscous);
  EXPECT_TRUE(sc.system.effects().tangential);
  auto message = [](const std::string& text) {
    try {
      (void)read_scene(*InputFile::parse(text, "scene.yaml"));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string base = "particles:\n  lo: [0, 0, 0]\n  hi: [0.01, 0.01, 0.01]\n  balls:\n"
                           "    - [0.002, 0.005, 0.005, 0.001]\nrun: {steps: 1}\n";
  EXPECT_EQ(message(base + "contact:\n  kn: 1.0e4\n  kt: 1.0e4\n"),
            "scene.yaml:9: contact.kt: this key was renamed to contact.ks");
  // Friction is `friction` in every table (grain, contact, walls, lab walls).
  EXPECT_EQ(message(base + "contact:\n  kn: 1.0e4\n  ks: 1.0e4\n  mu: 0.5\n"),
            "scene.yaml:10: contact.mu: this key was renamed to contact.friction");
  EXPECT_NE(message(base +
                    "contact: {kn: 1.0e4}\nwalls:\n  - {point: [0, 0, 0], normal: [0, 0, 1], "
                    "kn: 1.0e4, mu: 0.5}\n")
                .find("mu: this key was renamed to walls[0].friction"),
            std::string::npos)
      << message(base + "contact: {kn: 1.0e4}\nwalls:\n  - {point: [0, 0, 0], normal: [0, 0, 1], "
                        "kn: 1.0e4, mu: 0.5}\n");
  EXPECT_NE(message(base + "contact: {law: hertz_mindlin, young_modulus: 1e8, kn: 1e4}\n")
                .find("contact.kn = '10000': a parameter of law linear"),
            std::string::npos);
  EXPECT_NE(message(base + "contact: {law: hertz_mindlin}\n").find("young_modulus"),
            std::string::npos);
}

TEST(ContactHertzMindlin, CheckpointResumeIsBitwise) {
  const auto input = InputFile::parse(hertz_scene(), "h.yaml");
  const auto dir = std::filesystem::temp_directory_path() / "clastic_test_hertz_ckpt";
  std::filesystem::create_directories(dir);
  const std::string ckpt = (dir / "run.ckpt").string();
  std::filesystem::remove(ckpt);
  const Log quiet(Verbosity::Quiet);
  Scene a = read_scene(*input);
  a.system.init();
  RunState sa;
  ASSERT_TRUE(run_scene(a, sa, RunOutput{}, quiet));
  // The balls fell, touched each other and the floor, and rest on it.
  EXPECT_GT(sa.series.rows(), 10u);
  Scene b = read_scene(*input);
  b.system.init();
  RunState sb;
  RunOutput out;
  out.checkpoint = ckpt;
  out.stop_at_step = 1500;
  ASSERT_FALSE(run_scene(b, sb, out, quiet));
  Scene c = read_scene(*input);
  RunState sc;
  read_checkpoint(ckpt, c, sc);
  ASSERT_EQ(c.system.step_count(), 1200);
  ASSERT_TRUE(std::holds_alternative<HertzMindlinContact>(c.system.contact_law()));
  bool any_shear = false;
  for (const Vec3& u : c.system.shear_history())
    any_shear = any_shear || !(u == Vec3{});
  EXPECT_TRUE(any_shear);
  out.stop_at_step = -1;
  ASSERT_TRUE(run_scene(c, sc, out, quiet));
  EXPECT_TRUE(same_bits(a.system.balls.x, c.system.balls.x));
  EXPECT_TRUE(same_bits(a.system.balls.v, c.system.balls.v));
  EXPECT_TRUE(same_bits(a.system.balls.w, c.system.balls.w));
  EXPECT_TRUE(same_bits(a.system.shear_history(), c.system.shear_history()));
  EXPECT_EQ(a.system.dt(), c.system.dt());
  std::filesystem::remove_all(dir);
}
