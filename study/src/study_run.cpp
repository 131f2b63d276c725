// Running a study (docs/study.md): stage keys, the cache of stage folders, the scheduler and
// the stage processes.
//
// A stage folder `stages/<kind>-<name>-<key>` is complete when its manifest `stage.done`
// (written last, atomically) lists every file in it with size and FNV-1a checksum; a folder
// without one is an interrupted stage (a lab stage resumes from its checkpoint there), one
// whose files do not match is corrupt and one whose manifest names another key or version is
// foreign: both are rerun with a warning.
#include "clastic/study/study.hpp"

#include "clastic/calibration/io.hpp"
#include "clastic/core/error.hpp"
#include "clastic/core/files.hpp"
#include "clastic/core/input.hpp"
#include "clastic/core/log.hpp"
#include "clastic/core/mpi.hpp"
#include "clastic/core/version.hpp"
#include "clastic/dem/crush/crush.hpp"
#include "clastic/dem/lab/lab_input.hpp"
#include "clastic/dem/samples/sample_prepare.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <sys/file.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

extern char** environ;

namespace clastic::study {

namespace fs = std::filesystem;

namespace {

std::string hex(std::uint64_t h) {
  return fmt::format("{:016x}", h);
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string now_utc() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

/// The study log: one line per event, appended (tests read it).
class StudyLog {
public:
  StudyLog(const fs::path& file, const Log& log) : file_(file), log_(log) {}
  void line(const std::string& msg, bool warn = false) const {
    std::ofstream(file_, std::ios::app)
        << now_utc() << " " << (warn ? "warning: " : "") << msg << "\n";
    if (warn)
      log_.warn(msg);
    else
      log_.info("study: " + msg);
  }

private:
  fs::path file_;
  const Log& log_;
};

struct Manifest {
  std::string key, version, status;
  double wall = 0, cpu = 0;
  std::vector<std::tuple<std::string, std::uintmax_t, std::string>> files;
};

const char* kManifest = "stage.done";
const char* kLog = "log.txt";

std::vector<std::string> stage_files(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) {
      const std::string rel = fs::relative(e.path(), dir).string();
      if (rel != kManifest && rel != kLog && rel.find(".part-") == std::string::npos)
        out.push_back(rel);
    }
  std::sort(out.begin(), out.end());
  return out;
}

void write_manifest(const fs::path& dir, const Manifest& m) {
  std::string text = fmt::format("key {}\nversion {}\nstatus {}\nwall_seconds {:.17g}\n"
                                 "cpu_seconds {:.17g}\n",
                                 m.key, m.version, m.status, m.wall, m.cpu);
  for (const auto& rel : stage_files(dir)) {
    const std::string bytes = read_bytes(dir / rel);
    text += fmt::format("file {} {} {}\n", bytes.size(), hex(fnv1a(bytes)), rel);
  }
  write_text_atomic((dir / kManifest).string(), text);
}

/// Reads and verifies a manifest: "" when the entry is good, else why not.
std::string check_manifest(const fs::path& dir, const std::string& key, Manifest& m) {
  std::ifstream in(dir / kManifest);
  if (!in) return "no manifest";
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string tag;
    ls >> tag;
    if (tag == "key")
      ls >> m.key;
    else if (tag == "version")
      std::getline(ls >> std::ws, m.version);
    else if (tag == "status")
      ls >> m.status;
    else if (tag == "wall_seconds")
      ls >> m.wall;
    else if (tag == "cpu_seconds")
      ls >> m.cpu;
    else if (tag == "file") {
      std::uintmax_t size = 0;
      std::string sum, rel;
      ls >> size >> sum;
      std::getline(ls >> std::ws, rel);
      m.files.emplace_back(rel, size, sum);
    } else
      return "an unreadable manifest (line '" + line + "')";
  }
  if (m.key != key) return "a foreign entry (its manifest names key " + m.key + ")";
  if (m.version != version_string())
    return "a foreign entry (written by clastic " + m.version + ")";
  for (const auto& [rel, size, sum] : m.files) {
    const fs::path p = dir / rel;
    if (!fs::exists(p)) return "corrupt: " + rel + " is missing";
    if (fs::file_size(p) != size) return "corrupt: " + rel + " has another size";
    if (hex(fnv1a(read_bytes(p))) != sum) return "corrupt: " + rel + " fails its checksum";
  }
  return "";
}

std::string safe(const std::string& s) {
  std::string out;
  for (char c : s)
    out += std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' ? c : '_';
  return out;
}

/// The record a stage writes (relative to its folder).
std::string main_record(const Stage& st, const fs::path& dir) {
  switch (st.kind) {
  case StageKind::Prepare:
    return "prepare.h5";
  case StageKind::Crush:
    return "crush.h5";
  case StageKind::Lab:
    return "lab.h5";
  case StageKind::Calibrate:
    return "calibration.h5";
  case StageKind::Specimen:
    return "specimen.h5";
  case StageKind::Fem:
    for (const auto& rel : stage_files(dir))
      if (fs::path(rel).extension() == ".h5") return rel;
  }
  return "";
}

struct Running {
  pid_t pid = 0;
  std::chrono::steady_clock::time_point start;
  bool resumed = false;
};

/// fork + exec `exe args` in `dir`, stdout and stderr to its log, `threads` OpenMP threads,
/// without the MPI launcher's environment (the stage is an MPI singleton of its own), killed
/// when the study dies.
pid_t spawn(const std::string& exe, const std::vector<std::string>& args, const fs::path& dir,
            int threads) {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    const std::string v = *e;
    // mpirun's own variables (OMPI_MCA_ess, orte_hnp_uri, PMIX_*, ...) would make the stage
    // join the study's job; only the run-as-root consent is kept.
    const bool launcher = (v.rfind("OMPI_", 0) == 0 && v.rfind("OMPI_ALLOW_RUN_AS_ROOT", 0) != 0) ||
                          v.rfind("PMIX_", 0) == 0 || v.rfind("PMI_", 0) == 0 ||
                          v.rfind("OPAL_", 0) == 0 || v.rfind("HYDRA_", 0) == 0;
    if (!launcher && v.rfind("OMP_NUM_THREADS=", 0) != 0 && v.rfind("DEAL_II_NUM_THREADS=", 0) != 0)
      env.push_back(v);
  }
  env.push_back("OMP_NUM_THREADS=" + std::to_string(threads));
  env.push_back("DEAL_II_NUM_THREADS=1");
  std::vector<char*> argv{const_cast<char*>(exe.c_str())};
  for (const auto& a : args)
    argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  std::vector<char*> envp;
  for (auto& v : env)
    envp.push_back(v.data());
  envp.push_back(nullptr);
  const std::string log = (dir / kLog).string();
  const pid_t parent = getpid();
  const pid_t pid = fork();
  if (pid < 0) throw Error("study: cannot start a stage process (fork failed)");
  if (pid == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != parent) _exit(127);
    if (chdir(dir.c_str()) != 0) _exit(127);
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
      close(fd);
    }
    execve(exe.c_str(), argv.data(), envp.data());
    _exit(127);
  }
  return pid;
}

