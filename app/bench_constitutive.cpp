// `clastic bench constitutive`: accuracy against cost of the MCC integrators
// (docs/accuracy-cost.md). Being written; the benchmark replaces this shortly.
#include "commands.hpp"

#include "clastic/core/error.hpp"

namespace clastic::app {

void add_bench_constitutive(CLI::App& bench) {
  auto* cmd = bench.add_subcommand("constitutive", "Accuracy and cost of the MCC integrators");
  cmd->callback([] { throw Error("bench constitutive: not available in this build yet"); });
}

} // namespace clastic::app
