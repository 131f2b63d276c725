// `clastic study FILE.yaml [-o DIR]`: a study from grains to continuum (docs/study.md): the
// sample, the DEM laboratory runs, the calibrations, the element-test and FE comparisons, the
// study record and its HTML report. Under `mpirun -np N clastic study FILE` the stages of each
// wave are shared among the ranks (the same study record for any rank count).
#ifdef CLASTIC_HAVE_STUDY
#include "commands.hpp"

#include "clastic/core/error.hpp"
#include "clastic/core/input.hpp"
#include "clastic/core/log.hpp"
#include "clastic/core/mpi.hpp"
#include "clastic/study/study.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>

namespace clastic::app {

namespace {

namespace fs = std::filesystem;

/// `clastic-plot`: beside this executable (build tree, install prefix), else on PATH, else the
/// source tree's.
std::string find_plot_tool(const fs::path& exe) {
  const fs::path beside = exe.parent_path() / "clastic-plot";
  if (fs::exists(beside)) return beside.string();
  if (const char* path = std::getenv("PATH")) {
    std::string p = path;
    for (std::size_t a = 0; a <= p.size();) {
      const std::size_t b = std::min(p.find(':', a), p.size());
      const fs::path c = fs::path(p.substr(a, b - a)) / "clastic-plot";
      if (b > a && fs::exists(c)) return c.string();
      a = b + 1;
    }
  }
  const fs::path src = fs::path(CLASTIC_SOURCE_DIR) / "tools" / "plot" / "clastic-plot";
  return fs::exists(src) ? src.string() : std::string();
}

int run_process(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const auto& a : args)
    argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    execv(argv[0], argv.data());
    _exit(127);
  }
  int status = 0;
  if (pid < 0 || waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

} // namespace

void add_study_command(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "study", "A study from grains to continuum: sample, DEM laboratory runs, calibrations, "
               "element-test and FE comparisons, one record and one HTML report");
  static std::string file, output;
  static int jobs = 0;
  static bool quiet = false, no_report = false, prune = false;
  cmd->add_option("file", file, "YAML input (docs/study.md)")->required();
  cmd->add_option("-o,--output", output, "study folder (default: <input stem>_study)");
  cmd->add_option("-j,--jobs", jobs, "stages at once on this machine (default: study.jobs)")
      ->check(CLI::Range(1, 4096));
  cmd->add_flag("--no-report", no_report, "no HTML report (the record only)");
  cmd->add_flag("--prune", prune,
                "after the study, remove the stage folders it does not use (earlier keys)");
  cmd->add_flag("-q,--quiet", quiet, "no progress lines");
  cmd->callback([] {
    const mpi::Session session;
    const bool root = mpi::rank() == 0;
    const Log log(quiet || !root ? Verbosity::Quiet : Verbosity::Normal);
    const auto input = InputFile::load(file);
    study::StudySpec spec = study::read_study(*input);
    study::StudyOptions opt;
    opt.out_dir = output.empty() ? fs::path(file).stem().string() + "_study" : output;
    opt.exe = fs::read_symlink("/proc/self/exe").string();
    opt.jobs = jobs;
    opt.quiet = quiet;
    if (root) check_writable_folder(opt.out_dir, "study folder (-o)");
    log.info(fmt::format("study {}: {} stages ({} laboratory runs, {} calibrations) in {}, {} "
                         "job slots{}",
                         spec.name, spec.stages.size(), spec.lab_runs.size(), spec.fits.size(),
                         opt.out_dir, jobs > 0 ? jobs : spec.jobs,
                         mpi::size() > 1 ? fmt::format(", {} ranks", mpi::size()) : ""));
    const auto t0 = std::chrono::steady_clock::now();
    const study::StudyResult res = study::run_study(spec, opt, log);
    if (!root) return;
    std::vector<std::string> dirs;
    for (const auto& o : res.stages)
      dirs.push_back((fs::path(opt.out_dir) / o.dir).string());
    study::write_comparison(spec, dirs, res.stages, opt.out_dir, *input, command_line());
    if (prune) {
      std::size_t removed = 0;
      for (const auto& e : fs::directory_iterator(fs::path(opt.out_dir) / "stages")) {
        const bool used = std::any_of(res.stages.begin(), res.stages.end(), [&](const auto& o) {
          return fs::equivalent(e.path(), fs::path(opt.out_dir) / o.dir);
        });
        if (!used) removed += fs::remove_all(e.path()) > 0;
      }
      log.info(fmt::format("study: pruned {} stage folder(s) the study no longer uses", removed));
    }
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    log.info(fmt::format("study: record {} ({:.3g} s)", res.record, secs));
    if (no_report) return;
    const std::string tool = find_plot_tool(opt.exe);
    const std::string report = (fs::path(opt.out_dir) / "report.html").string();
    if (tool.empty()) {
      log.warn("no clastic-plot found (beside clastic, on PATH or in the source tree): no report");
      return;
    }
    const int rc = run_process({"/usr/bin/python3", tool, "report", res.record, "-o", report});
    if (rc != 0)
      throw Error(fmt::format("study: the report failed ({} report {}: exit code {})", tool,
                              res.record, rc));
    log.info("study: report " + report);
  });
}

} // namespace clastic::app
#endif
