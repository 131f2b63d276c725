// `clastic bench <what>`: benchmarks that print their figures (speed is measured here, never in
// timed tests). Each child is defined in its module's bench_*.cpp.
#include "commands.hpp"

namespace clastic::app {

void add_bench_command(CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "Run a benchmark and print its figures");
  bench->require_subcommand(1);
  add_bench_constitutive(*bench);
  add_bench_dem(*bench);
  add_bench_dem_bonded(*bench);
  add_bench_dem_effects(*bench);
  add_bench_crush(*bench);
#ifdef CLASTIC_HAVE_FEM
  add_bench_fem(*bench);
#endif
#ifdef CLASTIC_HAVE_CALIBRATION
  add_bench_calibrate(*bench);
#endif
}

} // namespace clastic::app
