// `clastic bench dem`: the granular20k speed race (examples/bench/README.md). Prints
// particle-steps per second for phase A, phase B and the whole run on 1 and 2 threads, the
// contacts and pressure at the end of each phase beside the peer code's figures, and the cost
// per contact and per step of the contact pass and of the whole step, with each pass's share
// (System::pass_times; docs/dem.md, "Cost per contact and per bond").
#include "commands.hpp"

#include "clastic/core/error.hpp"
#include "clastic/dem/engine/measures.hpp"
#include "clastic/dem/io/ball_csv.hpp"
#include "clastic/dem/io/granular20k.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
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

// Steps between two contact counts of the cost figures (not timed).
constexpr long kSample = 100;

// Touching pairs now (measure()'s count).
double touching(const dem::System& s) {
  return double(dem::measure(s).n_contacts);
}

// One phase: its steps run in segments of `every`, only the steps timed (wall and CPU); the
// contacts counted after each segment give the phase's contact-steps by the trapezoid rule.
struct Phase {
  double wall = 0, cpu = 0, contact_steps = 0;
  dem::System::PassTimes t;
};

Phase run_phase(dem::System& s, long steps, long every) {
  using clock = std::chrono::steady_clock;
  Phase ph;
  s.reset_pass_times();
  s.set_pass_timing(true);
  double c_prev = touching(s);
  for (long done = 0; done < steps;) {
    const long seg = std::min(every, steps - done);
    const std::clock_t c0 = std::clock();
    const auto t0 = clock::now();
    s.run(seg);
    ph.wall += std::chrono::duration<double>(clock::now() - t0).count();
    ph.cpu += double(std::clock() - c0) / CLOCKS_PER_SEC;
    const double c = touching(s);
    ph.contact_steps += 0.5 * (c_prev + c) * double(seg);
    c_prev = c;
    done += seg;
  }
  s.set_pass_timing(false);
  ph.t = s.pass_times();
  return ph;
}

// Per pass, its wall-clock seconds (System::pass_times) and an estimate of its CPU seconds: its
// wall-clock seconds times the phase's CPU / wall ratio (on a machine shared with other jobs
// the CPU figure of one thread is the steadier one, docs/dem.md).
void print_cost(const char* name, const Phase& ph) {
  const auto& t = ph.t;
  if (t.steps == 0) return;
  const double steps = double(t.steps), total = t.total();
  const double cpu_per_wall = ph.wall > 0 ? ph.cpu / ph.wall : 0.0;
  auto ns = [](double sec, double count) { return count > 0 ? 1e9 * sec / count : 0.0; };
  fmt::print("  cost, phase {}: {:.0f} contacts, {:.0f} listed pairs on average; ns per "
             "contact-step (wall / CPU): contact pass {:.3g} / {:.3g}, whole step {:.3g} / "
             "{:.3g}; contact pass per listed pair {:.3g} / {:.3g}\n",
             name, ph.contact_steps / steps, t.pair_steps / steps, ns(t.contacts, ph.contact_steps),
             ns(t.contacts * cpu_per_wall, ph.contact_steps), ns(total, ph.contact_steps),
             ns(total * cpu_per_wall, ph.contact_steps), ns(t.contacts, t.pair_steps),
             ns(t.contacts * cpu_per_wall, t.pair_steps));
  auto pc = [total](double x) { return total > 0 ? 100 * x / total : 0.0; };
  fmt::print("    share of the step: drift {:.0f} %, rebuilds {:.0f} %, contact pass {:.0f} %, "
             "finish {:.0f} %, cell deformation {:.0f} % (walls {:.0f} %, bonds {:.0f} %)\n",
             pc(t.drift), pc(t.rebuild), pc(t.contacts), pc(t.finish), pc(t.deform), pc(t.walls),
             pc(t.bonds));
}

} // namespace

std::string granular20k_input(const std::string& given) {
  if (!given.empty()) return given;
  namespace fs = std::filesystem;
  const fs::path p = fs::path(CLASTIC_SOURCE_DIR) / dem::granular20k::initial_file;
  if (!fs::exists(p))
    throw InputError({"<command line>", 0, 0}, "--input", "",
                     fmt::format("the granular20k initial state is not at {} (the source tree "
                                 "this executable was built from)",
                                 p.string()),
                     "--input PATH to examples/bench/granular20k_initial.h5 or a CSV of the "
                     "same state");
  return p.string();
}

namespace {

void run_granular(const Opts& o) {
  namespace g = dem::granular20k;
  const std::string path = granular20k_input(o.input);
  const auto initial = dem::read_ball_file(path);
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
    const double t_init = std::chrono::duration<double>(clock::now() - t0).count();
    const double cpu_init = double(std::clock() - c0) / CLOCKS_PER_SEC;
    const Phase pa = run_phase(s, o.steps_a, kSample);
    const auto ma = dem::measure(s);
    const long rebuilds_a = s.n_rebuilds();
    s.set_box_velocity({});
    const Phase pb = run_phase(s, o.steps_b, kSample);
    const auto mb = dem::measure(s);
    const double cpu = cpu_init + pa.cpu + pb.cpu;
    const double ta = t_init + pa.wall; // phase A includes the first build, as before
    const double tb = pb.wall;
    const double ra = n * double(o.steps_a) / ta, rb = n * double(o.steps_b) / tb;
    const double rall = n * double(o.steps_a + o.steps_b) / (ta + tb);
    fmt::print("threads {}: (CPU time {:.1f} s: {:.3g} particle-steps per CPU second)\n", nt, cpu,
               n * double(o.steps_a + o.steps_b) / cpu);
    fmt::print("  particle-steps/s  phase A {:.3g}  phase B {:.3g}  whole run {:.3g}  "
               "({:.1f} s)\n",
               ra, rb, rall, ta + tb);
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
                   at, m.n_contacts, pc, 100 * (double(m.n_contacts) / pc - 1), m.pressure + pk, pp,
                   100 * ((m.pressure + pk) / pp - 1), pk, m.coordination, m.kinetic_energy);
      else
        fmt::print("  {}: contacts {}, pressure {:.4g} Pa, KE {:.3g} J\n", at, m.n_contacts,
                   m.pressure + pk, m.kinetic_energy);
    };
    line(fmt::format("step {}", o.steps_a).c_str(), ma, g::peer_contacts_a, g::peer_pressure_a);
    line(fmt::format("step {}", o.steps_a + o.steps_b).c_str(), mb, g::peer_contacts_b,
         g::peer_pressure_b);
    print_cost("A", pa);
    print_cost("B", pb);
    std::fflush(stdout);
  }
}

} // namespace

void add_bench_dem(CLI::App& bench) {
  auto* dem = bench.add_subcommand("dem", "DEM engine: the granular20k speed race");
  static Opts o;
  dem->add_option("--input", o.input,
                  "initial state: a ball record or CSV (default: "
                  "examples/bench/granular20k_initial.h5 of the source tree)");
  dem->add_option("--threads", o.threads, "comma-separated thread counts")->capture_default_str();
  dem->add_option("--skin", o.skin, "Verlet skin [m]")
      ->capture_default_str()
      ->check(finite_in(0.0, 1.0));
  dem->add_option("--steps-a", o.steps_a, "phase A steps (peer comparison only at 20000)")
      ->capture_default_str();
  dem->add_option("--steps-b", o.steps_b, "phase B steps (peer comparison only at 10000)")
      ->capture_default_str();
  dem->callback([] { run_granular(o); });
}

} // namespace clastic::app
