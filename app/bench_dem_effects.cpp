// `clastic bench dem-effects`: "a disabled effect costs nothing" (issue 3 item 3), measured.
// The granular20k scene (examples/bench/README.md) is first compressed through its phase A to a
// dense packing (--warm steps); every variant then starts from a copy of that state, is configured,
// re-initialised and stepped --steps times with the box at rest. Variants:
//   reference          the scene as it is (linear contact, friction, dashpots)
//   gravity 0          set_gravity({0, 0, 0})
//   damping alpha 0    set_local_damping(0)
//   empty bond list    bonds: a section whose search found no pair (BondList empty)
//   all zero           the three above together
//   local damping 0.7  on: one more pass over the force components of every ball
//   energy ledger      on: per-contact and per-ball dissipation sums
//   background drag    on: set_drag(1e3), one more pass over the balls' forces and torques
//   bonds              on: every pair within 0.2 r of contact bonded (strong bonds)
// An effect configured to zero is not enabled (its flag derives from its value), so the first
// five run the same instantiated passes; their rates differ by the machine's noise only. The
// variants run interleaved, --repeats rounds, and the best round of each is printed with its
// ratio to the reference of the same run, by wall clock and by the process's CPU time (on a
// machine shared with other jobs the CPU-time rate of one thread is the steadier figure).
#include "commands.hpp"

#include "clastic/core/error.hpp"
#include "clastic/dem/io/ball_csv.hpp"
#include "clastic/dem/io/granular20k.hpp"
#include "clastic/dem/io/scene_geometry.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <functional>

namespace clastic::app {

namespace {

struct Opts {
  std::string input;
  int threads = 1;
  long warm = dem::granular20k::steps_a, steps = 2000;
  int repeats = 2;
};

struct Variant {
  const char* name;
  std::function<void(dem::System&)> configure;
};

void run_effects(const Opts& o) {
  namespace g = dem::granular20k;
  const std::string path = granular20k_input(o.input);
  if (o.steps < 1 || o.repeats < 1 || o.warm < 0 || o.threads < 1)
    throw InputError({"<command line>", 0, 0}, "--steps/--repeats/--warm/--threads",
                     fmt::format("{}/{}/{}/{}", o.steps, o.repeats, o.warm, o.threads),
                     "out of range", "steps >= 1, repeats >= 1, warm >= 0, threads >= 1");
  omp_set_num_threads(o.threads);
  const auto initial = dem::read_ball_file(path);
  dem::System dense;
  g::setup(dense, initial, 0.1e-3, g::steps_a);
  dense.init();
  dense.run(o.warm);
  dense.set_box_velocity({});
  const double n = double(dense.balls.size());
  fmt::print("dem-effects: granular20k after {} steps of phase A ({} balls, {} contacts listed), "
             "{} steps per variant, {} thread(s), best of {} interleaved rounds\n",
             o.warm, dense.balls.size(), dense.pairs().size(), o.steps, o.threads, o.repeats);

  const double r_min = *std::min_element(dense.balls.r.begin(), dense.balls.r.end());
  const std::vector<Variant> variants = {
      {"reference", [](dem::System&) {}},
      {"gravity 0",
       [](dem::System& s) {
         s.set_gravity({0, 0, 0});
       }},
      {"damping alpha 0", [](dem::System& s) { s.set_local_damping(0.0); }},
      {"empty bond list", [](dem::System& s) { s.bonds = {}; }},
      {"all zero",
       [](dem::System& s) {
         s.set_gravity({0, 0, 0});
         s.set_local_damping(0.0);
         s.bonds = {};
       }},
      {"local damping 0.7", [](dem::System& s) { s.set_local_damping(0.7); }},
      {"energy ledger", [](dem::System& s) { s.set_energy_tracking(true); }},
      {"background drag", [](dem::System& s) { s.set_drag(1e3); }},
      {"bonds", [r_min](dem::System& s) {
         for (const auto& [i, j] : dem::pairs_within_gap(s.balls, s.box, 0.2 * r_min)) {
           const dem::Vec3 d = dem::nearest_separation(s.box, s.balls.x[i], s.balls.x[j]);
           s.bonds.add(i, j, norm(d), g::kn, g::ks, 1e3, 1e3);
         }
       }}};
  std::vector<double> best(variants.size(), 0.0), best_cpu(variants.size(), 0.0);
  std::vector<std::size_t> n_bonds(variants.size(), 0);
  for (int round = 0; round < o.repeats; ++round)
    for (std::size_t v = 0; v < variants.size(); ++v) {
      dem::System s = dense;
      variants[v].configure(s);
      s.init();
      n_bonds[v] = s.bonds.size();
      const std::clock_t c0 = std::clock();
      const auto t0 = std::chrono::steady_clock::now();
      s.run(o.steps);
      const double sec =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
      best[v] = std::max(best[v], n * double(o.steps) / sec);
      best_cpu[v] = std::max(best_cpu[v], n * double(o.steps) / std::max(cpu, 1e-9));
    }
  fmt::print("{:<20} {:>14} {:>9} {:>16} {:>9} {:>8}\n", "variant", "ball-steps/s", "vs ref",
             "per CPU second", "vs ref", "bonds");
  for (std::size_t v = 0; v < variants.size(); ++v)
    fmt::print("{:<20} {:>14.4g} {:>8.3f}x {:>16.4g} {:>8.3f}x {:>8}\n", variants[v].name, best[v],
               best[v] / best[0], best_cpu[v], best_cpu[v] / best_cpu[0], n_bonds[v]);
}

} // namespace

void add_bench_dem_effects(CLI::App& bench) {
  auto* c = bench.add_subcommand("dem-effects", "DEM engine: cost of effects off, zero and on");
  static Opts o;
  c->add_option("--input", o.input,
                "initial state: a ball record or CSV (default: "
                "examples/bench/granular20k_initial.h5 of the source tree)");
  c->add_option("--threads", o.threads, "OpenMP threads")->capture_default_str();
  c->add_option("--warm", o.warm, "phase-A steps before the variants")->capture_default_str();
  c->add_option("--steps", o.steps, "steps per variant")->capture_default_str();
  c->add_option("--repeats", o.repeats, "interleaved rounds (best is printed)")
      ->capture_default_str();
  c->callback([] { run_effects(o); });
}

} // namespace clastic::app
