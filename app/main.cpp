// clastic: one executable, one subcommand per job. Library code throws; this is the only place
// that prints errors and chooses exit codes (2: bad input, 1: any other failure).
#include "commands.hpp"

#include "clastic/core/error.hpp"
#include "clastic/core/version.hpp"

#include <fmt/format.h>

#include <exception>

namespace clastic::app {
namespace {
std::string g_command_line;
}
int& exit_code() {
  static int code = 0;
  return code;
}
const std::string& command_line() { return g_command_line; }
} // namespace clastic::app

int main(int argc, char** argv) {
  using namespace clastic;
  for (int i = 0; i < argc; ++i) app::g_command_line += (i ? " " : "") + std::string(argv[i]);

  CLI::App cli{"Clastic: DEM of crushable soils linked to continuum plasticity"};
  cli.set_version_flag("--version", std::string("clastic ") + version_string());
  cli.require_subcommand(1);
  app::add_params_command(cli);
  app::add_element_test_command(cli);
  app::add_crush_command(cli);
  app::add_dem_command(cli);
  app::add_lab_command(cli);
  app::add_prepare_command(cli);
  app::add_bench_command(cli);
#ifdef CLASTIC_HAVE_CALIBRATION
  app::add_calibrate_command(cli);
#endif
#ifdef CLASTIC_HAVE_FEM
  app::add_fem_command(cli);
#endif

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli.exit(e);
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const Error& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "internal error: {}\n", e.what());
    return 1;
  }
  return app::exit_code();
}
