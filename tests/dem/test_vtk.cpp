// ParaView snapshots: the .vtp is well-formed XML (checked by a strict reader here and by
// Python's xml.etree), holds exactly the balls, contacts and intact bonds of a hand-made scene
// (one contact and one bond across the periodic boundary, one contact where a bond broke), and
// every number reads back bit for bit. The .pvd lists each snapshot with its time.
#include "clastic/core/error.hpp"
#include "clastic/dem/io/vtk.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <unistd.h>

using namespace clastic::dem;
namespace fs = std::filesystem;

namespace {

// --- A strict reader for the XML subset VTK writes: declaration, elements with quoted
// attributes, self-closing tags, character data. Throws on anything malformed (unbalanced or
// mismatched tags, unquoted or duplicate attributes, text outside the root).
struct Node {
  std::string name;
  std::map<std::string, std::string> attr;
  std::string text;
  std::vector<std::unique_ptr<Node>> kids;
  const Node* child(const std::string& n) const {
    for (const auto& k : kids)
      if (k->name == n) return k.get();
    return nullptr;
  }
  const Node* array(const std::string& n) const {
    for (const auto& k : kids)
      if (k->name == "DataArray" && k->attr.count("Name") && k->attr.at("Name") == n)
        return k.get();
    return nullptr;
  }
};

class Reader {
public:
  explicit Reader(std::string s) : s_(std::move(s)) {}
  std::unique_ptr<Node> parse() {
    skip_ws();
    if (s_.compare(p_, 5, "<?xml") == 0) {
      p_ = s_.find("?>", p_);
      if (p_ == std::string::npos) fail("unterminated declaration");
      p_ += 2;
    }
    skip_ws();
    auto root = element();
    skip_ws();
    if (p_ != s_.size()) fail("content after the root element");
    return root;
  }

private:
  std::string s_;
  std::size_t p_ = 0;
  [[noreturn]] void fail(const std::string& why) {
    throw std::runtime_error("XML at " + std::to_string(p_) + ": " + why);
  }
  void skip_ws() {
    while (p_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[p_])))
      ++p_;
  }
  std::string name() {
    const std::size_t b = p_;
    while (p_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[p_])) || s_[p_] == '_'))
      ++p_;
    if (p_ == b) fail("expected a name");
    return s_.substr(b, p_ - b);
  }
  std::unique_ptr<Node> element() {
    if (s_[p_] != '<') fail("expected '<'");
    ++p_;
    auto n = std::make_unique<Node>();
    n->name = name();
    for (;;) {
      skip_ws();
      if (s_.compare(p_, 2, "/>") == 0) {
        p_ += 2;
        return n;
      }
      if (s_[p_] == '>') {
        ++p_;
        break;
      }
      const std::string key = name();
      if (s_[p_] != '=' || s_[p_ + 1] != '"') fail("attribute " + key + " not quoted");
      p_ += 2;
      const std::size_t e = s_.find('"', p_);
      if (e == std::string::npos) fail("unterminated attribute");
      const std::string value = s_.substr(p_, e - p_);
      if (value.find('<') != std::string::npos) fail("'<' in an attribute value");
      if (!n->attr.emplace(key, value).second) fail("duplicate attribute " + key);
      p_ = e + 1;
    }
    for (;;) {
      const std::size_t lt = s_.find('<', p_);
      if (lt == std::string::npos) fail("unterminated element " + n->name);
      n->text += s_.substr(p_, lt - p_);
      p_ = lt;
      if (s_.compare(p_, 2, "</") == 0) {
        p_ += 2;
        if (name() != n->name) fail("mismatched closing tag for " + n->name);
        skip_ws();
        if (s_[p_] != '>') fail("expected '>'");
        ++p_;
        return n;
      }
      n->kids.push_back(element());
    }
  }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<double> numbers(const Node* a) {
  EXPECT_NE(a, nullptr);
  std::vector<double> out;
  if (!a) return out;
  EXPECT_EQ(a->attr.at("format"), "ascii");
  std::istringstream in(a->text);
  std::string tok;
  while (in >> tok)
    out.push_back(std::strtod(tok.c_str(), nullptr));
  return out;
}

