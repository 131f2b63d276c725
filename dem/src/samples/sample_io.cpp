// Prepared samples on disk (sample.hpp): one binary file, written atomically, holding the
// sample's metadata and the complete System state (System::save_state, checkpoint_state.cpp),
// so that a loaded sample steps bitwise as the saved one would. Doubles are copied as bytes,
// never printed (a printed double need not parse back to the same bits; docs/architecture.md,
// "Restarts are exact").
#include "clastic/dem/samples/sample.hpp"

#include "clastic/core/error.hpp"
#include "clastic/core/files.hpp"
#include "clastic/dem/engine/checkpoint_io.hpp"

#include <fmt/format.h>

#include <fstream>
#include <numbers>
#include <sstream>

namespace clastic::dem {

namespace {
constexpr char kMagic[] = "clastic-dem-sample";
constexpr std::uint32_t kVersion = 3; // 2: checksum at the end; 3: contact law index and parameters
} // namespace

double ball_void_ratio(const System& s) {
  double solid = 0;
  for (double r : s.balls.r)
    solid += 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const Vec3 L = box_size(s);
  return L.x * L.y * L.z / solid - 1.0;
}

void write_sample(const std::string& path, const Sample& s) {
  if (s.system.walls.size() != 6)
    throw IoError(fmt::format("{}: a sample has six walls in BoxWall order, this one {}", path,
                              s.system.walls.size()));
  StateWriter o;
  o.put(std::string(kMagic));
  o.put(kVersion);
  o.put(s.n_grains), o.put(s.grain_diameter), o.put(s.ball_diameter), o.put(s.seed);
  o.put(s.input);
  s.system.save_state(o);
  write_text_atomic(path, o.sealed_bytes());
}

Sample read_sample(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError(fmt::format("{}: cannot open the sample file", path));
  std::stringstream ss;
  ss << f.rdbuf();
  std::string bytes = ss.str();
  // The file starts with the magic string, itself preceded by its 64-bit length.
  if (bytes.size() < sizeof(std::uint64_t) + sizeof(kMagic) - 1 ||
      bytes.compare(sizeof(std::uint64_t), sizeof(kMagic) - 1, kMagic) != 0)
    throw IoError(fmt::format("{}: not a clastic sample file (clastic prepare writes them)", path));
  unseal(bytes, path, "sample file", version_hint(bytes, sizeof(kMagic) - 1, kVersion));
  StateReader in(bytes, path);
  std::string magic;
  std::uint32_t version = 0;
  in.get(magic);
  in.get(version);
  if (version != kVersion)
    throw IoError(
        fmt::format("{}: sample file version {} (this build reads {})", path, version, kVersion));
  Sample s;
  in.get(s.n_grains), in.get(s.grain_diameter), in.get(s.ball_diameter), in.get(s.seed);
  in.get(s.input);
  s.system.load_state(in);
  if (!in.done()) throw IoError(fmt::format("{}: trailing bytes after the sample", path));
  if (s.system.walls.size() != 6)
    throw IoError(fmt::format("{}: {} walls, a sample has six", path, s.system.walls.size()));
  return s;
}

} // namespace clastic::dem
