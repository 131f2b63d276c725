// `clastic fem FILE [-v|-q]`: the continuum solver on deal.II (docs/fem.md). Runs under
// `mpirun -np N clastic fem FILE` as well; rank 0 writes the record and the PVD index.
// Exit code 1 with a message when the run cannot go on (the last converged state is saved).
#include "commands.hpp"

#ifdef CLASTIC_HAVE_FEM

#include "clastic/core/error.hpp"
#include "clastic/core/input.hpp"
#include "clastic/fem/environment.hpp"
#include "clastic/fem/fem_params.hpp"
#include "clastic/fem/run.hpp"

#include <fmt/format.h>

namespace clastic::app {

void add_fem_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("fem", "Run a quasi-static elastoplastic boundary-value problem "
                                        "(deal.II; MPI with mpirun -np N)");
  static std::string file;
  static bool verbose = false, quiet = false;
  cmd->add_option("FILE", file, "input file (YAML, docs/fem.md)")->required();
  cmd->add_flag("-v,--verbose", verbose, "print every load step and its Newton residuals");
  cmd->add_flag("-q,--quiet", quiet, "print nothing but errors");
  cmd->callback([] {
    fem::MpiSession mpi;
    const bool rank0 = fem::MpiSession::rank() == 0;
    const Log log(!rank0 || quiet ? Verbosity::Quiet
                  : verbose       ? Verbosity::Verbose
                                  : Verbosity::Normal);
    const auto input = InputFile::load(file);
    std::vector<ParamValues> values;
    const auto cfg = fem::read_fem_config(input->root(), &values);
    // The output folder is checked writable on every rank before the run (an unwritable one
    // would otherwise surface as a deal.II exception after the first step).
    if (cfg.output.vtu || cfg.output.write_record)
      check_writable_folder(cfg.output.directory, "fem output folder (output.directory)");
    std::vector<const ParamValues*> pv;
    for (const auto& v : values)
      pv.push_back(&v);
    const auto rep = fem::run_fem(cfg, MPI_COMM_WORLD, log, input.get(), pv, command_line());
    if (rank0 && !quiet) {
      const auto& last = rep.steps.back();
      std::size_t newton = 0;
      for (const auto& s : rep.steps)
        newton += static_cast<std::size_t>(s.newton_iterations);
      fmt::print("fem: {} steps to load factor {:.6g}, {} Newton iterations, wall {:.2f} s "
                 "(assembly {:.2f} s, linear solves {:.2f} s)\n",
                 rep.steps.size() - 1, last.load_factor, newton, rep.wall_seconds,
                 rep.assembly_seconds, rep.solve_seconds);
      if (!cfg.output.monitor_face.empty())
        fmt::print("fem: {} load {:.6g} N at settlement {:.6g} m\n", cfg.output.monitor_face,
                   last.load, last.settlement);
      for (const auto& f : rep.files)
        fmt::print("wrote {}\n", f);
    }
    if (rep.status == fem::RunStatus::Failed)
      throw NumericalError("fem: " + rep.message + " (last converged state written)");
  });
}

} // namespace clastic::app

#endif
