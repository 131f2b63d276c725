// clastic: one executable, one subcommand per job. Library code throws; this is the only place
// that prints errors and chooses exit codes (2: bad input, 1: any other failure).
#include "commands.hpp"

#include "clastic/core/error.hpp"
#include "clastic/core/version.hpp"

#include <fmt/format.h>

#include <exception>
#include <filesystem>
#include <new>
#include <stdexcept>

namespace clastic::app {
namespace {
std::string g_command_line;

// A message is cut after 2000 characters (a huge value must not flood the terminal).
std::string clip(const std::string& m) {
  constexpr std::size_t kMax = 2000;
  return m.size() <= kMax ? m : m.substr(0, kMax) + fmt::format("... ({} characters)", m.size());
}
} // namespace
int& exit_code() {
  static int code = 0;
  return code;
}
const std::string& command_line() {
  return g_command_line;
}
} // namespace clastic::app

int main(int argc, char** argv) {
  using namespace clastic;
  for (int i = 0; i < argc; ++i)
    app::g_command_line += (i ? " " : "") + std::string(argv[i]);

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
#ifdef CLASTIC_HAVE_STUDY
  app::add_study_command(cli);
#endif

  try {
    cli.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version are "errors" with exit code 0; every other parse error is bad
    // input (exit 2), whatever CLI11's own code for it.
    if (e.get_exit_code() == 0) return cli.exit(e);
    fmt::print(stderr, "error: {}\nRun with --help for more information.\n", app::clip(e.what()));
    return 2;
  } catch (const InputError& e) {
    fmt::print(stderr, "error: {}\n", app::clip(e.what()));
    return 2;
  } catch (const Error& e) {
    fmt::print(stderr, "error: {}\n", app::clip(e.what()));
    return 1;
  } catch (const std::filesystem::filesystem_error& e) {
    // A file-system failure the library did not wrap: still an I/O error naming the path.
    fmt::print(stderr, "error: {}: {}\n", app::clip(e.path1().string()), e.code().message());
    return 1;
  } catch (const std::bad_alloc&) {
    fmt::print(stderr, "error: out of memory (the input asks for more than this machine has: "
                       "fewer balls, grains or cells)\n");
    return 1;
  } catch (const std::length_error& e) {
    fmt::print(stderr,
               "error: out of memory: an array larger than any machine holds was asked "
               "for ({}; fewer balls, grains or cells)\n",
               app::clip(e.what()));
    return 1;
  } catch (const std::exception& e) {
    // deal.II exceptions carry a stack dump after their message: the message is what helps.
    std::string m = e.what();
    if (const auto at = m.find("\nStacktrace:"); at != std::string::npos) m.resize(at);
    fmt::print(stderr, "internal error: {}\n", app::clip(m));
    return 1;
  }
  return app::exit_code();
}
