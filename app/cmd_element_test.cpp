// `clastic element-test [FILE] [-o record.h5] [--csv out.csv] [--plot out.png]`: a material-point
// element test along a sequence of stages (docs/element-test.md). Without FILE (or with --demo)
// it runs the embedded crushable-sand demo, the main job of the README.
#include "commands.hpp"

#include "clastic/constitutive/element_test_io.hpp"
#include "clastic/core/error.hpp"
#include "clastic/core/input.hpp"
#include "clastic/core/log.hpp"
#include "clastic/core/record.hpp"

#include <fmt/format.h>

#include <cstdlib>
#include <filesystem>
#include <sys/wait.h>
#include <vector>

namespace clastic::app {

namespace {

namespace fs = std::filesystem;

std::string shell_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s)
    out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

// The plotting tool (docs/plotting.md): `clastic-plot` beside this executable (installed in
// PREFIX/bin; in the build tree app/clastic-plot), else in the source tree it was built from.
std::string find_plot_script() {
  std::vector<fs::path> candidates;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path() / "clastic-plot");
#ifdef CLASTIC_SOURCE_DIR
  candidates.emplace_back(fs::path(CLASTIC_SOURCE_DIR) / "tools/plot/clastic-plot");
#endif
  std::string tried;
  for (const auto& c : candidates) {
    if (fs::exists(c)) return c.string();
    tried += (tried.empty() ? "" : ", ") + c.string();
  }
  throw Error("--plot: cannot find clastic-plot (looked in: " + tried + ")");
}

// The interpreter: $CLASTIC_PYTHON, else the system /usr/bin/python3 (where Debian's
// python3-matplotlib and python3-h5py live), else python3 on PATH.
std::string python() {
  if (const char* env = std::getenv("CLASTIC_PYTHON"); env && *env) return env;
  if (fs::exists("/usr/bin/python3")) return "/usr/bin/python3";
  return "python3";
}

void plot(const std::string& record, const std::string& png, const Log& log) {
  const std::string script = find_plot_script();
  const std::string cmd = fmt::format("{} {} element {} -o {}", shell_quote(python()),
                                      shell_quote(script), shell_quote(record), shell_quote(png));
  log.detail("plot: " + cmd);
  const int status = std::system(cmd.c_str());
  const int rc = status == -1 ? -1 : WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (rc == 127)
    throw Error("--plot: " + python() +
                " was not found (install python3 with matplotlib and h5py, e.g. apt-get install "
                "python3-matplotlib python3-h5py, or set CLASTIC_PYTHON)");
  if (rc != 0)
    throw Error(fmt::format("--plot: {} failed (exit code {}); the record {} was written", script,
                            rc, record));
}

const char* status_word(constitutive::StageStatus s) {
  switch (s) {
  case constitutive::StageStatus::Completed:
    return "completed";
  case constitutive::StageStatus::Stalled:
    return "STALLED";
  case constitutive::StageStatus::Failed:
    return "FAILED";
  }
  return "?";
}

} // namespace

void add_element_test_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "element-test",
      "Run a material-point element test (mixed stress/strain control, stages in sequence) and "
      "write its HDF5 record; without FILE, the embedded crushable-sand demo");
  static std::string file, output, csv, png;
  static bool demo = false, print_demo = false, quiet = false, verbose = false;
  cmd->add_option("file", file, "YAML input (docs/element-test.md)");
  cmd->add_option("-o,--output", output,
                  "HDF5 record (default: <input stem>.h5, or element_test_demo.h5)");
  cmd->add_option("--csv", csv, "also write every scalar series as CSV");
  cmd->add_option("--plot", png,
                  "also plot the record to this PNG (clastic-plot element; needs python3 "
                  "with matplotlib, h5py and scipy)");
  cmd->add_flag("--demo", demo, "run the embedded demo (the default without FILE)");
  cmd->add_flag("--print-demo", print_demo, "print the demo input (a template) and exit");
  cmd->add_flag("-q,--quiet", quiet, "no progress or summary");
  cmd->add_flag("-v,--verbose", verbose, "more detail");
  cmd->callback([] {
    using namespace constitutive;
    if (print_demo) {
      fmt::print("{}", element_test_demo_input());
      return;
    }
    if (demo && !file.empty())
      throw InputError({"<command line>", 0, 0}, "--demo", file, "FILE and --demo both given",
                       "one of them");
    const Log log(quiet ? Verbosity::Quiet : verbose ? Verbosity::Verbose : Verbosity::Normal);
    const bool use_demo = file.empty();
    const auto input = use_demo ? InputFile::parse(element_test_demo_input(), "<embedded demo>")
                                : InputFile::load(file);
    const ElementTestSetup setup = read_element_test(*input);
    if (output.empty())
      output = use_demo ? "element_test_demo.h5" : fs::path(file).stem().string() + ".h5";
    check_writable_file(output, "record (-o)");
    lock_output(output, "record (-o)");
    check_writable_file(csv, "CSV (--csv)");
    check_writable_file(png, "plot (--plot)");

    log.info(
        fmt::format("element test: {} stage(s) from {}, material {}, integrator {}",
                    setup.stages.size(), input->name(), setup.material->model(),
                    setup.integrator.integrator == Integrator::Implicit ? "implicit" : "explicit"));
    const ElementTestResult r =
        run_element_test(*setup.material, initial_state(setup), setup.stages, setup.driver, &log);

    RecordWriter w(output, "element_test");
    w.provenance(input.get(), command_line());
    write_element_test_record(w, setup, r);
    w.commit();
    if (!csv.empty()) write_element_test_csv(csv, r);

    for (std::size_t k = 0; k < r.stages.size(); ++k) {
      const auto& s = r.stages[k];
      const auto& last = r.steps[std::size_t(s.first_step + s.n_steps - 1)];
      log.info(fmt::format(
          "  stage {} {:<18} {:<34} {:>9}  {:>6} steps  p = {:.4g} MPa, q = "
          "{:.4g} MPa, e = {:.4f}",
          k + 1, s.name, s.goal, status_word(s.status), s.n_steps, mean_stress(last.sigma) * 1e-6,
          element_test_series(r, "q")[std::size_t(s.first_step + s.n_steps - 1)] * 1e-6,
          last.v - 1));
      if (!s.message.empty()) log.warn(s.message);
    }
    if (r.stages.size() < setup.stages.size())
      log.warn(fmt::format("{} later stage(s) not run", setup.stages.size() - r.stages.size()));
    log.info(fmt::format("record: {} ({} steps, {} material evaluations){}", output, r.steps.size(),
                         r.evaluations, csv.empty() ? "" : ", csv: " + csv));
    if (!png.empty()) {
      plot(output, png, log);
      log.info("plot: " + png);
    }
    if (!r.completed()) exit_code() = 1;
  });
}

} // namespace clastic::app
