// One ParaView snapshot of a System as VTK XML PolyData (layout and encoding in vtk.hpp).
#include "clastic/dem/io/vtk.hpp"

#include "clastic/core/error.hpp"
#include "clastic/core/files.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iterator>

namespace clastic::dem {

namespace {

struct Line {
  std::uint32_t a = 0, b = 0; // point indices
  Vec3 f;                     // force on the first ball [N]
  double fn = 0, fs = 0;      // normal (compression positive) and shear magnitude [N]
  std::int8_t state = 0;      // bond_state
  std::int32_t grain = -1;
};

// Normal and shear parts of the force f on ball i for separation d = x_i - x_j: with n = d/|d|
// pointing from j to i, a compressive force pushes i along +n, hence fn = f . n > 0.
void split(Line& l, const Vec3& d) {
  const Vec3 n = d * (1.0 / norm(d));
  l.fn = dot(l.f, n);
  l.fs = norm(l.f - l.fn * n);
}

// Index of the bond joining balls a and b in the (i, j)-sorted bond list, or -1.
long find_bond(const BondList& bonds, std::uint32_t a, std::uint32_t b) {
  const std::uint32_t i = std::min(a, b), j = std::max(a, b);
  const auto lo = std::lower_bound(bonds.i.begin(), bonds.i.end(), i);
  for (auto it = lo; it != bonds.i.end() && *it == i; ++it) {
    const auto k = static_cast<std::size_t>(std::distance(bonds.i.begin(), it));
    if (bonds.j[k] == j) return long(k);
  }
  return -1;
}

class Xml {
public:
  fmt::memory_buffer buf;

