#include "clastic/dem/io/ball_csv.hpp"

#include "clastic/core/error.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

namespace clastic::dem {

namespace {
constexpr const char* kColumns[9] = {"id", "x", "y", "z", "radius", "density", "vx", "vy", "vz"};

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(s);
  while (std::getline(in, cur, sep))
    out.push_back(cur);
  return out;
}
} // namespace

BallFile read_ball_csv(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw InputError({path, 0, 0}, "", "", "cannot open the ball file", "a readable CSV file");
  BallFile out;
  std::string line;
  int ln = 0;
  bool have_box = false, have_header = false;
  while (std::getline(in, line)) {
    ++ln;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (line[0] == '#') {
      std::istringstream ss(line.substr(1));
      std::string word;
      ss >> word;
      if (word != "box") continue;
      double b[6];
      for (double& c : b)
        if (!(ss >> c))
          throw InputError({path, ln, 1}, "box", line, "malformed box line",
                           "# box xlo xhi ylo yhi zlo zhi [periodic xyz]");
      for (int k = 0; k < 6; ++k)
        if (!std::isfinite(b[k]))
          throw InputError({path, ln, 1}, "box", line, "a box corner is not a finite number",
                           "finite xlo xhi ylo yhi zlo zhi");
      for (int a = 0; a < 3; ++a)
        if (!(b[2 * a + 1] > b[2 * a]))
          throw InputError({path, ln, 1}, "box", line,
                           fmt::format("{}hi is not above {}lo", "xyz"[a], "xyz"[a]),
                           "xhi > xlo, yhi > ylo, zhi > zlo");
      out.box.lo = {b[0], b[2], b[4]};
      out.box.hi = {b[1], b[3], b[5]};
      std::string per, axes;
      if (ss >> per && per == "periodic" && ss >> axes)
        for (char a : axes) {
          if (a < 'x' || a > 'z')
            throw InputError({path, ln, 1}, "periodic", axes, "unknown axis", "letters x, y, z");
          out.box.periodic[a - 'x'] = true;
        }
      have_box = true;
      continue;
    }
    if (!have_header) {
      if (line != "id,x,y,z,radius,density,vx,vy,vz")
        throw InputError({path, ln, 1}, "header", line, "unexpected column header",
                         "id,x,y,z,radius,density,vx,vy,vz");
      have_header = true;
      continue;
    }
    const auto f = split(line, ',');
    if (f.size() != 9)
      throw InputError({path, ln, 1}, "row", line, "expected 9 comma-separated fields",
                       "id,x,y,z,radius,density,vx,vy,vz");
    double v[9];
    for (int k = 0; k < 9; ++k) {
      const auto& s = f[k];
      const auto r = std::from_chars(s.data(), s.data() + s.size(), v[k]);
      if (r.ec != std::errc() || r.ptr != s.data() + s.size())
        throw InputError({path, ln, 1}, kColumns[k], s, "not a number", "a decimal number");
      // from_chars reads nan and inf: no column of the format allows them.
      if (!std::isfinite(v[k]))
        throw InputError({path, ln, 1}, kColumns[k], s, "not a finite number",
                         "a finite decimal number");
    }
    if (v[0] != std::floor(v[0]) || std::abs(v[0]) > 9.0e15)
      throw InputError({path, ln, 1}, "id", f[0], "not an integer id", "an integer, |id| <= 9e15");
    if (!(v[4] > 0) || !(v[5] > 0))
      throw InputError({path, ln, 1}, "radius/density", line, "must be positive", "(0, inf)");
    out.balls.add(static_cast<std::int64_t>(v[0]), {v[1], v[2], v[3]}, v[4], v[5],
                  {v[6], v[7], v[8]});
    out.density.push_back(v[5]);
  }
  if (!have_box)
    throw InputError({path, 1, 1}, "box", "", "missing box comment line",
                     "# box xlo xhi ylo yhi zlo zhi periodic xyz");
  return out;
}

} // namespace clastic::dem
