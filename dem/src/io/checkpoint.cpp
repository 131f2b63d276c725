#include "clastic/dem/io/checkpoint.hpp"

#include "clastic/core/files.hpp"
#include "clastic/dem/engine/checkpoint_io.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

namespace clastic::dem {

namespace {
constexpr char kMagic[] = "clastic-dem-checkpoint";
constexpr std::uint32_t kVersion = 4; // 2: wall stress beside Love-Weber in the series; 3:
                                      // checksum; 4: the contact law (index, parameters)

void put_series(StateWriter& o, const RunState& st) {
  for (const auto& c : st.series.col)
    o.put(c);
  o.put(st.series.sigma), o.put(st.series.sigma_wall), o.put(std::uint64_t(st.series.n_walls));
  o.put(st.series.sigma_wall_lw), o.put(st.series.sigma_wall_difference);
  o.put(std::uint64_t(st.snapshots.size()));
  for (const auto& e : st.snapshots)
    o.put(e.time), o.put(e.file);
}

void get_series(StateReader& in, RunState& st) {
  for (auto& c : st.series.col)
    in.get(c);
  std::uint64_t nw = 0, ns = 0;
  in.get(st.series.sigma), in.get(st.series.sigma_wall), in.get(nw);
  st.series.n_walls = nw;
  in.get(st.series.sigma_wall_lw), in.get(st.series.sigma_wall_difference);
  in.get(ns);
  st.snapshots.resize(ns);
  for (auto& e : st.snapshots)
    in.get(e.time), in.get(e.file);
}
} // namespace

void write_checkpoint(const std::string& path, const Scene& sc, const RunState& state) {
  StateWriter o;
  o.put(std::string(kMagic));
  o.put(kVersion);
  o.put(sc.text);
  sc.system.save_state(o);
  put_series(o, state);
  write_text_atomic(path, o.sealed_bytes());
}

void read_checkpoint(const std::string& path, Scene& sc, RunState& state) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError(fmt::format("{}: cannot open the checkpoint", path));
  std::stringstream ss;
  ss << f.rdbuf();
  std::string bytes = ss.str();
  if (bytes.size() < sizeof(std::uint64_t) + sizeof(kMagic) - 1 ||
      bytes.compare(sizeof(std::uint64_t), sizeof(kMagic) - 1, kMagic) != 0)
    throw IoError(fmt::format("{}: not a clastic DEM checkpoint", path));
  unseal(bytes, path, "checkpoint", version_hint(bytes, sizeof(kMagic) - 1, kVersion));
  StateReader in(bytes, path);
  std::string magic, text;
  std::uint32_t version = 0;
  in.get(magic);
  in.get(version);
  if (version != kVersion)
    throw IoError(
        fmt::format("{}: checkpoint version {} (this build reads {})", path, version, kVersion));
  in.get(text);
  if (text != sc.text)
    throw InputError(SourceLocation{sc.name, 1}, "--resume", path,
                     "the checkpoint was written for another scene text",
                     "the unchanged scene file the checkpoint came from");
  sc.system.load_state(in);
  get_series(in, state);
  if (!in.done()) throw IoError(fmt::format("{}: trailing bytes after the checkpoint", path));
}

} // namespace clastic::dem