std::string log_tail(const fs::path& dir, std::size_t n) {
  std::ifstream in(dir / kLog);
  std::vector<std::string> lines;
  std::string l;
  while (std::getline(in, l))
    lines.push_back(l);
  std::string out;
  for (std::size_t i = lines.size() > n ? lines.size() - n : 0; i < lines.size(); ++i)
    out += "  | " + lines[i] + "\n";
  return out;
}

/// Replaces every "'<prepared>'" (the placeholder of the study's sample) in `text`.
std::string with_sample(std::string text, const std::string& sample) {
  const std::string ph = "'<prepared>'";
  for (auto k = text.find(ph); k != std::string::npos; k = text.find(ph, k))
    text.replace(k, ph.size(), "'" + sample + "'");
  return text;
}

std::string indented(const std::string& block, int indent) {
  std::istringstream in(block);
  std::string l, out;
  while (std::getline(in, l))
    if (!l.empty() && l[0] != '#')
      out += std::string(static_cast<std::size_t>(indent), ' ') + l + "\n";
  return out;
}

} // namespace

StudyResult run_study(StudySpec& spec, const StudyOptions& opt, const Log& log) {
  const fs::path out = fs::absolute(opt.out_dir).lexically_normal();
  fs::create_directories(out / "stages");
  const bool root = mpi::rank() == 0;
  const StudyLog slog(out / "study.log", log);
  const int jobs = opt.jobs > 0 ? opt.jobs : spec.jobs;

  // One study at a time in a folder (the lock goes with the process, kill -9 included).
  int lock_fd = -1;
  if (root) {
    lock_fd = open((out / "study.lock").c_str(), O_RDWR | O_CREAT, 0644);
    if (lock_fd < 0 || flock(lock_fd, LOCK_EX | LOCK_NB) != 0)
      throw Error("study: another `clastic study` runs on " + out.string() +
                  " (study.lock is held); wait for it or choose another folder (-o)");
  }

  // Keys, in stage order (every dependency comes earlier).
  const std::string sample_hash =
      spec.sample_file.empty() ? std::string() : hex(fnv1a(read_bytes(spec.sample_file)));
  const std::size_t n = spec.stages.size();
  std::vector<fs::path> dirs(n);
  for (std::size_t i = 0; i < n; ++i) {
    Stage& st = spec.stages[i];
    std::string material =
        fmt::format("{}\n{}\n{}\n", version_string(), kind_name(st.kind), st.canonical);
    if (st.kind == StageKind::Lab && !st.own_sample) material += "sample " + sample_hash + "\n";
    if (st.kind == StageKind::Specimen) material += fmt::format("p_min {}\n", spec.p_min);
    for (auto d : st.deps)
      material += "after " + spec.stages[d].key + "\n";
    if (st.kind == StageKind::Calibrate || st.kind == StageKind::Specimen)
      for (const auto& [run, file] : spec.run_records)
        material += "record " + run + " " + hex(fnv1a(read_bytes(file))) + "\n";
    st.key = hex(fnv1a(material));
    dirs[i] = out / "stages" / fmt::format("{}-{}-{}", kind_name(st.kind), safe(st.name), st.key);
  }

  // What the cache holds.
  std::vector<StageOutcome> outcome(n);
  std::vector<bool> done(n, false);
  for (std::size_t i = 0; i < n; ++i) {
    outcome[i].dir = fs::relative(dirs[i], out).string();
    if (!fs::exists(dirs[i])) continue;
    Manifest m;
    const std::string why = check_manifest(dirs[i], spec.stages[i].key, m);
    if (why.empty()) {
      done[i] = true;
      outcome[i].status = "cached";
      outcome[i].wall_seconds = m.wall;
      outcome[i].cpu_seconds = m.cpu;
      if (root) slog.line(fmt::format("{} cached ({})", spec.stages[i].id(), outcome[i].dir));
    } else if (why != "no manifest") {
      if (root) {
        slog.line(fmt::format("{}: cache entry {} is {}; running it again", spec.stages[i].id(),
                              outcome[i].dir, why),
                  true);
        fs::remove_all(dirs[i]);
      }
    }
  }
  mpi::barrier();

  // The sample every lab run uses.
  const auto sample_path = [&]() -> std::string {
    if (!spec.sample_file.empty()) return spec.sample_file;
    for (std::size_t i = 0; i < n; ++i)
      if (spec.stages[i].kind == StageKind::Prepare) return (dirs[i] / "sample.sample").string();
    return "";
  };
  const auto record_of = [&](const std::string& kind_run, StageKind kind) {
    if (kind == StageKind::Lab && spec.run_records.count(kind_run))
      return fs::path(spec.run_records.at(kind_run));
    for (std::size_t i = 0; i < n; ++i)
      if (spec.stages[i].kind == kind && spec.stages[i].name == kind_run)
        return dirs[i] / main_record(spec.stages[i], dirs[i]);
    return fs::path();
  };
  const auto fit_dir = [&](const std::string& fit) {
    for (std::size_t i = 0; i < n; ++i)
      if (spec.stages[i].kind == StageKind::Calibrate && spec.stages[i].name == fit) return dirs[i];
    return fs::path();
  };
  const auto runs = [&]() {
    calibration::RunRecords r;
    for (const auto& run : spec.lab_runs)
      r[run] = record_of(run, StageKind::Lab).string();
    return r;
  };

  // A stage's input and command line, checked in-process first (errors name the study file).
  const auto launch = [&](std::size_t i) -> Running {
    const Stage& st = spec.stages[i];
    const fs::path& dir = dirs[i];
    // What an interrupted run left is cleared (a lab stage's checkpoints excepted: it resumes
    // from them), so that the manifest lists this run's files only.
    if (fs::exists(dir))
      for (const auto& rel : stage_files(dir))
        if (!(st.kind == StageKind::Lab && rel.rfind("lab.ckpt", 0) == 0)) fs::remove(dir / rel);
    fs::create_directories(dir);
    std::string text = st.text;
    std::vector<std::string> args;
    const std::string t = std::to_string(st.threads);
    bool resumed = false;
    switch (st.kind) {
    case StageKind::Prepare:
      (void)dem::read_prepare_setup(*InputFile::parse(text, spec.file, st.section));
      args = {"prepare", "input.yaml", "-o", "sample.sample", "-r", "prepare.h5", "-t", t};
      break;
    case StageKind::Crush:
      (void)dem::read_crush_setup(*InputFile::parse(text, spec.file, st.section));
      args = {"crush", "input.yaml", "-o", "crush.h5", "-t", t};
      break;
    case StageKind::Lab: {
      text = with_sample(text, sample_path());
      (void)dem::read_lab_setup(*InputFile::parse(text, spec.file, st.section));
      args = {"lab",
              "input.yaml",
              "-o",
              "lab.h5",
              "-t",
              t,
              "--checkpoint",
              "lab.ckpt",
              "--checkpoint-minutes",
              fmt::format("{}", spec.checkpoint_minutes),
              "--checkpoint-every",
              std::to_string(spec.checkpoint_every)};
      if (fs::exists(dir / "lab.ckpt")) {
        args.insert(args.end(), {"--resume", "lab.ckpt"});
        resumed = true;
      }
      break;
    }
    case StageKind::Calibrate: {
      const auto r = runs();
      (void)calibration::read_calibration(*InputFile::parse(text, spec.file, st.section), r);
      args = {"calibrate",       "input.yaml",    "-o", "calibration.h5",
              "--emit-material", "material.yaml", "-t", t};
      for (const auto& [name, rec] : r)
        args.push_back("--run=" + name + "=" + rec);
      break;
    }
    case StageKind::Specimen: {
      const fs::path fd = fit_dir(st.fit);
      text = specimen_input(st, record_of(st.run, StageKind::Lab).string(),
                            read_bytes(fd / "material.yaml"), read_bytes(fd / "input.yaml"),
                            spec.file, spec.specimen.increments, spec.p_min);
      args = {"fem", "input.yaml", "-q"};
      break;
    }
    case StageKind::Fem: {
      text += indented(read_bytes(fit_dir(st.fit) / "material.yaml"), st.body_indent);
      args = {"fem", "input.yaml"};
      break;
    }
    }
    write_text_atomic((dir / "input.yaml").string(), text);
    Running r;
    r.start = std::chrono::steady_clock::now();
    r.resumed = resumed;
    r.pid = spawn(opt.exe, args, dir, st.threads);
    slog.line(fmt::format("{} {} on {} thread(s) in {}", st.id(), resumed ? "resumes" : "starts",
                          st.threads, outcome[i].dir));
    return r;
  };

  // Waves: a stage's wave is one past its deepest dependency's. One rank runs the whole graph
  // as its dependencies allow; several ranks share each wave round-robin, then meet.
  std::vector<int> wave(n, 0);
  int waves = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (auto d : spec.stages[i].deps)
      wave[i] = std::max(wave[i], wave[d] + 1);
    waves = std::max(waves, wave[i] + 1);
  }
  const int ranks = mpi::size();
  std::vector<bool> mine(n, false);
  {
    std::vector<int> count(static_cast<std::size_t>(waves), 0);
    for (std::size_t i = 0; i < n; ++i)
      if (!done[i]) mine[i] = count[static_cast<std::size_t>(wave[i])]++ % ranks == mpi::rank();
  }
  std::string failure;
  std::exception_ptr input_error; // a stage input found bad when it is due: rethrown as it is
  for (int w = 0; w < (ranks > 1 ? waves : 1); ++w) {
    std::map<pid_t, std::size_t> running;
    int busy = 0;
    std::set<std::size_t> todo;
    for (std::size_t i = 0; i < n; ++i)
      if (!done[i] && mine[i] && (ranks == 1 || wave[i] == w)) todo.insert(i);
    std::map<std::size_t, Running> info;
    while ((!todo.empty() && failure.empty()) || !running.empty()) {
      // Start what is ready while slots are free (a stage wider than the slots runs alone).
      for (auto it = todo.begin(); failure.empty() && it != todo.end();) {
        const std::size_t i = *it;
        const Stage& st = spec.stages[i];
        const bool ready =
            std::all_of(st.deps.begin(), st.deps.end(), [&](std::size_t d) { return done[d]; });
        const int need = std::min(st.threads, jobs);
        if (ready && (busy == 0 || busy + need <= jobs)) {
          try {
            info[i] = launch(i);
          } catch (const InputError& e) {
            failure = e.what();
            input_error = std::current_exception();
            break;
          } catch (const Error& e) {
            failure = e.what();
            break;
          }
          running[info[i].pid] = i;
          busy += need;
          it = todo.erase(it);
        } else
          ++it;
      }
      if (running.empty()) {
        if (!todo.empty() && failure.empty())
          failure = "study: stages wait on stages that cannot run (an upstream stage failed)";
        break;
      }
      int status = 0;
      rusage ru{};
      const pid_t pid = wait4(-1, &status, 0, &ru);
      if (pid < 0) throw Error("study: waiting for the stage processes failed");
      const auto it = running.find(pid);
      if (it == running.end()) continue;
      const std::size_t i = it->second;
      running.erase(it);
      const Stage& st = spec.stages[i];
      busy -= std::min(st.threads, jobs);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - info[i].start).count();
      const double cpu = double(ru.ru_utime.tv_sec) + 1e-6 * double(ru.ru_utime.tv_usec) +
                         double(ru.ru_stime.tv_sec) + 1e-6 * double(ru.ru_stime.tv_usec);
      const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
      if (!ok) {
        const std::string how = WIFEXITED(status) ? fmt::format("exit code {}", WEXITSTATUS(status))
                                                  : fmt::format("signal {}", WTERMSIG(status));
        slog.line(fmt::format("{} failed ({}); its log {}:\n{}", st.id(), how,
                              (dirs[i] / kLog).string(), log_tail(dirs[i], 15)),
                  true);
        if (failure.empty()) failure = fmt::format("study: stage {} failed ({})", st.id(), how);
        continue;
      }
      // The checkpoints have served: the record is whole.
      for (const auto& rel : stage_files(dirs[i]))
        if (rel.rfind("lab.ckpt", 0) == 0) fs::remove(dirs[i] / rel);
      Manifest m;
      m.key = st.key;
      m.version = version_string();
      m.status = info[i].resumed ? "resumed" : "ran";
      m.wall = wall;
      m.cpu = cpu;
      write_manifest(dirs[i], m);
      done[i] = true;
      outcome[i].status = m.status;
      outcome[i].wall_seconds = wall;
      outcome[i].cpu_seconds = cpu;
      slog.line(fmt::format("{} {} in {:.3g} s wall, {:.3g} s CPU", st.id(), m.status, wall, cpu));
    }
    if (ranks > 1) {
      // Every rank learns every stage of the wave from its manifest.
      mpi::barrier();
      for (std::size_t i = 0; i < n; ++i)
        if (wave[i] == w && !done[i]) {
          Manifest m;
          if (check_manifest(dirs[i], spec.stages[i].key, m).empty()) {
            done[i] = true;
            outcome[i].status = m.status;
            outcome[i].wall_seconds = m.wall;
            outcome[i].cpu_seconds = m.cpu;
          } else if (failure.empty())
            failure = fmt::format("study: stage {} did not complete (on another rank)",
                                  spec.stages[i].id());
        }
    }
    if (!failure.empty()) break;
  }
  if (input_error) std::rethrow_exception(input_error);
  if (!failure.empty()) throw Error(failure);

  StudyResult res;
  for (std::size_t i = 0; i < n; ++i)
    outcome[i].record = fs::relative(dirs[i] / main_record(spec.stages[i], dirs[i]), out).string();
  res.stages = outcome;
  res.record = (out / "study.h5").string();
  if (lock_fd >= 0) close(lock_fd);
  return res;
}

} // namespace clastic::study
