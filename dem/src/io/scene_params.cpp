// The declared tables of a DEM scene (docs/dem-scenes.md). Vector-valued keys (box corners,
// wall point and normal, inline balls) are read by scene.cpp as lists and named in the docs.
#include "clastic/dem/io/scene.hpp"

#include "clastic/dem/engine/contact_law.hpp"

namespace clastic::dem {

const ParamTable& scene_particles_param_table() {
  static const ParamTable t(
      "particles",
      "Balls of the scene: `file` (a ball file, docs/dem-scenes.md: a CSV with a `# box` line, "
      "then id,x,y,z,radius,density,vx,vy,vz, or a ball record such as "
      "examples/bench/granular20k_initial.h5), or `balls` (inline list of [x, y, z, radius] or [x, "
      "y, z, radius, vx, vy, vz]) with "
      "`lo`/`hi` box corners, or a `generate` sub-section with `lo`/`hi`.",
      {
          text("file", std::string(), "ball file (CSV or ball record), relative to the scene file"),
          positive("density", "kg/m^3", 2650.0, "density of inline and generated balls"),
          real("max_overlap", "-", 0.0, 0.0, 0.5,
               "largest initial overlap allowed, as a fraction of the smaller radius"),
          real("escape_margin", "-", 1.0, 0.0, 1000.0,
               "a ball centre further outside the box on an open axis than this x the box edge "
               "is an input error at the start and stops the run at the next neighbour rebuild"),
      });
  return t;
}

const ParamTable& scene_generate_param_table() {
  static const ParamTable t(
      "particles.generate",
      "Random sequential addition without overlap: centres uniform in the box shrunk by the "
      "radius (open axes) or in the whole box (periodic axes), radii uniform in [r_min, r_max].",
      {
          integer("n", std::nullopt, 1, 10000000, "number of balls"),
          positive("radius_min", "m", std::nullopt, "smallest radius"),
          positive("radius_max", "m", std::nullopt, "largest radius"),
          integer("seed", 1, 0, 2147483647, "seed of the placement stream (mt19937_64)"),
          integer("max_attempts", 1000, 1, 100000000,
                  "attempts per ball before the box is declared too full"),
      });
  return t;
}

const ParamTable& scene_contact_param_table() {
  static const ParamTable t =
      ParamTable("contact",
                 "The contact law (docs/dem.md, \"Contact laws\"): `law: linear` (default), PFC "
                 "linear contact: normal spring, incremental shear spring with Coulomb limit, "
                 "optional viscous dashpots; `law: hertz_mindlin`: Hertz normal force, no-slip "
                 "Mindlin shear stiffness, Coulomb limit, Tsuji damping from a restitution.",
                 contact_law_specs())
          .renamed("kt", "ks")
          .renamed("mu", "friction");
  return t;
}

const ParamTable& scene_bonds_param_table() {
  static const ParamTable t =
      ParamTable(
          "bonds",
          "PFC contact bonds between every pair whose gap is at most `gap` at the start; "
          "the bond's zero-force distance is the initial centre distance.",
          {
              positive("kn", "N/m", std::nullopt, "bond normal stiffness"),
              positive("ks", "N/m", std::nullopt, "bond shear stiffness"),
              positive("normal_strength", "N", std::nullopt,
                       "normal (tensile) strength of a bond, a force"),
              positive("shear_strength", "N", std::nullopt, "shear strength of a bond, a force"),
              real("gap", "m", 0.0, 0.0, 1e30, "largest surface gap of a bonded pair"),
          })
          .renamed("tensile_strength", "normal_strength");
  return t;
}

const ParamTable& scene_wall_param_table() {
  static const ParamTable t =
      ParamTable("walls[]",
                 "One planar wall: `point` and unit `normal` (into the sample) as lists of 3; "
                 "velocity-controlled (speed along the normal) or a stress servo. With "
                 "contact.law hertz_mindlin the wall is of the balls' material (its kn, ks give "
                 "only the servo's gain), its own friction.",
                 {
                     positive("kn", "N/m", std::nullopt, "wall normal stiffness"),
                     real("ks", "N/m", 0.0, 0.0, 1e30, "wall shear (tangential) stiffness"),
                     real("friction", "-", 0.0, 0.0, 100.0, "wall friction coefficient"),
                     real("speed", "m/s", 0.0, -1e30, 1e30,
                          "velocity along the normal (into the sample "
                          "positive), velocity control"),
                     boolean("servo", false, "stress control along the normal"),
                     real("target", "Pa", 0.0, 0.0, 1e30,
                          "servo target normal stress (>= 0: a wall cannot pull)"),
                     positive("area", "m^2", 1.0, "area the wall stress refers to"),
                     real("alpha", "-", 0.5, 0.0, 1.0, "servo relaxation factor", true, false),
                     real("v_max", "m/s", 1.0, 0.0, 1e30, "servo velocity cap", true, false),
                 })
          .renamed("kt", "ks")
          .renamed("mu", "friction");
  return t;
}

const ParamTable& scene_periodic_param_table() {
  static const ParamTable t(
      "periodic",
      "Fully periodic cell on the particles' box; per axis a constant strain rate "
      "(edge velocity = rate x initial edge, extension positive) or a stress servo "
      "on the Love-Weber stress (compression positive).",
      {
          choice("control_x", {"rate", "stress"}, std::string("rate"), "control along x"),
          choice("control_y", {"rate", "stress"}, std::string("rate"), "control along y"),
          choice("control_z", {"rate", "stress"}, std::string("rate"), "control along z"),
          real("rate_x", "1/s", 0.0, -1e6, 1e6, "strain rate along x (rate control)"),
          real("rate_y", "1/s", 0.0, -1e6, 1e6, "strain rate along y (rate control)"),
          real("rate_z", "1/s", 0.0, -1e6, 1e6, "strain rate along z (rate control)"),
          real("stress_x", "Pa", 0.0, -1e30, 1e30, "target stress along x (stress control)"),
          real("stress_y", "Pa", 0.0, -1e30, 1e30, "target stress along y (stress control)"),
          real("stress_z", "Pa", 0.0, -1e30, 1e30, "target stress along z (stress control)"),
          positive("max_rate", "1/s", 1.0, "cap on the servo strain rate"),
          real("alpha", "-", 0.5, 0.0, 1.0, "servo relaxation factor", true, false),
      });
  return t;
}

const ParamTable& scene_damping_param_table() {
  static const ParamTable t(
      "damping", "PFC local damping F (1 - alpha sgn(F v)) per component.",
      {real("alpha", "-", 0.7, 0.0, 1.0, "local damping coefficient", true, true)});
  return t;
}

const ParamTable& scene_gravity_param_table() {
  static const ParamTable t("gravity", "Body force m g.",
                            {real("gx", "m/s^2", 0.0, -1e6, 1e6, "gravity along x"),
                             real("gy", "m/s^2", 0.0, -1e6, 1e6, "gravity along y"),
                             real("gz", "m/s^2", -9.81, -1e6, 1e6, "gravity along z")});
  return t;
}

const ParamTable& scene_time_param_table() {
  static const ParamTable t(
      "time", "Time step and neighbour search.",
      {
          real(
              "dt", "s", 0.0, 0.0, 1e30,
              "fixed time step; 0: automatic, dt_safety x critical step, re-evaluated at rebuilds"),
          real("dt_safety", "-", 0.8, 0.0, 1.0, "time step / critical time step", true, false),
          boolean(
              "density_scaling", false,
              "scale inertial masses so that the fixed dt is dt_safety x critical (quasi-static)"),
          positive("skin_factor", "-", 0.1, "Verlet skin / largest ball diameter"),
          boolean("allow_unstable_dt", false,
                  "accept a fixed dt above the critical step of the initial state (refused "
                  "otherwise; the record's /parameters states it)"),
      });
  return t;
}

const ParamTable& scene_run_param_table() {
  static const ParamTable t(
      "run", "Length of the run and output cadence.",
      {
          integer("steps", std::nullopt, 1, 1000000000000L, "time steps to run"),
          integer("measure_every", 100, 1, 1000000000000L, "steps between rows of the time series"),
          integer("snapshot_every", 0, 0, 1000000000000L,
                  "steps between ParaView snapshots (0: none)"),
          integer("checkpoint_every", 0, 0, 1000000000000L, "steps between checkpoints (0: none)"),
          real("checkpoint_minutes", "min", 0.0, 0.0, 1e9,
               "wall-clock minutes between checkpoints (0: none)"),
          boolean("energy", true, "track friction, damping and boundary work every step"),
      });
  return t;
}

} // namespace clastic::dem
