// Scene file -> System (docs/dem-scenes.md). Every effect is switched on only by its section;
// combinations that cannot work are rejected here naming both sections, before the engine's own
// set-up checks (System::validate) see them.
#include "clastic/dem/io/scene.hpp"

#include "clastic/dem/io/ball_csv.hpp"
#include "clastic/dem/io/scene_geometry.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace clastic::dem {

namespace {

Vec3 vec3_at(const Section& s, const std::string& key) {
  const auto v = s.reals(key, 3);
  return {v[0], v[1], v[2]};
}

[[noreturn]] void incompatible(const Section& at, const std::string& a, const std::string& b,
                               const std::string& why) {
  throw InputError(at.where(), a, "<section>",
                   fmt::format("incompatible with section '{}': {}", b, why),
                   fmt::format("'{}' or '{}', not both", a, b));
}

void read_particles(const Section& root, const Section& sec, Scene& sc) {
  const auto pv = sec.read(scene_particles_param_table(), {"balls", "generate", "lo", "hi"});
  sc.values.push_back(pv);
  const std::string& file = pv.text("file");
  const int n_sources = int(!file.empty()) + int(sec.has("balls")) + int(sec.has("generate"));
  if (n_sources != 1)
    sec.fail("file", file, fmt::format("{} sources of balls given", n_sources),
             "exactly one of: file, balls, generate");
  System& s = sc.system;
  if (!file.empty()) {
    if (sec.has("lo") || sec.has("hi"))
      sec.fail("lo", "<list>", "the ball file gives the box", "lo/hi only with balls or generate");
    std::filesystem::path p(file);
    if (p.is_relative()) p = std::filesystem::path(root.file().name()).parent_path() / p;
    if (!std::filesystem::exists(p))
      throw InputError(pv.where("file"), pv.key_path("file"), file,
                       fmt::format("file not found (looked for {})", p.string()),
                       "an existing ball file (CSV or ball record)");
    BallFile bf = read_ball_file(p.string());
    s.balls = std::move(bf.balls);
    s.box = bf.box;
  } else {
    s.box.lo = vec3_at(sec, "lo");
    s.box.hi = vec3_at(sec, "hi");
    for (int a = 0; a < 3; ++a) {
      for (const char* key : {"lo", "hi"}) {
        const double c = key[0] == 'l' ? s.box.lo[a] : s.box.hi[a];
        if (std::abs(c) > kMaxCoordinate)
          sec.fail(key, fmt::format("{:g}", c),
                   fmt::format("box corner too far from the origin "
                               "along {}",
                               "xyz"[a]),
                   fmt::format("|coordinate| <= {:g} m", kMaxCoordinate));
      }
      if (!(s.box.hi[a] > s.box.lo[a]))
        sec.fail("hi", fmt::format("{:g}", s.box.hi[a]),
                 fmt::format("not above lo along {}", "xyz"[a]), "hi > lo on every axis");
    }
    if (sec.has("balls")) {
      const Section list = sec.child("balls");
      std::int64_t id = 0;
      for (const Section& it : list.items()) {
        std::vector<double> b;
        try {
          b = it.node().as<std::vector<double>>();
        } catch (const std::exception&) {
          b.clear();
        }
        if ((b.size() != 4 && b.size() != 7) || !(b[3] > 0))
          throw InputError(it.where(), list.path() + fmt::format("[{}]", id), "<item>",
                           "not a ball",
                           "[x, y, z, radius] or [x, y, z, radius, vx, vy, vz] "
                           "with radius > 0 (SI units)");
        for (std::size_t k = 0; k < b.size(); ++k)
          if (!std::isfinite(b[k]))
            throw InputError(it.where(it.node()[k]), list.path() + fmt::format("[{}][{}]", id, k),
                             it.node()[k].Scalar(),
                             fmt::format("{} of ball {} is not a finite number",
                                         k < 3    ? "centre coordinate"
                                         : k == 3 ? "radius"
                                                  : "velocity",
                                         id),
                             "finite numbers (no .nan, .inf)");
        const Vec3 vel = b.size() == 7 ? Vec3{b[4], b[5], b[6]} : Vec3{};
        s.balls.add(id++, {b[0], b[1], b[2]}, b[3], pv.real("density"), vel);
      }
    }
  }
  // Periodic axes come from the `periodic` section (a CSV's own flags must agree with it).
  const bool periodic = root.has("periodic");
  for (int a = 0; a < 3; ++a) {
    if (!file.empty() && s.box.periodic[a] != periodic)
      sec.fail("file", file,
               fmt::format("the CSV box is {}periodic along {}", periodic ? "not " : "", "xyz"[a]),
               periodic ? "a fully periodic CSV box with a periodic section"
                        : "an open CSV box without a periodic section");
    s.box.periodic[a] = periodic;
  }
  if (sec.has("generate")) {
    const Section g = sec.child("generate");
    const auto gv = g.read(scene_generate_param_table());
    sc.values.push_back(gv);
    gv.require(gv.real("radius_max") >= gv.real("radius_min"), "radius_max", "below radius_min",
               ">= radius_min");
    GenerateSpec spec{std::size_t(gv.integer("n")),
                      gv.real("radius_min"),
                      gv.real("radius_max"),
                      pv.real("density"),
                      std::uint64_t(gv.integer("seed")),
                      gv.integer("max_attempts")};
    try {
      generate_balls(spec, s.box, s.balls);
    } catch (const NumericalError& e) {
      throw InputError(gv.where("n"), gv.key_path("n"), std::to_string(spec.n), e.what(),
                       "fewer or smaller balls, or a larger box");
    }
  }
  if (s.balls.size() == 0) sec.fail("balls", "[]", "no balls", "at least one ball");
  // Finiteness and extent before any grid is built (docs/input-checks.md).
  const double margin = pv.real("escape_margin");
  check_geometry(s.balls, s.box, margin, sec);
  check_overlaps(s.balls, s.box, pv.real("max_overlap"), sec);
  // A ball further out than the margin during the run stops it (System::set_escape_bounds).
  Vec3 elo = s.box.lo, ehi = s.box.hi;
  for (int a = 0; a < 3; ++a) {
    elo[a] -= margin * s.box.length()[a];
    ehi[a] += margin * s.box.length()[a];
  }
  s.set_escape_bounds(elo, ehi);
}

void read_bonds(const Section& sec, Scene& sc) {
  const auto bv = sec.read(scene_bonds_param_table());
  sc.values.push_back(bv);
  System& s = sc.system;
  const auto pairs = pairs_within_gap(s.balls, s.box, bv.real("gap"));
  for (const auto& [i, j] : pairs) {
    Vec3 d = s.balls.x[i] - s.balls.x[j];
    for (int a = 0; a < 3; ++a)
      if (s.box.periodic[a]) d[a] -= s.box.length()[a] * std::nearbyint(d[a] / s.box.length()[a]);
    const std::int32_t gi = s.balls.grain[i], gj = s.balls.grain[j];
    s.bonds.add(i, j, norm(d), bv.real("kn"), bv.real("ks"), bv.real("normal_strength"),
                bv.real("shear_strength"), gi == gj ? gi : -1);
  }
}

void read_walls(const Section& sec, Scene& sc) {
  if (!sec.is_sequence()) sec.fail("walls", "<mapping>", "not a list", "a list of walls");
  for (const Section& it : sec.items()) {
    const auto wv = it.read(scene_wall_param_table(), {"point", "normal"});
    sc.values.push_back(wv);
    Wall w;
    w.point = vec3_at(it, "point");
    w.normal = vec3_at(it, "normal");
    const double len = norm(w.normal);
    if (!(len > 0)) it.fail("normal", "[0, 0, 0]", "zero vector", "a non-zero direction");
    // A unit normal is required by the engine; accept any length and say so in the docs.
    w.normal = w.normal * (1.0 / len);
    w.kn = wv.real("kn");
    w.ks = wv.real("ks");
    w.friction = wv.real("friction");
    wv.require(!(w.friction > 0) || w.ks > 0 ||
                   !std::holds_alternative<LinearContact>(sc.system.contact_law()),
               "friction", "friction needs a tangential stiffness", "ks > 0");
    w.servo = wv.boolean("servo");
    wv.require(!(w.servo && wv.given("speed")), "speed", "a servo wall has no imposed speed",
               "speed or servo, not both");
    w.velocity = wv.real("speed") * w.normal;
    w.target = wv.real("target");
    w.area = wv.real("area");
    w.alpha = wv.real("alpha");
    w.v_max = wv.real("v_max");
    sc.system.walls.push_back(w);
  }
}

void read_periodic(const Section& sec, Scene& sc) {
  const auto cv = sec.read(scene_periodic_param_table());
  sc.values.push_back(cv);
  System& s = sc.system;
  Vec3 vel{};
  for (int a = 0; a < 3; ++a) {
    const std::string ax(1, "xyz"[a]);
    if (cv.text("control_" + ax) == "stress") {
      cv.require(!cv.given("rate_" + ax), "rate_" + ax, "rate given on a stress-controlled axis",
                 "stress_" + ax + " only");
      s.set_cell_stress_control(a, cv.real("stress_" + ax), cv.real("max_rate"), cv.real("alpha"));
    } else {
      cv.require(!cv.given("stress_" + ax), "stress_" + ax,
                 "stress given on a rate-controlled axis",
                 "rate_" + ax + " only, or control_" + ax + ": stress");
      vel[a] = cv.real("rate_" + ax) * s.box.length()[a];
    }
  }
  s.set_box_velocity(vel);
}

} // namespace

