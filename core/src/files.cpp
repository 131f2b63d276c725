#include "clastic/core/files.hpp"

#include "clastic/core/error.hpp"
#include "clastic/core/glossary.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace fs = std::filesystem;

namespace clastic {

void write_text_atomic(const std::string& path, const std::string& content) {
  const fs::path p(path);
  std::error_code ec;
  if (p.has_parent_path()) fs::create_directories(p.parent_path(), ec);
  const fs::path tmp = p.parent_path() / ("." + p.filename().string() +
                                          fmt::format(".part-{}", getpid()));
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw IoError(fmt::format("{}: cannot open for writing", tmp.string()));
    out << content;
    out.flush();
    if (!out) {
      fs::remove(tmp, ec);
      throw IoError(fmt::format("{}: write failed", tmp.string()));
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
