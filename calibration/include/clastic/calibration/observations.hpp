// Observations for the calibration (docs/calibration.md): every laboratory path in one form,
// whether it comes from a DEM laboratory record (`clastic lab`: the main series' stages and
// each probe of a fan under /probes/<name>) or from an element-test record (synthetic tests).
//
// Conventions (tested in tests/calibration/test_observations.cpp):
//  - the DEM's axial axis z is the element test's x; both sign compression positive and define
//    q = s_a - (s_r1 + s_r2) / 2 and eps_q = 2/3 (e_a - (e_r1 + e_r2) / 2), signed;
//  - strains count from the path's start (a probe's from its branch point); the DEM's strains
//    are natural strains of the box, and the element test's v = v0 exp(-eps_v) makes its eps_v
//    natural too, so eps_v = ln(v0 / v) on both sides;
//  - the DEM's void ratio is e_macro (grains as solid spheres of their bounding diameter).
#pragma once

#include "clastic/core/error.hpp"

#include <string>
#include <vector>

namespace clastic::calibration {

/// How a path was driven: the forward model drives the material point the same way.
enum class Control {
  Isotropic,   ///< p ramped, q = 0 (loading or unloading); matched on p
  Oedometric,  ///< axial strain, lateral strains zero; matched on eps_a
  ProbeStress, ///< straight stress path (dp, dq) under stress control; matched on the path length
  ProbeStrain, ///< straight stress path (dp, dq) driven by axial strain; matched on eps_a
};

const char* control_name(Control c);

/// The measured responses of a path, one row each (strains from the path's start).
struct Rows {
  std::vector<double> p, q, eps_a, eps_v, eps_q, e, breakage;
  [[nodiscard]] std::size_t size() const { return p.size(); }
};

struct Path {
  std::string name;   ///< e.g. "load", "unload", "probe_a"
  std::string source; ///< the record it came from
  Control control = Control::Isotropic;
  double dp = 0, dq = 0; ///< probe direction (unit length), Probe* only
  /// The state at the path's start: p, q, e, breakage, and the largest p of the history
  /// before it (the preconsolidation of an isotropically loaded sample).
  double p0 = 0, q0 = 0, e0 = 0, b0 = 0, p_max_before = 0;
  Rows rows; ///< row 0 is the start (strains 0)
};

/// What to take from a record: the stages (by name) and probes (by name), and a window.
struct Selection {
  std::vector<std::string> stages; ///< main-series stages by stage_name; empty: none
  std::vector<std::string> probes; ///< fan probes by name; empty: none
  double p_min = 0;                ///< rows with p below are left out (start row kept)
  double breakage_stop =
      0; ///< probes: rows after this much further breakage (of all bonds) are left out; 0: all
};

/// Paths of a DEM laboratory record (kind `lab`). Throws InputError (`where` names the input
/// key) for an unknown stage or probe name (listing the record's), a record of another kind,
/// missing datasets or a path with no rows in its window.
std::vector<Path> read_lab_record(const std::string& file, const Selection& sel,
                                  const SourceLocation& where);

/// Paths of an element-test record (kind `element_test`), one per selected stage (by stage
/// index name "stage_<k>" or its type when unique); same errors.
std::vector<Path> read_element_test_record(const std::string& file, const Selection& sel,
                                           const SourceLocation& where);

} // namespace clastic::calibration
