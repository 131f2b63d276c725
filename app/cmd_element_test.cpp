// `clastic element-test FILE`: a material-point element test (docs/element-test.md).
// Being written; the full command (input, record, CSV, plot, demo) replaces this shortly.
#include "commands.hpp"

#include "clastic/core/error.hpp"

namespace clastic::app {

void add_element_test_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("element-test", "Run a material-point element test");
  cmd->callback([] { throw Error("element-test: not available in this build yet"); });
}

} // namespace clastic::app
