// Command-line checks (docs/input-checks.md): an option that overrides a declared parameter is
// read as text and checked against that parameter's declaration, with the same bounds as in
// the input file; output paths are checked writable before a run starts.
#include "commands.hpp"

#include "clastic/core/error.hpp"
#include "clastic/core/mpi.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <vector>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

namespace clastic::app {

namespace fs = std::filesystem;

const ParamSpec& declared(const ParamTable& table, const std::string& name) {
  const ParamSpec* s = table.find(name);
  if (!s) throw std::logic_error("parameter '" + name + "' not declared in " + table.section());
  return *s;
}

double checked_option(const std::string& option, const std::string& raw, const ParamSpec& spec,
                      const std::string& overrides) {
  const SourceLocation where{"command line", 0, 0};
  const std::string allowed =
      spec.allowed() + (overrides.empty() ? "" : " (the bounds of " + overrides + ")");
  double x = 0;
  const char* end = raw.data() + raw.size();
  const auto r = std::from_chars(raw.data(), end, x);
  if (raw.empty() || r.ec != std::errc() || r.ptr != end)
    throw InputError(where, option, raw, "not a number", allowed);
  if (!std::isfinite(x)) throw InputError(where, option, raw, "not a finite number", allowed);
  if (spec.kind == ParamKind::Integer && std::floor(x) != x)
    throw InputError(where, option, raw, "not an integer", allowed);
  const bool lo_ok = spec.lo_open ? x > spec.lo : x >= spec.lo;
  const bool hi_ok = spec.hi_open ? x < spec.hi : x <= spec.hi;
  if (!lo_ok || !hi_ok) throw InputError(where, option, raw, "out of range", allowed);
  return x;
}

int checked_threads(const std::string& option, const std::string& raw) {
  static const ParamSpec spec = integer("threads", 0, 0, 4096, "OpenMP threads (0: the default)");
  return int(checked_option(option, raw, spec, ""));
}

CLI::Validator finite_in(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& raw) -> std::string {
        double x = 0;
        const char* end = raw.data() + raw.size();
        const auto r = std::from_chars(raw.data(), end, x);
        if (raw.empty() || r.ec != std::errc() || r.ptr != end)
          return "'" + raw + "' is not a number";
        if (!std::isfinite(x)) return "'" + raw + "' is not a finite number";
        if (x < lo || x > hi) return fmt::format("{} is outside [{:g}, {:g}]", raw, lo, hi);
        return "";
      },
      fmt::format("FINITE in [{:g}, {:g}]", lo, hi));
}

namespace {

// May this process create files in `dir`? An existing folder is asked by writing and removing
// a probe file in it (the OS's own answer); a missing one by its nearest existing ancestor,
// which must be a folder this process may write into (nothing is created before the run).
// `folder` names it in messages, with the OS's reason.
void probe_folder(const fs::path& dir, const std::string& path, const std::string& folder) {
  std::error_code ec;
  const fs::path d = dir.empty() ? fs::path(".") : dir;
  fs::path e = d;
  while (!fs::exists(e, ec)) {
    const fs::path up =
        e.has_parent_path() && e.parent_path() != e ? e.parent_path() : fs::path(".");
    if (up == e) break;
    e = up;
  }
  if (!fs::is_directory(e, ec))
    throw IoError(
        fmt::format("{}: cannot create the {}: {}", path, folder, std::strerror(ENOTDIR)));
  if (e != d) {
    if (::access(e.c_str(), W_OK | X_OK) != 0)
      throw IoError(fmt::format("{}: cannot create the {} in {}: {}", path, folder, e.string(),
                                std::strerror(errno)));
    return;
  }
  const fs::path probe = d / fmt::format(".clastic-write-test.part-{}", getpid());
  errno = 0;
  {
    std::ofstream f(probe, std::ios::binary | std::ios::trunc);
    if (!f) {
      const int err = errno;
      throw IoError(fmt::format("{}: cannot write in the {}: {}", path, folder,
                                err ? std::strerror(err) : "unknown reason"));
    }
  }
  fs::remove(probe, ec);
}

} // namespace

void check_writable_file(const std::string& path, const std::string& what) {
  if (path.empty()) return;
  const fs::path p(path);
  std::error_code ec;
  if (fs::is_directory(p, ec))
    throw IoError(fmt::format("{}: is a folder, not a file (the {})", path, what));
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  probe_folder(dir, path, fmt::format("folder of the {} ({})", what, dir.string()));
}

namespace {
std::mutex lock_mutex;
std::vector<std::string>& held_locks() {
  static std::vector<std::string> paths;
  return paths;
}
void remove_held_locks() {
  const std::lock_guard<std::mutex> g(lock_mutex);
  std::error_code ec;
  for (const auto& p : held_locks())
    fs::remove(p, ec);
}
} // namespace

void lock_output(const std::string& path, const std::string& what) {
  if (path.empty() || mpi::rank() != 0) return;
  const fs::path p = fs::absolute(fs::path(path)).lexically_normal();
  const fs::path lock = p.parent_path() / ("." + p.filename().string() + ".lock");
  std::error_code ec;
  fs::create_directories(p.parent_path(), ec); // the run creates it anyway; checked writable above
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0)
    throw IoError(fmt::format("{}: cannot create the lock {} of the {}: {}", path, lock.string(),
                              what, std::strerror(errno)));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    throw IoError(fmt::format("{}: another clastic run is writing this {} (its lock {} is held); "
                              "wait for it or choose another output",
                              path, what, lock.string()));
  }
  // The descriptor stays open (the lock lives with the process); the file goes at a normal exit.
  const std::lock_guard<std::mutex> g(lock_mutex);
  if (held_locks().empty()) std::atexit(remove_held_locks);
  held_locks().push_back(lock.string());
}

void check_writable_folder(const std::string& dir, const std::string& what) {
  if (dir.empty()) return;
  probe_folder(fs::path(dir), dir, what);
}

} // namespace clastic::app
