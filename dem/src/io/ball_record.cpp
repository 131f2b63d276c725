// Ball records: the compact, exact form of a ball file (layout in clastic/dem/io/ball_csv.hpp).
#include "clastic/dem/io/ball_csv.hpp"

#include "clastic/core/error.hpp"
#include "clastic/core/record.hpp"

#include <fmt/format.h>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <vector>

namespace clastic::dem {

namespace {

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// The decimal of `v` with `digits` significant digits, as (significand, exponent); false where
// it does not read back as `v` bitwise.
bool to_decimal(double v, int digits, std::int64_t& s, std::int64_t& e) {
  if (v == 0) {
    s = 0;
    e = std::signbit(v) ? 1 : 0;
    return true;
  }
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific, digits - 1);
  if (r.ec != std::errc()) return false;
  // d[.ddd]e±XX
  std::int64_t m = 0;
  int n = 0;
  const char* p = buf;
  const bool neg = *p == '-';
  if (neg) ++p;
  for (; p < r.ptr && *p != 'e'; ++p)
    if (*p >= '0' && *p <= '9') m = 10 * m + (*p - '0'), ++n;
  if (p == r.ptr) return false;
  int ex = 0;
  const auto re = std::from_chars(p + 1 + (p[1] == '+'), r.ptr, ex);
  if (re.ec != std::errc()) return false;
  s = neg ? -m : m;
  e = ex - (n - 1);
  double back = 0;
  const auto rb = std::from_chars(buf, r.ptr, back);
  return rb.ec == std::errc() && same_bits(back, v);
}

double from_decimal(std::int64_t s, std::int64_t e, const std::string& path, const char* what) {
  if (s == 0) {
    if (e != 0 && e != 1)
      throw InputError({path, 0, 0}, what, fmt::format("0 x 10^{}", e),
                       "a zero's exponent must be 0 (+0) or 1 (-0)", "0 or 1");
    return e == 1 ? -0.0 : 0.0;
  }
  char buf[64];
  const auto end = fmt::format_to_n(buf, sizeof buf - 1, "{}e{}", s, e).out;
  double v = 0;
  const auto r = std::from_chars(buf, end, v);
  if (r.ec != std::errc() || r.ptr != end || !std::isfinite(v))
    throw InputError({path, 0, 0}, what, std::string(buf, end), "not a finite number",
                     "a significand and exponent of a finite double");
  return v;
}

// Decimals of `values` with the fewest significant digits (1 to 17) that bring every one back.
void encode(const std::vector<double>& values, std::vector<std::int64_t>& s,
            std::vector<std::int64_t>& e, const std::string& what) {
  s.assign(values.size(), 0);
  e.assign(values.size(), 0);
  for (int digits = 1; digits <= 17; ++digits) {
    bool ok = true;
    for (std::size_t k = 0; k < values.size() && ok; ++k)
      ok = to_decimal(values[k], digits, s[k], e[k]);
    if (ok) return;
  }
  throw IoError(fmt::format("ball record: a value of {} has no decimal that reads back bitwise "
                            "(not finite?)",
                            what));
}

void write_decimal(RecordWriter& w, const std::string& group, const std::vector<double>& values,
                   const std::string& unit) {
  std::vector<std::int64_t> s, e;
  encode(values, s, e, group);
  w.write(group + "/significand", s);
  w.write(group + "/exponent", e);
  w.attribute(group, "unit", unit);
}

std::vector<double> read_decimal(const RecordReader& r, const std::string& group, std::size_t n,
                                 const std::string& path) {
  for (const char* leaf : {"/significand", "/exponent"})
    if (!r.has(group + leaf))
      throw InputError({path, 0, 0}, group + leaf, "", "missing dataset of the ball record",
                       "the layout of docs/dem-scenes.md, \"Ball files\"");
  const auto s = r.integers(group + "/significand");
  const auto e = r.integers(group + "/exponent");
  if (s.size() != n || e.size() != n)
    throw InputError({path, 0, 0}, group, fmt::format("{} and {} numbers", s.size(), e.size()),
                     "wrong length", fmt::format("{} numbers each", n));
  std::vector<double> out(n);
  for (std::size_t k = 0; k < n; ++k)
    out[k] = from_decimal(s[k], e[k], path, group.c_str());
  return out;
}

// Column order: x of every ball, then y, then z (the lattice structure of a column compresses).
std::vector<double> columns(const std::vector<Vec3>& a) {
  const std::size_t n = a.size();
  std::vector<double> out(3 * n);
  for (std::size_t b = 0; b < n; ++b)
    for (int k = 0; k < 3; ++k)
      out[std::size_t(k) * n + b] = a[b][k];
  return out;
}

bool same_state(const BallFile& a, const BallFile& b) {
  const auto& p = a.balls;
  const auto& q = b.balls;
  if (p.size() != q.size() || a.density.size() != p.size() || b.density.size() != q.size() ||
      a.box.periodic != b.box.periodic)
    return false;
  for (int k = 0; k < 3; ++k)
    if (!same_bits(a.box.lo[k], b.box.lo[k]) || !same_bits(a.box.hi[k], b.box.hi[k])) return false;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.id[i] != q.id[i] || !same_bits(p.r[i], q.r[i]) || !same_bits(p.m[i], q.m[i]) ||
        !same_bits(a.density[i], b.density[i]))
      return false;
    for (int k = 0; k < 3; ++k)
      if (!same_bits(p.x[i][k], q.x[i][k]) || !same_bits(p.v[i][k], q.v[i][k])) return false;
  }
  return true;
}

} // namespace

