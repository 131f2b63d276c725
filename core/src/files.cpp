#include "clastic/core/files.hpp"

#include "clastic/core/error.hpp"
#include "clastic/core/glossary.hpp"

#include <fmt/format.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <set>
#include <signal.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace clastic {

std::size_t remove_stale_parts(const std::string& dir, std::chrono::seconds min_age) {
  std::size_t removed = 0;
  std::error_code ec;
  const fs::path d = dir.empty() ? fs::path(".") : fs::path(dir);
  const auto now = fs::file_time_type::clock::now();
  for (fs::directory_iterator it(d, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    const auto at = name.rfind(".part-");
    if (name.size() < 8 || name[0] != '.' || at == std::string::npos || at == 0) continue;
    const std::string digits = name.substr(at + 6);
    if (digits.empty() || digits.size() > 9 ||
        digits.find_first_not_of("0123456789") != std::string::npos)
      continue;
    const long pid = std::stol(digits);
    if (pid <= 0 || pid == long(getpid())) continue;
    // Alive (or not ours to signal, EPERM): keep. Only "no such process" counts as dead.
    if (::kill(pid_t(pid), 0) == 0 || errno != ESRCH) continue;
    std::error_code e2;
    const auto mtime = fs::last_write_time(it->path(), e2);
    if (e2 || now - mtime < min_age) continue;
    if (fs::remove(it->path(), e2)) ++removed;
  }
  return removed;
}

void remove_stale_parts_once(const std::string& dir) {
  static std::mutex m;
  static std::set<std::string> done;
  std::error_code ec;
  const fs::path d = dir.empty() ? fs::path(".") : fs::path(dir);
  const std::string key = fs::weakly_canonical(d, ec).string();
  {
    const std::lock_guard<std::mutex> lock(m);
    if (!done.insert(ec ? d.string() : key).second) return;
  }
  (void)remove_stale_parts(d.string());
}

void write_text_atomic(const std::string& path, const std::string& content) {
  const fs::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
  remove_stale_parts_once(p.parent_path().string());
  const fs::path tmp =
      p.parent_path() / ("." + p.filename().string() + fmt::format(".part-{}", getpid()));
  {
    errno = 0;
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out)
      throw IoError(fmt::format("{}: cannot open for writing ({}): {}", path, tmp.string(),
                                errno ? std::strerror(errno) : "unknown reason"));
    out << content;
    out.flush();
    if (!out) {
      const int e = errno;
      fs::remove(tmp, ec);
      throw IoError(fmt::format("{}: write failed ({}): {}", path, tmp.string(),
                                e ? std::strerror(e) : "unknown reason"));
    }
  }
  fs::rename(tmp, p, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw IoError(fmt::format("{}: cannot rename into place: {}", path, ec.message()));
  }
}

void write_csv_atomic(const std::string& path, const std::vector<std::string>& names,
                      const std::vector<std::vector<double>>& columns) {
  if (names.size() != columns.size())
    throw std::logic_error("write_csv_atomic: names and columns differ in number");
  std::string s;
  for (std::size_t j = 0; j < names.size(); ++j) {
    const auto* g = glossary_find(names[j]);
    s += (j ? "," : "") + names[j] + (g && g->unit != "-" ? "[" + g->unit + "]" : "");
  }
  s += "\n";
  const std::size_t n = columns.empty() ? 0 : columns.front().size();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = 0; j < columns.size(); ++j)
      s += fmt::format("{}{:.17g}", j ? "," : "", columns[j].at(i));
    s += "\n";
  }
  write_text_atomic(path, s);
}

} // namespace clastic
