#include "clastic/constitutive/material.hpp"

#include <cmath>

namespace clastic::constitutive {

double mean_stress(const Vec6& s) {
  return (s[0] + s[1] + s[2]) / 3.0;
}

double deviator_q(const Vec6& s) {
  // q = sqrt(3 J2), J2 = 1/2 s:s with the shear components counted twice.
  const double p = mean_stress(s);
  const double a = s[0] - p, b = s[1] - p, c = s[2] - p;
  const double j2 = 0.5 * (a * a + b * b + c * c) + s[3] * s[3] + s[4] * s[4] + s[5] * s[5];
  return std::sqrt(3.0 * j2);
}

double volumetric_strain(const Vec6& e) {
  return e[0] + e[1] + e[2];
}

double shear_strain(const Vec6& e) {
  // eps_q = sqrt(2/3 e:e), e the deviatoric strain; Voigt shear is engineering (2 eps_ij).
  const double ev = volumetric_strain(e) / 3.0;
  const double a = e[0] - ev, b = e[1] - ev, c = e[2] - ev;
  const double ee = a * a + b * b + c * c + 0.5 * (e[3] * e[3] + e[4] * e[4] + e[5] * e[5]);
  return std::sqrt(2.0 / 3.0 * ee);
}

} // namespace clastic::constitutive
