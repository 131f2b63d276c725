#include "clastic/dem/engine/random.hpp"

#include <cmath>
#include <numbers>

namespace clastic::dem {

std::uint64_t Rng::index(std::uint64_t n) {
  // Rejection: [t, 2^64) with t = 2^64 mod n holds a whole number of copies of every residue,
  // so x mod n is exactly uniform; t = (2^64 - n) mod n is computed in unsigned arithmetic.
  const std::uint64_t t = (std::uint64_t{0} - n) % n;
  std::uint64_t x = engine_();
  while (x < t)
    x = engine_();
  return x % n;
}

double Rng::normal() {
  // Marsaglia & Bray (1964) polar method: (u, v) uniform in the unit disc, s = u^2 + v^2, then
  // u sqrt(-2 ln s / s) and v sqrt(-2 ln s / s) are independent standard normals.
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u = 0, v = 0, s = 0;
  do {
    u = 2.0 * uniform() - 1.0;
    v = 2.0 * uniform() - 1.0;
    s = u * u + v * v;
  } while (s >= 1.0 || s == 0.0);
  const double f = std::sqrt(-2.0 * std::log(s) / s);
  spare_ = v * f;
  has_spare_ = true;
  return u * f;
}

double Rng::weibull(double m) {
  return std::pow(-std::log(uniform_open()), 1.0 / m);
}

Eigen::Matrix3d Rng::rotation() {
  // Shoemake (1992): with u1, u2, u3 uniform on [0, 1), the quaternion
  //   (sqrt(1-u1) sin 2pi u2, sqrt(1-u1) cos 2pi u2, sqrt(u1) sin 2pi u3, sqrt(u1) cos 2pi u3)
  // is uniform on the unit 3-sphere, hence the rotation is Haar-distributed.
  const double u1 = uniform(), u2 = uniform(), u3 = uniform();
  const double two_pi = 2.0 * std::numbers::pi;
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  const double x = a * std::sin(two_pi * u2), y = a * std::cos(two_pi * u2);
  const double z = b * std::sin(two_pi * u3), w = b * std::cos(two_pi * u3);
  Eigen::Matrix3d r;
  r << 1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w), //
      2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),  //
      2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y);
  return r;
}

} // namespace clastic::dem