void write_ball_record(const std::string& path, const BallFile& state, const std::string& source) {
  const auto& p = state.balls;
  const std::size_t n = p.size();
  RecordWriter w(path, "ball_state");
  w.attribute("/", "source", source);
  const auto& bx = state.box;
  w.write("box/box_lo", std::vector<double>{bx.lo.x, bx.lo.y, bx.lo.z});
  w.write("box/box_hi", std::vector<double>{bx.hi.x, bx.hi.y, bx.hi.z});
  w.write("box/periodic",
          std::vector<std::int64_t>{bx.periodic[0], bx.periodic[1], bx.periodic[2]});
  w.write("balls/ball_id", std::vector<std::int64_t>(p.id.begin(), p.id.end()));
  if (state.density.size() != n)
    throw IoError(fmt::format("{}: {} densities for {} balls", path, state.density.size(), n));
  write_decimal(w, "balls/position", columns(p.x), "m");
  write_decimal(w, "balls/velocity", columns(p.v), "m/s");
  write_decimal(w, "balls/radius", p.r, "m");
  write_decimal(w, "balls/density", state.density, "kg/m^3");
  w.commit();
  if (!same_state(read_ball_record(path), state))
    throw IoError(fmt::format("{}: the ball record does not read back bitwise", path));
}

BallFile read_ball_record(const std::string& path) {
  const RecordReader r(path);
  if (r.attribute("/", "kind") != "ball_state")
    throw InputError({path, 0, 0}, "kind", r.attribute("/", "kind"), "not a ball record",
                     "ball_state");
  for (const char* d : {"box/box_lo", "box/box_hi", "box/periodic", "balls/ball_id"})
    if (!r.has(d))
      throw InputError({path, 0, 0}, d, "", "missing dataset of the ball record",
                       "the layout of docs/dem-scenes.md, \"Ball files\"");
  BallFile out;
  const auto lo = r.reals("box/box_lo"), hi = r.reals("box/box_hi");
  const auto per = r.integers("box/periodic");
  if (lo.size() != 3 || hi.size() != 3 || per.size() != 3)
    throw InputError({path, 0, 0}, "box", "", "box_lo, box_hi and periodic need 3 numbers each",
                     "x y z");
  for (int a = 0; a < 3; ++a) {
    if (!(std::isfinite(lo[a]) && std::isfinite(hi[a]) && hi[a] > lo[a]))
      throw InputError({path, 0, 0}, "box", fmt::format("{} {}", lo[a], hi[a]),
                       fmt::format("{}hi is not above {}lo", "xyz"[a], "xyz"[a]),
                       "finite corners, hi > lo");
    out.box.lo[a] = lo[a];
    out.box.hi[a] = hi[a];
    out.box.periodic[std::size_t(a)] = per[std::size_t(a)] != 0;
  }
  const auto id = r.integers("balls/ball_id");
  const std::size_t n = id.size();
  const auto x = read_decimal(r, "balls/position", 3 * n, path);
  const auto v = read_decimal(r, "balls/velocity", 3 * n, path);
  const auto rad = read_decimal(r, "balls/radius", n, path);
  const auto rho = read_decimal(r, "balls/density", n, path);
  for (std::size_t b = 0; b < n; ++b) {
    if (!(rad[b] > 0) || !(rho[b] > 0))
      throw InputError({path, 0, 0}, "radius/density", fmt::format("ball {}", id[b]),
                       "must be positive", "(0, inf)");
    out.balls.add(id[b], {x[b], x[n + b], x[2 * n + b]}, rad[b], rho[b],
                  {v[b], v[n + b], v[2 * n + b]});
  }
  out.density = rho;
  return out;
}

BallFile read_ball_file(const std::string& path) {
  static constexpr unsigned char kHdf5[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
  std::ifstream in(path, std::ios::binary);
  char head[8] = {};
  if (in) in.read(head, sizeof head);
  if (in && std::memcmp(head, kHdf5, sizeof head) == 0) return read_ball_record(path);
  return read_ball_csv(path);
}

} // namespace clastic::dem
