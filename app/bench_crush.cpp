// `clastic bench crush [FILE]`: what a platen crushing test costs (docs/grains.md, "Cost").
// Without FILE the default input (every parameter at its declared default: HCP-57, the seed
// paper's flaw scheme, 0.5 N bonds, platen 0.05 m/s, 100 grains).
//
// Two parts. (1) Single tests: the first --single grains one after the other on one thread,
// each timed alone (wall and CPU), with its steps: the cost of one test and its spread between
// grains (a grain that fails late runs longer). (2) The population: all grains through
// crush_population on each thread count of --threads, wall and CPU time, time per grain, the
// speed-up over the first thread count, and whether the strengths are bitwise those of the first
// run (they must be: each grain depends only on its seed). Under `mpirun -np N` the population
// runs on N ranks (each with the given threads) and rank 0 prints; CPU time is rank 0's.
#include "commands.hpp"

#include "clastic/core/error.hpp"
#include "clastic/core/input.hpp"
#include "clastic/core/mpi.hpp"
#include "clastic/dem/crush/crush.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <ctime>
#include <sstream>

namespace clastic::app {

namespace {

struct Opts {
  std::string file;
  std::string threads = "1,2";
  long single = 6;
  long grains = 0; // 0: the input's n_grains
};

std::vector<int> parse_threads(const std::string& s) {
  std::vector<int> out;
  std::istringstream in(s);
  std::string tok;
  while (std::getline(in, tok, ',')) {
    char* end = nullptr;
    const long v = std::strtol(tok.c_str(), &end, 10);
    if (tok.empty() || *end != '\0' || v < 1 || v > 4096)
      throw InputError({"<command line>", 0, 0}, "--threads", s, "not a list of thread counts",
                       "comma-separated integers in [1, 4096], e.g. 1,2");
    out.push_back(int(v));
  }
  return out;
}

const char* scheme_name(dem::StrengthScheme s) {
  switch (s) {
  case dem::StrengthScheme::Constant:
    return "constant";
  case dem::StrengthScheme::Flaws:
    return "flaws";
  case dem::StrengthScheme::Weibull:
    return "weibull";
  case dem::StrengthScheme::Normal:
    return "normal";
  case dem::StrengthScheme::List:
    return "list";
  }
  return "?";
}

struct Timer {
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  std::clock_t c0 = std::clock();
  [[nodiscard]] double wall() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  [[nodiscard]] double cpu() const { return double(std::clock() - c0) / CLOCKS_PER_SEC; }
};

void run_crush_bench(const Opts& o) {
  const mpi::Session session;
  const bool root = mpi::rank() == 0;
  const auto input =
      o.file.empty() ? InputFile::parse("grain: {}\nbond_strength: {}\ncrush: {}\n", "<defaults>")
                     : InputFile::load(o.file);
  dem::CrushSetup setup = dem::read_crush_setup(*input);
  if (o.grains > 0) setup.n_grains = std::size_t(o.grains);
  const auto threads = parse_threads(o.threads);
  if (o.single < 0)
    throw InputError({"<command line>", 0, 0}, "--single", std::to_string(o.single),
                     "must not be negative", ">= 0");
  if (root) {
    fmt::print("crush: {} balls per grain ({} lattice, cutoff {} d, d = {:g} m), bonds {} "
               "scheme {:g} N, platen {:g} m/s, local damping {:g}, dt {:g} x critical\n",
               dem::build_grain(setup.grain, setup.seed).n_balls(),
               dem::lattice_name(setup.grain.lattice), setup.grain.cutoff_ratio,
               setup.grain.ball_diameter, scheme_name(setup.bonds.scheme),
               setup.bonds.normal_strength, setup.platen.speed, setup.platen.damping,
               setup.platen.dt_safety);
    fmt::print("  {} MPI rank(s), {} hardware threads on rank 0\n", mpi::size(),
               omp_get_num_procs());
  }

  // (1) Single tests on rank 0, one thread.
  if (root && o.single > 0) {
    fmt::print("single tests (1 thread, one after the other):\n");
    fmt::print("{:>6} {:>9} {:>9} {:>9} {:>10} {:>10} {:>7}\n", "grain", "wall [s]", "CPU [s]",
               "steps", "steps/s", "F_peak [N]", "broken");
    std::vector<double> walls;
    const auto n = std::min<std::size_t>(std::size_t(o.single), setup.n_grains);
    for (std::size_t i = 0; i < n; ++i) {
      const Timer t;
      const dem::CrushRun r = dem::crush_grain(setup.grain, setup.bonds, setup.platen,
                                               dem::population_seed(setup.seed, i));
      const double wall = t.wall(), cpu = t.cpu();
      walls.push_back(wall);
      fmt::print("{:>6} {:>9.3f} {:>9.3f} {:>9} {:>10.4g} {:>10.4g} {:>7}\n", i, wall, cpu, r.steps,
                 double(r.steps) / wall, r.outcome.peak_force, r.outcome.bonds_broken);
      std::fflush(stdout);
    }
    std::sort(walls.begin(), walls.end());
    double sum = 0;
    for (double w : walls)
      sum += w;
    fmt::print("  per test: mean {:.3f} s, median {:.3f} s, range {:.3f} to {:.3f} s\n",
               sum / double(n), walls[n / 2], walls.front(), walls.back());
  }

  // (2) The population on each thread count (and on every rank under mpirun).
  if (root) {
    fmt::print("population of {} grains:\n", setup.n_grains);
    fmt::print("{:>5} {:>7} {:>9} {:>9} {:>12} {:>8} {:>8} {:>8} {:>10}\n", "ranks", "threads",
               "wall [s]", "CPU0 [s]", "wall/grain", "speed-up", "failed", "rank m", "identical");
  }
  std::vector<double> first;
  double first_wall = 0;
  for (const int nt : threads) {
    setup.threads = nt;
    mpi::barrier();
    const Timer t;
    const dem::CrushPopulation c = dem::crush_population(setup);
    mpi::barrier();
    const double wall = t.wall(), cpu = t.cpu();
    std::vector<double> strengths;
    for (const auto& g : c.population.grains)
      strengths.push_back(g.strength);
    if (first.empty()) {
      first = strengths;
      first_wall = wall;
    }
    const bool same =
        std::memcmp(first.data(), strengths.data(), first.size() * sizeof(double)) == 0;
    if (root) {
      fmt::print("{:>5} {:>7} {:>9.2f} {:>9.2f} {:>10.3f} s {:>7.2f}x {:>8} {:>8.3f} {:>10}\n",
                 mpi::size(), nt, wall, cpu, wall / double(setup.n_grains), first_wall / wall,
                 c.population.n_failed, c.population.rank.m, same ? "yes" : "NO");
      std::fflush(stdout);
    }
  }
}

} // namespace

void add_bench_crush(CLI::App& bench) {
  auto* c = bench.add_subcommand(
      "crush", "Platen crushing: time per grain test and per population, on 1 and 2 threads");
  static Opts o;
  c->add_option("file", o.file, "crush input (default: every parameter at its default)");
  c->add_option("--threads", o.threads, "comma-separated thread counts for the population")
      ->capture_default_str();
  c->add_option("--single", o.single, "grains timed one by one on one thread")
      ->capture_default_str();
  c->add_option("--grains", o.grains, "population size (0: the input's crush.n_grains)")
      ->capture_default_str();
  c->callback([] { run_crush_bench(o); });
}

} // namespace clastic::app
