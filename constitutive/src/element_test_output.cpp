// Output columns of an element test, by glossary name (element_test.hpp).
#include "clastic/constitutive/element_test.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <functional>
#include <map>
#include <stdexcept>

namespace clastic::constitutive {

namespace {

// Sign of the triaxial deviator: + when the axial (x) component exceeds the lateral mean, for
// tensors without shear (principal on the axes); sqrt(3 J2) >= 0 carries no sign otherwise.
double triaxial_sign(const Vec6& t, double shear_factor) {
  const double shear = shear_factor * (std::abs(t[3]) + std::abs(t[4]) + std::abs(t[5]));
  if (shear > 1e-12 * t.head<3>().cwiseAbs().maxCoeff()) return 1.0;
  return t[0] - 0.5 * (t[1] + t[2]) < 0 ? -1.0 : 1.0;
}

// Principal values, descending; `shear_factor` 1 for stress, 1/2 for engineering strain.
Eigen::Vector3d principal(const Vec6& t, double shear_factor) {
  Eigen::Matrix3d m;
  const double yz = shear_factor * t[3], xz = shear_factor * t[4], xy = shear_factor * t[5];
  m << t[0], xy, xz, xy, t[1], yz, xz, yz, t[2];
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m, Eigen::EigenvaluesOnly);
  const Eigen::Vector3d ev = es.eigenvalues(); // ascending
  return {ev[2], ev[1], ev[0]};
}

double signed_q(const Vec6& s) {
  return triaxial_sign(s, 1.0) * deviator_q(s);
}
double signed_eps_q(const Vec6& e) {
  return triaxial_sign(e, 0.5) * shear_strain(e);
}

using Column = std::function<double(const ElementStep&)>;

const std::vector<std::pair<std::string, Column>>& columns() {
  static const std::vector<std::pair<std::string, Column>> c = {
      {"step", [](const ElementStep&) { return 0.0; }}, // filled with the row index
      {"stage", [](const ElementStep& s) { return double(s.stage); }},
      {"p", [](const ElementStep& s) { return mean_stress(s.sigma); }},
      {"q", [](const ElementStep& s) { return signed_q(s.sigma); }},
      {"eta", [](const ElementStep& s) { return signed_q(s.sigma) / mean_stress(s.sigma); }},
      {"u", [](const ElementStep& s) { return s.u; }},
      {"eps_v", [](const ElementStep& s) { return volumetric_strain(s.eps); }},
      {"eps_q", [](const ElementStep& s) { return signed_eps_q(s.eps); }},
      {"eps_a", [](const ElementStep& s) { return s.eps[0]; }},
      {"eps_r", [](const ElementStep& s) { return 0.5 * (s.eps[1] + s.eps[2]); }},
      {"sigma_a", [](const ElementStep& s) { return s.sigma[0]; }},
      {"sigma_r", [](const ElementStep& s) { return 0.5 * (s.sigma[1] + s.sigma[2]); }},
      {"k0", [](const ElementStep& s) { return 0.5 * (s.sigma[1] + s.sigma[2]) / s.sigma[0]; }},
      {"e", [](const ElementStep& s) { return s.v - 1.0; }},
      {"v", [](const ElementStep& s) { return s.v; }},
      // here: the material's internal variables (pc, breakage, ...), see element_test_series
      {"sigma_1", [](const ElementStep& s) { return principal(s.sigma, 1.0)[0]; }},
      {"sigma_2", [](const ElementStep& s) { return principal(s.sigma, 1.0)[1]; }},
      {"sigma_3", [](const ElementStep& s) { return principal(s.sigma, 1.0)[2]; }},
      {"eps_1", [](const ElementStep& s) { return principal(s.eps, 0.5)[0]; }},
      {"eps_2", [](const ElementStep& s) { return principal(s.eps, 0.5)[1]; }},
      {"eps_3", [](const ElementStep& s) { return principal(s.eps, 0.5)[2]; }},
      {"yielding", [](const ElementStep& s) { return s.plastic ? 1.0 : 0.0; }},
      {"iterations", [](const ElementStep& s) { return double(s.iterations); }},
      {"substeps", [](const ElementStep& s) { return double(s.substeps); }},
      {"cuts", [](const ElementStep& s) { return double(s.cuts); }},
  };
  return c;
}

} // namespace

std::vector<std::string> element_test_series_names(const ElementTestResult& r) {
  std::vector<std::string> n;
  for (const auto& [name, f] : columns()) {
    n.push_back(name);
    if (name == "v") n.insert(n.end(), r.internal_names.begin(), r.internal_names.end());
  }
  return n;
}

std::vector<double> element_test_series(const ElementTestResult& r, const std::string& name) {
  for (std::size_t k = 0; k < r.internal_names.size(); ++k) {
    if (r.internal_names[k] != name) continue;
    std::vector<double> out(r.steps.size());
    for (std::size_t i = 0; i < r.steps.size(); ++i)
      out[i] = r.steps[i].internal[k];
    return out;
  }
  for (const auto& [n, f] : columns()) {
    if (n != name) continue;
    std::vector<double> out(r.steps.size());
    for (std::size_t i = 0; i < r.steps.size(); ++i)
      out[i] = name == "step" ? double(i) : f(r.steps[i]);
    return out;
  }
  throw std::invalid_argument("element_test_series: no column '" + name + "'");
}

} // namespace clastic::constitutive
