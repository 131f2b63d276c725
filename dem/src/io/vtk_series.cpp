// A series of snapshots and its .pvd index (ParaView "Collection" of DataSets with timestep).
#include "clastic/core/error.hpp"
#include "clastic/core/files.hpp"
#include "clastic/dem/io/vtk.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <iterator>

namespace clastic::dem {

namespace {

// File names go into an attribute value: escape what XML reserves there.
std::string xml_attribute(const std::string& s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
    case '&':
      out += "&amp;";
      break;
    case '<':
      out += "&lt;";
      break;
    case '>':
      out += "&gt;";
      break;
    case '"':
      out += "&quot;";
      break;
    default:
      out += ch;
    }
  }
  return out;
}

} // namespace

std::string pvd_text(const std::vector<PvdEntry>& entries) {
  fmt::memory_buffer b;
  auto out = std::back_inserter(b);
  fmt::format_to(out, "<?xml version=\"1.0\"?>\n"
                      "<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
                      "  <Collection>\n");
  // Times in shortest round-trip form: ParaView orders and labels the snapshots by them.
  for (const PvdEntry& e : entries)
    fmt::format_to(out, "    <DataSet timestep=\"{}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                   e.time, xml_attribute(e.file));
  fmt::format_to(out, "  </Collection>\n"
                      "</VTKFile>\n");
  return fmt::to_string(b);
}

SnapshotSeries::SnapshotSeries(std::string dir, std::string stem, SnapshotContent what)
    : dir_(std::move(dir)), stem_(std::move(stem)), what_(what) {
  if (stem_.empty() || stem_.find('/') != std::string::npos)
    throw IoError(
        fmt::format("snapshot name '{}': must be a non-empty file name without '/'", stem_));
  std::error_code ec;
  std::filesystem::create_directories(dir_, ec);
  if (ec || !std::filesystem::is_directory(dir_))
    throw IoError(fmt::format("{}: cannot create the snapshot folder: {}", dir_,
                              ec ? ec.message() : "not a folder"));
}

std::string SnapshotSeries::pvd_path() const {
  return (std::filesystem::path(dir_) / (stem_ + ".pvd")).string();
}

std::string SnapshotSeries::add(const System& s) {
  const std::string file = fmt::format("{}_{:09d}.vtp", stem_, s.step_count());
  const std::string path = (std::filesystem::path(dir_) / file).string();
  write_vtp(path, s, what_);
  // The same step twice (a snapshot retaken) replaces its entry rather than listing it twice.
  if (!entries_.empty() && entries_.back().file == file)
    entries_.back().time = s.time();
  else
    entries_.push_back({s.time(), file});
  write_text_atomic(pvd_path(), pvd_text(entries_));
  return path;
}

} // namespace clastic::dem