struct TempDir {
  fs::path path;
  TempDir() : path(fs::temp_directory_path() / ("clastic_test_vtk_" + std::to_string(getpid()))) {
    fs::remove_all(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

constexpr double kMm = 1e-3, kR = 1e-3, kKn = 1e4;

// Heavy balls (they barely move in a few steps) in a periodic 10 mm cube:
//   0-1  contact across x (A at x = 0.5, B at x = 9.7: gap through the image 0.8 mm);
//   2-3  contact inside the box (overlap 0.1 mm);
//   4-5  bond across y (distance through the image 1.8 mm, d0 1.9 mm: compressed);
//   6-7  bond inside (distance 2.05 mm, d0 2 mm: in tension, below strength);
//   8-9  bond pulled beyond its strength (breaks at init), balls touching: a contact with
//        bond_state 2 from the next step on;
//   10   alone.
System scene() {
  System s;
  s.box.lo = {0, 0, 0};
  s.box.hi = {10 * kMm, 10 * kMm, 10 * kMm};
  s.box.periodic = {true, true, true};
  const double rho = 1e12;
  const Vec3 pos[] = {{0.5, 5, 5}, {9.7, 5, 5},  {5, 5, 5}, {6.9, 5, 5}, {5, 0.9, 5}, {5, 9.1, 5},
                      {2, 2, 2},   {2, 2, 4.05}, {8, 8, 2}, {8, 8, 3.9}, {8, 2, 8}};
  for (int b = 0; b < 11; ++b) {
    // Distinct values that need all 17 digits, to exercise the round trip.
    const Vec3 v{1e-3 / 3.0 * (b + 1), -2e-3 / 7.0 * b, 1e-4 * std::sqrt(2.0 + b)};
    s.balls.add(100 + b, pos[b] * kMm, kR * (1 + 1e-3 * b / 3.0), rho, v, b / 2);
    s.balls.w.back() = {0.1 / 3.0 * b, 1.0 / 7.0, -std::sqrt(3.0 * b + 1)};
  }
  s.bonds.add(4, 5, 1.9 * kMm, kKn, kKn, 1.0, 1.0, 2);
  s.bonds.add(6, 7, norm(pos[7] - pos[6]) * kMm - 0.05 * kMm, kKn, kKn, 1.0, 1.0, 3);
  s.bonds.add(8, 9, 1.0 * kMm, kKn, kKn, 1e-3, 1.0, 4);
  s.set_contact_law({kKn, kKn, 0, 0, 0.5});
  s.set_time_step(1e-6);
  s.set_skin(0.2 * kMm);
  return s;
}

struct Parsed {
  std::string text;
  std::unique_ptr<Node> root;
  const Node* piece = nullptr;
};

Parsed parse_file(const fs::path& p) {
  Parsed out;
  out.text = slurp(p);
  out.root = Reader(out.text).parse();
  EXPECT_EQ(out.root->name, "VTKFile");
  EXPECT_EQ(out.root->attr.at("type"), "PolyData");
  const Node* poly = out.root->child("PolyData");
  EXPECT_NE(poly, nullptr);
  if (poly) out.piece = poly->child("Piece");
  EXPECT_NE(out.piece, nullptr);
  return out;
}

} // namespace

TEST(Vtk, SnapshotHoldsTheSceneAndRoundTripsEveryNumber) {
  System s = scene();
  s.init();
  s.run(3);
  ASSERT_EQ(s.break_events().size(), 1u); // 8-9 broke in tension
  TempDir tmp;
  const fs::path file = tmp.path / "one.vtp";
  const SnapshotCounts c = write_vtp(file.string(), s);
  EXPECT_EQ(c.n_balls, 11u);
  EXPECT_EQ(c.n_contacts, 3u);
  EXPECT_EQ(c.n_bonds, 2u);
  EXPECT_EQ(c.n_image_points, 2u); // contact 0-1 and bond 4-5

  const Parsed f = parse_file(file);
  ASSERT_NE(f.piece, nullptr);
  const Node& piece = *f.piece;
  const std::size_t np = 13, nl = 5;
  EXPECT_EQ(piece.attr.at("NumberOfPoints"), std::to_string(np));
  EXPECT_EQ(piece.attr.at("NumberOfLines"), std::to_string(nl));

  // Points and point data: balls first, bitwise equal to the state.
  const auto x = numbers(piece.child("Points")->array("position"));
  const Node* pd = piece.child("PointData");
  const auto r = numbers(pd->array("radius")), v = numbers(pd->array("velocity")),
             w = numbers(pd->array("spin")), g = numbers(pd->array("grain_id")),
             id = numbers(pd->array("ball_id")), img = numbers(pd->array("image"));
  ASSERT_EQ(x.size(), 3 * np);
  ASSERT_EQ(r.size(), np);
  ASSERT_EQ(v.size(), 3 * np);
  ASSERT_EQ(w.size(), 3 * np);
  ASSERT_EQ(id.size(), np);
  for (std::size_t b = 0; b < 11; ++b) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(x[3 * b + k], s.balls.x[b][k]) << "ball " << b;
      EXPECT_EQ(v[3 * b + k], s.balls.v[b][k]) << "ball " << b;
      EXPECT_EQ(w[3 * b + k], s.balls.w[b][k]) << "ball " << b;
    }
    EXPECT_EQ(r[b], s.balls.r[b]);
    EXPECT_EQ(g[b], s.balls.grain[b]);
    EXPECT_EQ(id[b], double(s.balls.id[b]));
    EXPECT_EQ(img[b], 0.0);
  }
  for (std::size_t k = 11; k < np; ++k) {
    EXPECT_EQ(img[k], 1.0);
    EXPECT_EQ(r[k], 0.0); // image ends draw no glyph
  }

