// ParaView snapshots of a laboratory series (lab.hpp LabSnapshots): the files of vtk.hpp
// (write_vtp, pvd_text), with an index that a resumed run continues from its checkpoint.
#include "clastic/core/error.hpp"
#include "clastic/core/files.hpp"
#include "clastic/dem/lab/lab.hpp"

#include <fmt/format.h>

#include <filesystem>

namespace clastic::dem {

LabSnapshots::LabSnapshots(std::string dir, std::string stem, std::vector<PvdEntry> before)
    : dir_(std::move(dir)), stem_(std::move(stem)), entries_(std::move(before)) {
  if (stem_.empty() || stem_.find('/') != std::string::npos)
    throw IoError(
        fmt::format("snapshot name '{}': must be a non-empty file name without '/'", stem_));
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_))
    throw IoError(fmt::format("{}: cannot create the snapshot folder: {}", dir_,
                              ec ? ec.message() : "not a folder"));
}

std::string LabSnapshots::pvd_path() const {
  return (std::filesystem::path(dir_) / (stem_ + ".pvd")).string();
}

void LabSnapshots::add(const System& s) {
  const std::string file = fmt::format("{}_{:09d}.vtp", stem_, s.step_count());
  write_vtp((std::filesystem::path(dir_) / file).string(), s);
  // The same step twice (a snapshot retaken) replaces its entry rather than listing it twice. A
  // resumed run starts from the entries its checkpoint kept and rewrites the files the killed
  // run wrote after that checkpoint (same steps, same names, same bytes).
  if (!entries_.empty() && entries_.back().file == file)
    entries_.back().time = s.time();
  else
    entries_.push_back({s.time(), file});
  write_text_atomic(pvd_path(), pvd_text(entries_));
}

} // namespace clastic::dem
