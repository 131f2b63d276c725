// A small laboratory sample shared by the test_lab*.cpp tests: 27 grains of 13 balls (HCP,
// cutoff d: the centre and its 12 neighbours, 36 bonds, D = 3 d) on a 3 x 3 x 3 grid inside the
// six walls, packed by isotropic compression to 2 MPa. Bonds of 5 N by the paper's flaw scheme
// (flawed bonds 0.25 N): a few per cent break by 20 MPa. Built once per test program (a few
// seconds) and copied by each test, as a probe fan copies its branch state.
#pragma once

#include "clastic/dem/lab/lab.hpp"

#include <map>

namespace clastic::dem::testing {

inline GridSampleSpec small_grid_spec(double bond_strength) {
  GridSampleSpec g;
  g.n = {3, 3, 3};
  g.spacing = 1.02;
  g.seed = 7;
  g.grain.cutoff_ratio = 1.0; // 13 balls
  g.grain.ball_diameter = 1e-4;
  g.bonds.scheme = StrengthScheme::Flaws;
  g.bonds.normal_strength = bond_strength;
  g.bonds.shear_strength = bond_strength;
  return g;
}

inline LabControl small_control() {
  LabControl c;
  c.measure_every = 20;
  c.walls.v_max = 1.0;
  return c;
}

inline Stage isotropic_stage(double pressure, double rate = 2e11) {
  Stage s;
  s.kind = StageKind::Isotropic;
  s.name = "iso";
  s.pressure = pressure;
  s.rate = rate;
  s.stop.max_steps = 200000;
  return s;
}

struct PackedSample {
  Sample sample;
  LabReference ref;
  LabSeries series;
  StageResult packing;
};

/// The grid sample packed to `p0` (copied from a cache per bond strength).
inline const PackedSample& packed_sample(double bond_strength = 5.0, double p0 = 2e6) {
  static std::map<std::pair<double, double>, PackedSample> cache; // references stay valid
  if (auto it = cache.find({bond_strength, p0}); it != cache.end()) return it->second;
  PackedSample ps;
  ps.sample = grid_sample(small_grid_spec(bond_strength), small_control().walls);
  ps.ref.length0 = box_size(ps.sample.system);
  // Packed with bonds a million times stronger, then given their strengths (the paper's
  // preparation does the same): the packed state is bitwise the same for every bond strength.
  BondList& b = ps.sample.system.bonds;
  const std::vector<double> tensile = b.normal_strength, shear = b.shear_strength;
  for (auto& x : b.normal_strength)
    x *= 1e6;
  for (auto& x : b.shear_strength)
    x *= 1e6;
  ps.packing = run_stage(ps.sample, isotropic_stage(p0), 0, small_control(), ps.ref, ps.series);
  b.normal_strength = tensile;
  b.shear_strength = shear;
  // Strains of the tests count from the packed state.
  ps.ref.length0 = box_size(ps.sample.system);
  return cache.emplace(std::make_pair(bond_strength, p0), std::move(ps)).first->second;
}

} // namespace clastic::dem::testing
