// `clastic bench dem-bonded`: the bonded-grain scene (dem/bonded_lattice.hpp) at three sizes,
// under a slow isotropic affine compression of the periodic cell, so that contacts form
// between grains and the flawed bonds start to break. Prints, per size and thread count,
// particle-steps per second, the heap the engine holds per ball, bonds broken, contacts, the
// cost of the bond pass per bond-step and of the contact pass per contact-step with each pass's
// share of the step (System::pass_times; docs/dem.md, "Cost per contact and per bond"), and
// how the cost per ball-step grows with the size (docs/dem-output.md, "Bonded benchmark").
//
// Memory: glibc's mallinfo2() counts the bytes in use on the heap (all arenas, mmap'd blocks
// included); the figure is the increase from before the scene is built to the end of the run,
// with the System alive, over the number of balls: every array of the engine (particle store,
// bonds and their slots, neighbour list, cell grid, contact history) and nothing else. The
// sum of the capacities of the engine's public arrays is printed beside it as a check.
#include "commands.hpp"

#include "clastic/core/error.hpp"
#include "clastic/dem/engine/measures.hpp"
#include "clastic/dem/io/vtk.hpp"
#include "clastic/dem/samples/bonded_lattice.hpp"

#include <fmt/format.h>
#include <malloc.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <ctime>
#include <sstream>