  // Lines: endpoints, kinds and forces against the laws (no dashpots here).
  const Node* lines = piece.child("Lines");
  const auto conn = numbers(lines->array("connectivity"));
  const auto off = numbers(lines->array("offsets"));
  const Node* cd = piece.child("CellData");
  const auto force = numbers(cd->array("force")), fn = numbers(cd->array("normal_force")),
             fs_ = numbers(cd->array("shear_force")), state = numbers(cd->array("bond_state")),
             lg = numbers(cd->array("grain_id"));
  ASSERT_EQ(conn.size(), 2 * nl);
  ASSERT_EQ(off.size(), nl);
  ASSERT_EQ(force.size(), 3 * nl);
  ASSERT_EQ(state.size(), nl);
  int seen_contact = 0, seen_broken = 0, seen_bond = 0;
  for (std::size_t l = 0; l < nl; ++l) {
    EXPECT_EQ(off[l], double(2 * (l + 1)));
    const auto a = std::size_t(conn[2 * l]), b = std::size_t(conn[2 * l + 1]);
    ASSERT_LT(a, 11u); // lines start at a real ball
    ASSERT_LT(b, np);
    const std::size_t bb = b < 11 ? b : std::size_t(id[b]) - 100; // the ball b stands for
    // The drawn segment is the interaction itself: never longer than the pair's reach (no
    // line across the box), and its length is the separation used by the force.
    const Vec3 xa{x[3 * a], x[3 * a + 1], x[3 * a + 2]}, xb{x[3 * b], x[3 * b + 1], x[3 * b + 2]};
    const double len = norm(xa - xb);
    EXPECT_LT(len, 2.1 * kMm) << "line " << l;
    const double rs = s.balls.r[a] + s.balls.r[bb];
    const Vec3 fv{force[3 * l], force[3 * l + 1], force[3 * l + 2]};
    // Normal and shear parts recompose the force (the spins give a small shear part).
    EXPECT_NEAR(fn[l] * fn[l] + fs_[l] * fs_[l], dot(fv, fv), 1e-12 * dot(fv, fv));
    if (state[l] == 1) {
      ++seen_bond;
      const long k = a == 4 ? 0 : 1;
      ASSERT_TRUE((a == 4 && bb == 5) || (a == 6 && bb == 7));
      EXPECT_NEAR(fn[l], kKn * (s.bonds.d0[std::size_t(k)] - len), 1e-9 * kKn * kMm);
      EXPECT_EQ(lg[l], double(s.bonds.grain[std::size_t(k)]));
      EXPECT_EQ(b >= 11, a == 4); // only the bond across y goes through an image
    } else {
      // Contact: F_n = kn (r_a + r_b - |d|) (contact_linear.hpp), compression positive.
      EXPECT_NEAR(fn[l], kKn * (rs - len), 1e-9 * kKn * kMm);
      EXPECT_GT(fn[l], 0.0);
      if (state[l] == 2) {
        ++seen_broken;
        EXPECT_TRUE(a == 8 && bb == 9);
      } else {
        EXPECT_EQ(state[l], 0.0);
        ++seen_contact;
        EXPECT_TRUE((a == 0 && bb == 1) || (a == 2 && bb == 3));
        EXPECT_EQ(b >= 11, a == 0);
      }
    }
  }
  EXPECT_EQ(seen_contact, 2);
  EXPECT_EQ(seen_broken, 1);
  EXPECT_EQ(seen_bond, 2);