  void open_array(const char* type, const char* name, int n_comp) {
    fmt::format_to(std::back_inserter(buf), R"(        <DataArray type="{}" Name="{}")", type,
                   name);
    if (n_comp > 1) fmt::format_to(std::back_inserter(buf), R"( NumberOfComponents="{}")", n_comp);
    fmt::format_to(std::back_inserter(buf), " format=\"ascii\">\n");
  }
  void close_array() { fmt::format_to(std::back_inserter(buf), "        </DataArray>\n"); }
  void vec(const Vec3& v) { fmt::format_to(std::back_inserter(buf), "{} {} {}\n", v.x, v.y, v.z); }
  template <class T> void value(T v) { fmt::format_to(std::back_inserter(buf), "{}\n", v); }
  void text(const char* s) { fmt::format_to(std::back_inserter(buf), "{}", s); }
};

} // namespace

std::string vtp_text(const System& s, const SnapshotContent& what, SnapshotCounts* counts) {
  const Particles& p = s.balls;
  const std::size_t n = p.size();
  const PairList& pairs = s.pairs();
  if (pairs.first.size() != n + 1)
    throw NumericalError("snapshot of a System before init(): no forces to draw yet");
  const BondList& bonds = s.bonds;
  const auto& bond_force = s.bond_forces();
  const Vec3 len = s.box.length();

  std::vector<Line> lines;
  std::vector<std::uint32_t> image_of; // ball whose image each extra point is
  std::vector<Vec3> image_pos;
  SnapshotCounts c;
  c.n_balls = n;
  // Line from ball i to ball j; through an image, to an extra point at x_i - d instead.
  auto add_line = [&](Line l, std::uint32_t i, std::uint32_t j, const Vec3& d, bool through) {
    l.a = i;
    l.b = j;
    if (through) {
      l.b = static_cast<std::uint32_t>(n + image_of.size());
      image_of.push_back(j);
      image_pos.push_back(p.x[i] - d);
    }
    split(l, d);
    l.grain = p.grain[i] == p.grain[j] ? p.grain[i] : -1;
    lines.push_back(l);
  };

  if (what.contacts) {
    const auto& slot = s.pair_reaction();
    for (std::size_t q = 0; q < pairs.size(); ++q) {
      const std::uint32_t i = pairs.i[q], j = pairs.j[q];
      const Vec3 d = s.pair_separation(q);
      const double rs = p.r[i] + p.r[j];
      if (dot(d, d) >= rs * rs) continue; // listed, not touching (same test as the force pass)
      Line l;
      l.f = -slot[q].f; // the slot holds the reaction on j
      l.state = find_bond(bonds, i, j) >= 0 ? 2 : 0;
      add_line(l, i, j, d, pairs.image[q] != kNoImage);
      ++c.n_contacts;
    }
  }
  if (what.bonds && bond_force.size() == bonds.size()) {
    for (std::size_t k = 0; k < bonds.size(); ++k) {
      if (!bonds.alive[k]) continue;
      const std::uint32_t i = bonds.i[k], j = bonds.j[k];
      // The bond pass takes the nearest image (a bond never spans half a periodic box).
      Vec3 d = p.x[i] - p.x[j];
      bool through = false;
      for (int a = 0; a < 3; ++a) {
        if (!s.box.periodic[a]) continue;
        const double shift = len[a] * std::nearbyint(d[a] / len[a]);
        if (shift != 0) {
          d[a] -= shift;
          through = true;
        }
      }
      Line l;
      l.f = bond_force[k].f;
      l.state = 1;
      add_line(l, i, j, d, through);
      lines.back().grain = bonds.grain[k];
      ++c.n_bonds;
    }
  }
  c.n_image_points = image_of.size();
  const std::size_t np = n + image_of.size();
  auto ball_of = [&](std::size_t k) { return k < n ? k : std::size_t(image_of[k - n]); };

  Xml x;
  x.text("<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n"
         "  <PolyData>\n"
         "    <FieldData>\n");
  fmt::format_to(std::back_inserter(x.buf),
                 "      <DataArray type=\"Float64\" Name=\"TIME\" NumberOfTuples=\"1\" "
                 "format=\"ascii\">{}</DataArray>\n"
                 "      <DataArray type=\"Int64\" Name=\"CYCLE\" NumberOfTuples=\"1\" "
                 "format=\"ascii\">{}</DataArray>\n",
                 s.time(), s.step_count());
  for (const auto& [name, v] : {std::pair{"box_lo", s.box.lo}, std::pair{"box_hi", s.box.hi}})
    fmt::format_to(std::back_inserter(x.buf),
                   "      <DataArray type=\"Float64\" Name=\"{}\" NumberOfComponents=\"3\" "
                   "NumberOfTuples=\"1\" format=\"ascii\">{} {} {}</DataArray>\n",
                   name, v.x, v.y, v.z);
  fmt::format_to(std::back_inserter(x.buf),
                 "    </FieldData>\n"
                 "    <Piece NumberOfPoints=\"{}\" NumberOfVerts=\"0\" NumberOfLines=\"{}\" "
                 "NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
                 "      <Points>\n",
                 np, lines.size());
  x.open_array("Float64", "position", 3);
  for (std::size_t b = 0; b < n; ++b)
    x.vec(p.x[b]);
  for (const Vec3& v : image_pos)
    x.vec(v);
  x.close_array();
  x.text("      </Points>\n"
         "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n");
  x.open_array("Float64", "radius", 1);
  for (std::size_t k = 0; k < np; ++k)
    x.value(k < n ? p.r[k] : 0.0);
  x.close_array();
  x.open_array("Float64", "velocity", 3);
  for (std::size_t k = 0; k < np; ++k)
    x.vec(p.v[ball_of(k)]);
  x.close_array();
  x.open_array("Float64", "spin", 3);
  for (std::size_t k = 0; k < np; ++k)
    x.vec(p.w[ball_of(k)]);
  x.close_array();
  x.open_array("Int32", "grain_id", 1);
  for (std::size_t k = 0; k < np; ++k)
    x.value(p.grain[ball_of(k)]);
  x.close_array();
  x.open_array("Int64", "ball_id", 1);
  for (std::size_t k = 0; k < np; ++k)
    x.value(p.id[ball_of(k)]);
  x.close_array();
  x.open_array("UInt8", "image", 1);
  for (std::size_t k = 0; k < np; ++k)
    x.value(k < n ? 0 : 1);
  x.close_array();
  x.text("      </PointData>\n"
         "      <CellData Scalars=\"normal_force\" Vectors=\"force\">\n");
  x.open_array("Float64", "force", 3);
  for (const Line& l : lines)
    x.vec(l.f);
  x.close_array();
  x.open_array("Float64", "normal_force", 1);
  for (const Line& l : lines)
    x.value(l.fn);
  x.close_array();
  x.open_array("Float64", "shear_force", 1);
  for (const Line& l : lines)
    x.value(l.fs);
  x.close_array();
  x.open_array("Int8", "bond_state", 1);
  for (const Line& l : lines)
    x.value(int(l.state));
  x.close_array();
  x.open_array("Int32", "grain_id", 1);
  for (const Line& l : lines)
    x.value(l.grain);
  x.close_array();
  x.text("      </CellData>\n"
         "      <Lines>\n");
  x.open_array("Int64", "connectivity", 1);
  for (const Line& l : lines)
    fmt::format_to(std::back_inserter(x.buf), "{} {}\n", l.a, l.b);
  x.close_array();
  x.open_array("Int64", "offsets", 1);
  for (std::size_t k = 0; k < lines.size(); ++k)
    x.value(2 * (k + 1));
  x.close_array();
  x.text("      </Lines>\n"
         "    </Piece>\n"
         "  </PolyData>\n"
         "</VTKFile>\n");
  if (counts) *counts = c;
  return fmt::to_string(x.buf);
}

SnapshotCounts write_vtp(const std::string& path, const System& s, const SnapshotContent& what) {
  SnapshotCounts c;
  write_text_atomic(path, vtp_text(s, what, &c));
  return c;
}

} // namespace clastic::dem