namespace clastic::app {

namespace {

// Steps between two contact counts of the cost figures (not timed).
constexpr long kSample = 50;

struct Opts {
  std::string sizes = "5000,20000,80000";
  std::string threads = "1,2";
  long steps = 600;
  double strain = 0.07;
  std::uint64_t seed = 1;
  // Unflawed strength [N]. 5 N, not the table's 0.5 N: at this strain rate the affine remap
  // compresses every bond by about (strain rate) x (grain relaxation time) x d, a few 0.01 N,
  // which alone breaks 0.025 N flawed bonds (docs/dem-output.md); 0.25 N ones break only where
  // grain contacts load them.
  double strength = 5.0;
  std::string vtk;
};

std::vector<double> parse_list(const std::string& s, const char* flag) {
  std::vector<double> out;
  std::istringstream in(s);
  std::string tok;
  while (std::getline(in, tok, ',')) {
    char* end = nullptr;
    const double v = std::strtod(tok.c_str(), &end);
    if (tok.empty() || *end != '\0' || !(v >= 1))
      throw InputError({"<command line>", 0, 0}, flag, s, "not a list of numbers >= 1",
                       "comma-separated positive numbers, e.g. 5000,20000");
    out.push_back(v);
  }
  return out;
}

std::size_t heap_in_use() {
  const struct mallinfo2 mi = mallinfo2();
  return mi.uordblks + mi.hblkhd;
}

template <class V> std::size_t bytes(const V& v) {
  return v.capacity() * sizeof(v[0]);
}

// Capacities of the arrays System exposes (a lower bound of what it holds).
std::size_t public_array_bytes(const dem::System& s) {
  const auto& p = s.balls;
  const auto& b = s.bonds;
  const auto& q = s.pairs();
  return bytes(p.x) + bytes(p.v) + bytes(p.w) + bytes(p.f) + bytes(p.t) + bytes(p.r) + bytes(p.m) +
         bytes(p.inv_m) + bytes(p.inv_i) + bytes(p.id) + bytes(p.grain) + bytes(b.i) + bytes(b.j) +
         bytes(b.d0) + bytes(b.kn) + bytes(b.ks) + bytes(b.normal_strength) +
         bytes(b.shear_strength) + bytes(b.us) + bytes(b.alive) + bytes(b.grain) + bytes(q.i) +
         bytes(q.j) + bytes(q.image) + bytes(q.first) + bytes(s.shear_history()) +
         bytes(s.pair_reaction()) + bytes(s.bond_forces());
}

// Bitwise fingerprint of the final positions and spins: equal for any thread count.
std::uint64_t fingerprint(const dem::System& s) {
  std::uint64_t h = 1469598103934665603ULL;
  auto mix = [&h](double x) {
    std::uint64_t u;
    std::memcpy(&u, &x, sizeof u);
    h = (h ^ u) * 1099511628211ULL;
  };
  for (std::size_t b = 0; b < s.balls.size(); ++b)
    for (int k = 0; k < 3; ++k) {
      mix(s.balls.x[b][k]);
      mix(s.balls.w[b][k]);
    }
  return h;
}

struct Row {
  std::size_t n_balls = 0;
  int threads = 0;
  double seconds = 0, rate = 0;
};

void run_bonded(const Opts& o) {
  const auto sizes = parse_list(o.sizes, "--sizes");
  const auto threads = parse_list(o.threads, "--threads");
  if (o.steps < 1)
    throw InputError({"<command line>", 0, 0}, "--steps", std::to_string(o.steps),
                     "must be at least 1", ">= 1");
  if (!(o.strain >= 0 && o.strain < 0.5))
    throw InputError({"<command line>", 0, 0}, "--strain", fmt::format("{:g}", o.strain),
                     "isotropic edge strain out of range", "0 <= strain < 0.5");
  dem::BondedLatticeSpec spec;
  spec.seed = o.seed;
  if (o.strength > 0) spec.strength.normal_strength = spec.strength.shear_strength = o.strength;
  fmt::print("dem-bonded: HCP grains of {} balls (cutoff {} d, d = {:g} m, random orientation), "
             "bonded inside grains, flaw scheme (unflawed {:g} N, flawed x{:g}, p ~ U({:g}, "
             "{:g}))\n",
             57, spec.grain.cutoff_ratio, spec.grain.ball_diameter, spec.strength.normal_strength,
             spec.strength.flaw_factor, spec.strength.unflawed_min, spec.strength.unflawed_max);
  fmt::print("  kn = ks = {:g} N/m (contacts and bonds), mu {:g}, local damping {:g}; periodic "
             "cell, isotropic edge strain {:g} over {} steps; seed {}\n",
             spec.kn, spec.friction, spec.local_damping, o.strain, o.steps, o.seed);
  fmt::print("{:>7} {:>6} {:>7} {:>3} {:>11} {:>8} {:>8} {:>7} {:>8} {:>9} {:>8} {:>11} {:>7} "
             "{:>8} {:>10}\n",
             "balls", "grains", "bonds", "thr", "ball-step/s", "run [s]", "CPU [s]", "broken",
             "contacts", "p [MPa]", "rebuilds", "heap B/ball", "arrays", "ns/bond", "ns/contact");
  std::vector<Row> rows;
  for (const double target : sizes) {
    spec.n_grains = dem::lattice_for_balls(target, 57);
    std::uint64_t ref_print = 0;
    std::size_t ref_broken = 0;
    bool first = true;
    for (const double th : threads) {
      const int nt = int(th);
      omp_set_num_threads(nt);
      const std::size_t heap0 = heap_in_use();
      std::size_t heap1 = 0, arrays = 0, broken = 0, n = 0;
      Row row;
      {
        dem::System s;
        const dem::BondedLattice lat = dem::build_bonded_lattice(spec, s);
        n = lat.n_balls;
        const double duration = double(o.steps) * lat.dt;
        dem::start_rigid_grains(s, (-o.strain / duration) * s.box.length());
        using clock = std::chrono::steady_clock;
        s.init();
        std::unique_ptr<dem::SnapshotSeries> snaps;
        if (!o.vtk.empty() && first && target == sizes.front()) {
          snaps = std::make_unique<dem::SnapshotSeries>(o.vtk, fmt::format("bonded_{}", n));
          snaps->add(s);
        }
        // Only the steps are timed (snapshots and contact counts come between timed
        // segments). The contacts counted every kSample steps give the contact-steps of the run
        // by the trapezoid rule.
        double wall = 0, cpu = 0, contact_steps = 0;
        double c_prev = double(dem::measure(s).n_contacts);
        s.reset_pass_times();
        s.set_pass_timing(true);
        const int n_seg = snaps ? 4 : 1;
        for (int k = 0; k < n_seg; ++k) {
          const long seg = o.steps / n_seg + (k == n_seg - 1 ? o.steps % n_seg : 0);
          for (long done = 0; done < seg;) {
            const long part = std::min(kSample, seg - done);
            const std::clock_t c0 = std::clock();
            const auto t0 = clock::now();
            s.run(part);
            wall += std::chrono::duration<double>(clock::now() - t0).count();
            cpu += double(std::clock() - c0) / CLOCKS_PER_SEC;
            const double c = double(dem::measure(s).n_contacts);
            contact_steps += 0.5 * (c_prev + c) * double(part);
            c_prev = c;
            done += part;
          }
          if (snaps) snaps->add(s);
        }
        s.set_pass_timing(false);
        const auto& pt = s.pass_times();
        heap1 = heap_in_use();
        arrays = public_array_bytes(s);
        const auto m = dem::measure(s);
        broken = s.bonds.size() - s.bonds.n_intact();
        row.n_balls = n;
        row.threads = nt;
        row.seconds = wall;
        row.rate = double(n) * double(o.steps) / row.seconds;
        const double heap_per_ball = heap1 > heap0 ? double(heap1 - heap0) / double(n) : 0.0;
        const double ns_bond = pt.bond_steps > 0 ? 1e9 * pt.bonds / pt.bond_steps : 0.0;
        const double ns_contact = contact_steps > 0 ? 1e9 * pt.contacts / contact_steps : 0.0;
        fmt::print("{:>7} {:>6} {:>7} {:>3} {:>11.3g} {:>8.2f} {:>8.2f} {:>7} {:>8} {:>9.3g} {:>8} "
                   "{:>11.0f} {:>7.0f} {:>8.3g} {:>10.3g}\n",
                   n, lat.n_grains, lat.n_bonds, nt, row.rate, row.seconds, cpu, broken,
                   m.n_contacts, m.pressure * 1e-6, s.n_rebuilds(), heap_per_ball,
                   double(arrays) / double(n), ns_bond, ns_contact);
        // CPU seconds per pass estimated as its wall-clock seconds times the run's CPU / wall
        // ratio.
        const double total = pt.total();
        const double cpu_per_wall = wall > 0 ? cpu / wall : 0.0;
        auto pc = [total](double x) { return total > 0 ? 100 * x / total : 0.0; };
        const double ball_steps = double(pt.steps) * double(n);
        fmt::print("        step {:.3g} ns per ball-step: bond pass {:.0f} %, contact pass {:.0f} "
                   "% ({:.3g} ns per listed pair, {:.0f} contacts on average), finish {:.0f} % "
                   "({:.3g} ns per ball-step), drift {:.0f} %, rebuilds {:.0f} %, cell "
                   "deformation {:.0f} %; by CPU time: {:.3g} ns per bond-step, {:.3g} per "
                   "contact-step\n",
                   ball_steps > 0 ? 1e9 * total / ball_steps : 0.0, pc(pt.bonds), pc(pt.contacts),
                   pt.pair_steps > 0 ? 1e9 * pt.contacts / pt.pair_steps : 0.0,
                   pt.steps > 0 ? contact_steps / double(pt.steps) : 0.0, pc(pt.finish),
                   ball_steps > 0 ? 1e9 * pt.finish / ball_steps : 0.0, pc(pt.drift),
                   pc(pt.rebuild), pc(pt.deform), ns_bond * cpu_per_wall,
                   ns_contact * cpu_per_wall);
        if (first) {
          fmt::print("        grid {}x{}x{}, spacing {:.4g} m = {:g} D, dt {:.3g} s, flawed bonds "
                     "{:.1f} %\n",
                     spec.n_grains[0], spec.n_grains[1], spec.n_grains[2], lat.spacing,
                     spec.spacing_ratio, lat.dt,
                     100.0 * double(lat.n_flawed) / double(lat.n_bonds));
          ref_print = fingerprint(s);
          ref_broken = broken;
        } else if (fingerprint(s) != ref_print || broken != ref_broken) {
          fmt::print("        WARNING: {} threads gave a different final state than {} "
                     "(engine not thread-count deterministic)\n",
                     nt, int(threads.front()));
        }
        if (snaps) fmt::print("        snapshots: {}\n", snaps->pvd_path());
      }
      rows.push_back(row);
      first = false;
      std::fflush(stdout);
    }
  }
  // Growth of the cost per ball-step between consecutive sizes, per thread count: 1.00 is
  // linear cost in the number of balls.
  fmt::print("cost per ball-step, ratio to the previous size (1.00 = linear in N):\n");
  for (const double th : threads) {
    const Row* prev = nullptr;
    for (const Row& r : rows) {
      if (r.threads != int(th)) continue;
      if (prev)
        fmt::print("  {} thread(s): {} -> {} balls: {:.2f}\n", r.threads, prev->n_balls, r.n_balls,
                   prev->rate / r.rate);
      prev = &r;
    }
  }
  if (threads.size() > 1)
    for (const Row& r : rows)
      if (r.threads != int(threads.front()))
        for (const Row& b : rows)
          if (b.n_balls == r.n_balls && b.threads == int(threads.front()))
            fmt::print("  speed-up {} -> {} threads at {} balls: {:.2f}x\n", b.threads, r.threads,
                       r.n_balls, r.rate / b.rate);
}

} // namespace

void add_bench_dem_bonded(CLI::App& bench) {
  auto* c = bench.add_subcommand("dem-bonded", "DEM engine: bonded 57-ball grains, 5k-80k balls");
  static Opts o;
  c->add_option("--sizes", o.sizes, "comma-separated target ball counts")->capture_default_str();
  c->add_option("--threads", o.threads, "comma-separated thread counts")->capture_default_str();
  c->add_option("--steps", o.steps, "steps per run")->capture_default_str();
  c->add_option("--strain", o.strain, "isotropic edge strain applied over the run")
      ->capture_default_str()
      ->check(finite_in(0.0, 0.5));
  c->add_option("--strength", o.strength,
                "unflawed bond strength, normal = shear [N] (0: the table's default)")
      ->capture_default_str()
      ->check(finite_in(0.0, 1e30));
  c->add_option("--seed", o.seed, "base seed of the grains")->capture_default_str();
  c->add_option("--vtk", o.vtk, "folder for ParaView snapshots of the first size (5 per run)");
  c->callback([] { run_bonded(o); });
}

} // namespace clastic::app