  // Field data: time and cycle for ParaView, the box.
  const Node* fd = f.root->child("PolyData")->child("FieldData");
  ASSERT_NE(fd, nullptr);
  EXPECT_EQ(numbers(fd->array("TIME")).at(0), s.time());
  EXPECT_EQ(numbers(fd->array("CYCLE")).at(0), double(s.step_count()));
  EXPECT_EQ(numbers(fd->array("box_hi")).at(2), s.box.hi.z);
}

TEST(Vtk, PythonXmlParserReadsTheSameCounts) {
  if (!fs::exists("/usr/bin/python3")) GTEST_SKIP() << "no /usr/bin/python3";
  System s = scene();
  s.init();
  s.run(2);
  TempDir tmp;
  SnapshotSeries series(tmp.path.string(), "scene");
  series.add(s);
  const fs::path out = tmp.path / "counts.txt";
  const std::string cmd =
      "/usr/bin/python3 -c \"import sys, xml.etree.ElementTree as ET\n"
      "r = ET.parse(sys.argv[1]).getroot(); p = r.find('PolyData/Piece')\n"
      "a = {d.get('Name'): d for d in p.iter('DataArray')}\n"
      "c = ET.parse(sys.argv[2]).getroot().findall('Collection/DataSet')\n"
      "print(p.get('NumberOfPoints'), p.get('NumberOfLines'), len(a['position'].text.split()),"
      " len(a['connectivity'].text.split()), len(c), c[0].get('file'), c[0].get('timestep'))\" " +
      (tmp.path / "scene_000000002.vtp").string() + " " + series.pvd_path() + " > " + out.string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::istringstream in(slurp(out));
  std::size_t np = 0, nl = 0, nx = 0, nc = 0, nd = 0;
  std::string file;
  double t = 0;
  in >> np >> nl >> nx >> nc >> nd >> file >> t;
  EXPECT_EQ(np, 13u);
  EXPECT_EQ(nl, 5u);
  EXPECT_EQ(nx, 3 * np);
  EXPECT_EQ(nc, 2 * nl);
  EXPECT_EQ(nd, 1u);
  EXPECT_EQ(file, "scene_000000002.vtp");
  EXPECT_EQ(t, s.time());
}

TEST(Vtk, SeriesIndexListsEverySnapshotWithItsTimeAndLeavesNoTemporaries) {
  System s = scene();
  s.init();
  TempDir tmp;
  SnapshotSeries series(tmp.path.string(), "run");
  std::vector<double> times;
  for (int k = 0; k < 3; ++k) {
    s.run(5);
    series.add(s);
    times.push_back(s.time());
    // The index is valid after every add: a killed run leaves the snapshots it finished.
    const auto root = Reader(slurp(series.pvd_path())).parse();
    EXPECT_EQ(root->attr.at("type"), "Collection");
    const Node* col = root->child("Collection");
    ASSERT_NE(col, nullptr);
    ASSERT_EQ(col->kids.size(), std::size_t(k + 1));
    for (int e = 0; e <= k; ++e) {
      const Node& ds = *col->kids[std::size_t(e)];
      EXPECT_EQ(std::strtod(ds.attr.at("timestep").c_str(), nullptr), times[std::size_t(e)]);
      EXPECT_TRUE(fs::exists(tmp.path / ds.attr.at("file"))) << ds.attr.at("file");
    }
  }
  series.add(s); // same step again: replaced, not listed twice
  EXPECT_EQ(series.entries().size(), 3u);
  std::size_t n_files = 0;
  for (const auto& e : fs::directory_iterator(tmp.path)) {
    ++n_files;
    EXPECT_NE(e.path().filename().string().front(), '.') << "temporary left: " << e.path();
  }
  EXPECT_EQ(n_files, 4u); // 3 snapshots + the index
}

TEST(Vtk, RefusesASystemBeforeInitAndABadName) {
  System s = scene();
  EXPECT_THROW((void)vtp_text(s), clastic::NumericalError);
  TempDir tmp;
  EXPECT_THROW(SnapshotSeries(tmp.path.string(), "a/b"), clastic::IoError);
  EXPECT_THROW(SnapshotSeries(tmp.path.string(), ""), clastic::IoError);
}
