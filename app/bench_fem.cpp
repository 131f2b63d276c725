// `clastic bench fem`: what the FE solver costs. A 3-D square footing on MCC (quarter model,
// Q1, about 1e5 unknowns by default) loaded in a few fixed steps; prints unknowns, Newton
// iterations per step, assembly throughput (unknowns x assemblies / assembly seconds, the
// constitutive calls included) and linear-solve time. Under `mpirun -np 2 clastic bench fem`
// each rank first runs the problem alone (MPI_COMM_SELF, both at once, one core each), then
// both run it together (MPI_COMM_WORLD): the ratio of the wall times is the 1 -> 2 rank speed-up.
// The serial run is made twice, with the AMG hierarchy rebuilt at every Newton iteration and
// with the chosen reuse policy (--amg, default adaptive): the ratio is the gain of reuse,
// measured within one run of the benchmark.
#include "commands.hpp"

#ifdef CLASTIC_HAVE_FEM

#include "clastic/core/input.hpp"
#include "clastic/fem/environment.hpp"
#include "clastic/fem/fem_params.hpp"
#include "clastic/fem/run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string>

namespace clastic::app {

namespace {

std::string footing_3d(int n, int degree, int steps, const std::string& amg) {
  return fmt::format(R"(
mesh: {{dim: 3, degree: {}, shape: footing, lx: 4, ly: 4, lz: 3, nx: {}, ny: {}, nz: {},
        footing_half_width: 0.5}}
material: {{model: mcc, M: 1.25, lambda: 0.2, kappa: 0.02, nu: 0.25}}
initial_stress: {{kind: geostatic, unit_weight: 1.0e4, surcharge: 2.0e4, k0: 0.5, ocr: 1.5}}
loading: {{load_factor_end: 1, load_step: {}, load_step_max: {}, growth: 1}}
solver: {{tolerance: 1.0e-8, linear_tolerance: 1.0e-8, amg_rebuild: {}}}
output: {{monitor_face: footing, vtu: false, write_record: false}}
boundary:
  - {{face: x0, kind: displacement, component: x}}
  - {{face: y0, kind: displacement, component: y}}
  - {{face: x1, kind: displacement, component: x}}
  - {{face: y1, kind: displacement, component: y}}
  - {{face: z0, kind: displacement, component: z}}
  - {{face: surface, kind: pressure, value: 2.0e4}}
  - {{face: footing, kind: displacement, component: z, rate: -0.01}}
)",
                     degree, n, n, (n * 15) / 16, 1.0 / steps, 1.0 / steps, amg);
}

void print(const char* label, const fem::FemReport& r) {
  long newton = 0;
  for (std::size_t i = 1; i < r.steps.size(); ++i)
    newton += r.steps[i].newton_iterations;
  const double steps = static_cast<double>(r.steps.size() - 1);
  fmt::print("{:>10}: ranks {} | unknowns {} | cells {} | steps {} | Newton/step {:.2f} | "
             "assembly {:.3g} unknowns/s ({} assemblies, {:.2f} s) | linear solves {:.2f} s | "
             "wall {:.2f} s\n{:>10}  linear solves {} | Krylov iterations {} ({:.1f}/solve) | "
             "AMG builds {} ({:.2f} s)\n",
             label, r.n_ranks, r.n_dofs, r.n_cells, steps, static_cast<double>(newton) / steps,
             static_cast<double>(r.n_dofs) * static_cast<double>(r.n_assemblies) /
                 r.assembly_seconds,
             r.n_assemblies, r.assembly_seconds, r.solve_seconds, r.wall_seconds, "",
             r.n_linear_solves, r.n_krylov_iterations,
             static_cast<double>(r.n_krylov_iterations) /
                 static_cast<double>(std::max(r.n_linear_solves, 1L)),
             r.n_amg_builds, r.amg_seconds);
}

} // namespace

void add_bench_fem(CLI::App& bench) {
  auto* cmd = bench.add_subcommand(
      "fem", "FE solver: assembly unknowns/s, Newton iterations per step, 1 -> 2 rank speed-up "
             "(run under mpirun -np 2 for the speed-up)");
  static int n = 32, degree = 1, steps = 3;
  static std::string amg = "adaptive";
  cmd->add_option("--cells", n,
                  "cells along x and y of the quarter footing model (default 32: "
                  "about 1e5 unknowns with Q1)")
      ->check(CLI::Range(4, 512));
  cmd->add_option("--degree", degree, "element degree 1 or 2")->check(CLI::Range(1, 2));
  cmd->add_option("--steps", steps, "fixed load steps")->check(CLI::Range(1, 100));
  cmd->add_option("--amg", amg, "AMG reuse policy compared with rebuilding every iteration")
      ->check(CLI::IsMember({"step", "adaptive"}));
  cmd->callback([] {
    fem::MpiSession mpi;
    const bool rank0 = fem::MpiSession::rank() == 0;
    const auto input = InputFile::parse(footing_3d(n, degree, steps, amg), "<bench fem>");
    const auto cfg = fem::read_fem_config(input->root());
    const auto input_every =
        InputFile::parse(footing_3d(n, degree, steps, "iteration"), "<bench fem>");
    const auto cfg_every = fem::read_fem_config(input_every->root());
    const Log quiet(Verbosity::Quiet);
    const auto every = fem::run_fem(cfg_every, MPI_COMM_SELF, quiet);
    if (rank0) print("1 rank", every);
    const auto serial = fem::run_fem(cfg, MPI_COMM_SELF, quiet);
    if (rank0) {
      print(fmt::format("AMG {}", amg).c_str(), serial);
      fmt::print("AMG reuse ({} vs every iteration): {:.2f} x (linear solves), {:.2f} x (wall); "
                 "load at the last step {:.6e} vs {:.6e} N\n",
                 amg, every.solve_seconds / serial.solve_seconds,
                 every.wall_seconds / serial.wall_seconds, serial.steps.back().load,
                 every.steps.back().load);
    }
    if (fem::MpiSession::size() > 1) {
      const auto par = fem::run_fem(cfg, MPI_COMM_WORLD, quiet);
      if (rank0) {
        print(fmt::format("{} ranks", par.n_ranks).c_str(), par);
        fmt::print("speed-up 1 -> {} ranks: {:.2f} (wall), {:.2f} (assembly), {:.2f} (solve)\n",
                   par.n_ranks, serial.wall_seconds / par.wall_seconds,
                   serial.assembly_seconds / par.assembly_seconds,
                   serial.solve_seconds / par.solve_seconds);
      }
    } else if (rank0) {
      fmt::print("(run under mpirun -np 2 for the 1 -> 2 rank speed-up)\n");
    }
  });
}

} // namespace clastic::app

#endif