void init_scene(Scene& sc) {
  System& s = sc.system;
  s.init();
  if (!(sc.fixed_dt.dt > 0) || sc.fixed_dt.allow_unstable) return;
  // The critical step of the initial state (System::critical_time_step: min sqrt(m / K) over
  // the balls, their contacts, bonds and walls included, a ball without contacts counting one of
  // stiffness kn; the step the automatic time step scales by dt_safety): above it the explicit
  // integration is not safe (docs/input-checks.md: the deposition example at 2.5 x it).
  const double crit = s.critical_time_step();
  if (sc.fixed_dt.dt > crit)
    throw InputError(sc.fixed_dt.where, sc.fixed_dt.key, fmt::format("{:g}", sc.fixed_dt.dt),
                     fmt::format("above the critical time step {:.4g} s of the initial state "
                                 "(the run may diverge)",
                                 crit),
                     fmt::format("dt <= {:.4g} s, dt: 0 (automatic), density_scaling: true, or "
                                 "allow_unstable_dt: true (stated in the record)",
                                 crit));
}

Scene read_scene(const InputFile& input) {
  const Section root = input.root();
  root.only_keys(
      {"particles", "contact", "bonds", "walls", "periodic", "damping", "gravity", "time", "run"});
  Scene sc;
  sc.name = input.name();
  sc.text = input.text();
  System& s = sc.system;
  // Incompatible sections first, naming both.
  if (root.has("gravity") && root.has("periodic"))
    incompatible(root.child("gravity"), "gravity", "periodic",
                 "in a fully periodic cell nothing supports the weight");
  if (root.has("walls") && root.has("periodic"))
    incompatible(root.child("walls"), "walls", "periodic",
                 "the cell is periodic on every axis, so a wall has nothing to bound");

  read_particles(root, root.child("particles"), sc);

  const Section csec = root.child("contact");
  const auto cv = csec.read(scene_contact_param_table());
  sc.values.push_back(cv);
  s.set_contact_law(read_contact_law(cv));

  if (root.has("bonds")) read_bonds(root.child("bonds"), sc);
  if (root.has("walls")) read_walls(root.child("walls"), sc);
  if (root.has("periodic")) read_periodic(root.child("periodic"), sc);
  if (root.has("damping")) {
    const auto dv = root.child("damping").read(scene_damping_param_table());
    sc.values.push_back(dv);
    s.set_local_damping(dv.real("alpha"));
  }
  if (root.has("gravity")) {
    const auto gv = root.child("gravity").read(scene_gravity_param_table());
    sc.values.push_back(gv);
    s.set_gravity({gv.real("gx"), gv.real("gy"), gv.real("gz")});
  }

  const auto tv = root.has("time") ? root.child("time").read(scene_time_param_table())
                                   : scene_time_param_table().defaults();
  sc.values.push_back(tv);
  const double dt = tv.real("dt");
  if (tv.boolean("density_scaling")) {
    tv.require(dt > 0, "density_scaling",
               "incompatible with the automatic time step (time.dt = 0): density scaling fixes dt "
               "and scales masses",
               "time.dt > 0 with density scaling");
    s.set_time_step(dt);
    s.set_density_scaling(tv.real("dt_safety"));
  } else if (dt > 0) {
    s.set_time_step(dt);
    sc.fixed_dt = {dt, tv.boolean("allow_unstable_dt"), tv.where("dt"), tv.key_path("dt")};
  } else {
    s.set_time_step_auto(tv.real("dt_safety"));
  }
  const double rmax = *std::max_element(s.balls.r.begin(), s.balls.r.end());
  s.set_skin(tv.real("skin_factor") * 2 * rmax);

  const auto rv = root.child("run").read(scene_run_param_table());
  sc.values.push_back(rv);
  sc.run.n_steps = rv.integer("steps");
  sc.run.measure_every = rv.integer("measure_every");
  sc.run.snapshot_every = rv.integer("snapshot_every");
  sc.run.checkpoint_every = rv.integer("checkpoint_every");
  sc.run.checkpoint_minutes = rv.real("checkpoint_minutes");
  s.set_energy_tracking(rv.boolean("energy"));
  return sc;
}

} // namespace clastic::dem
