// `clastic bench dem`: the granular20k speed race (../shared/bench/README.md). Prints
// particle-steps per second for phase A, phase B and the whole run on 1 and 2 threads, and the
// contacts and pressure at the end of each phase beside the peer code's figures.
#include "commands.hpp"

#include "clastic/core/error.hpp"
#include "clastic/dem/granular20k.hpp"
#include "clastic/dem/measures.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <sstream>

namespace clastic::app {

namespace {

struct Opts {
  std::string input;
  std::string threads = "1,2";
  double skin = 0.1e-3;
  long steps_a = dem::granular20k::steps_a, steps_b = dem::granular20k::steps_b;
};

std::string find_input(const std::string& given) {
  if (!given.empty()) return given;
  namespace fs = std::filesystem;
  std::string p = dem::granular20k::locate_initial(fs::current_path().string());
  if (p.empty()) {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) p = dem::granular20k::locate_initial(exe.parent_path().string());
  }
  if (p.empty())
    throw InputError({"<command line>", 0, 0}, "--input", "",
                     "granular20k_initial.csv not found in shared/bench above the current or "
                     "executable folder",
                     "--input PATH to the file");
  return p;
}

void run_granular(const Opts& o) {
  namespace g = dem::granular20k;
  const std::string path = find_input(o.input);
  const auto initial = dem::read_ball_csv(path);
  const double n = double(initial.balls.size());
  fmt::print("granular20k: {} balls from {}\n", initial.balls.size(), path);
  fmt::print("  skin {:g} m, dt {:g} s, phase A {} steps, phase B {} steps\n", o.skin, g::dt,
             o.steps_a, o.steps_b);
  const bool full = o.steps_a == g::steps_a && o.steps_b == g::steps_b;
  std::istringstream ts(o.threads);
  std::string tok;
  while (std::getline(ts, tok, ',')) {
    const int nt = std::stoi(tok);
    omp_set_num_threads(nt);
    dem::System s;
    g::setup(s, initial, o.skin, o.steps_a);
    using clock = std::chrono::steady_clock;
    const std::clock_t c0 = std::clock();
    const auto t0 = clock::now();
    s.init();
    s.run(o.steps_a);
    const auto t1 = clock::now();
    const auto ma = dem::measure(s);
    const long rebuilds_a = s.n_rebuilds();
    s.set_box_velocity({});
    const auto t2 = clock::now();
    s.run(o.steps_b);
    const auto t3 = clock::now();
    const auto mb = dem::measure(s);
    const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    const double ta = std::chrono::duration<double>(t1 - t0).count();
    const double tb = std::chrono::duration<double>(t3 - t2).count();
    const double ra = n * double(o.steps_a) / ta, rb = n * double(o.steps_b) / tb;
    const double rall = n * double(o.steps_a + o.steps_b) / (ta + tb);
    fmt::print("threads {}: (CPU time {:.1f} s: {:.3g} particle-steps per CPU second)\n", nt,
               cpu, n * double(o.steps_a + o.steps_b) / cpu);
    fmt::print("  particle-steps/s  phase A {:.3g}  phase B {:.3g}  whole run {:.3g}  "
               "({:.1f} s)\n", ra, rb, rall, ta + tb);
    if (nt == 1)
      fmt::print("  peer (1 thread)   phase A {:.3g}  phase B {:.3g}  whole run {:.3g}  "
                 "-> speed-up {:.2f}x\n",
                 g::peer_rate_a_1t, g::peer_rate_b_1t, g::peer_rate_1t, rall / g::peer_rate_1t);
    if (nt == 2)
      fmt::print("  peer (2 threads)  whole run {:.3g}  -> speed-up {:.2f}x\n", g::peer_rate_2t,
                 rall / g::peer_rate_2t);
    fmt::print("  neighbour builds: {} in phase A, {} in phase B; {:.2f} listed pairs per ball\n",
               rebuilds_a, s.n_rebuilds() - rebuilds_a, double(s.pairs().size()) / n);
    if (s.thread_split().size() > 2) {
      // The balanced ranges (set_thread_balance): balls per thread at the end of the run.
      std::string sizes;
      for (std::size_t k = 0; k + 1 < s.thread_split().size(); ++k)
        sizes += fmt::format("{}{}", k ? " / " : "", s.thread_split()[k + 1] - s.thread_split()[k]);
      fmt::print("  balls per thread at the end (balanced ranges): {}\n", sizes);
    }
    auto line = [&](const char* at, const dem::Measures& m, double pc, double pp) {
      const double pk = (m.stress_kinetic[0] + m.stress_kinetic[1] + m.stress_kinetic[2]) / 3;
      if (full)
        fmt::print("  {}: contacts {} (peer {:.0f}, {:+.2f} %), pressure {:.4g} Pa (peer {:.3g}, "
                   "{:+.1f} %), kinetic part {:.2g} Pa, coordination {:.3f}, KE {:.3g} J\n",
                   at, m.n_contacts, pc, 100 * (double(m.n_contacts) / pc - 1), m.pressure + pk,
                   pp, 100 * ((m.pressure + pk) / pp - 1), pk, m.coordination, m.kinetic_energy);
      else
        fmt::print("  {}: contacts {}, pressure {:.4g} Pa, KE {:.3g} J\n", at, m.n_contacts,
                   m.pressure + pk, m.kinetic_energy);
    };
    line(fmt::format("step {}", o.steps_a).c_str(), ma, g::peer_contacts_a, g::peer_pressure_a);
    line(fmt::format("step {}", o.steps_a + o.steps_b).c_str(), mb, g::peer_contacts_b,
         g::peer_pressure_b);
    std::fflush(stdout);
  }
}

} // namespace

void add_bench_dem(CLI::App& bench) {
  auto* dem = bench.add_subcommand("dem", "DEM engine: the granular20k speed race");
  static Opts o;
  dem->add_option("--input", o.input, "granular20k_initial.csv (default: found in shared/bench)");
  dem->add_option("--threads", o.threads, "comma-separated thread counts")->capture_default_str();
  dem->add_option("--skin", o.skin, "Verlet skin [m]")->capture_default_str()->check(finite_in(0.0, 1.0));
  dem->add_option("--steps-a", o.steps_a, "phase A steps (peer comparison only at 20000)")
      ->capture_default_str();
  dem->add_option("--steps-b", o.steps_b, "phase B steps (peer comparison only at 10000)")
      ->capture_default_str();
  dem->callback([] { run_granular(o); });
}

} // namespace clastic::app
