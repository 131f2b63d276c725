// The step loop of one laboratory stage: wall control per protocol, rows, stop criteria
// (lab.hpp, docs/lab-tests.md "Protocols").
#include "clastic/dem/lab.hpp"

#include "clastic/core/error.hpp"
#include "clastic/dem/vtk.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace clastic::dem {

const char* stage_kind_name(StageKind k) {
  switch (k) {
  case StageKind::Oedometer: return "oedometer";
  case StageKind::Isotropic: return "isotropic";
  case StageKind::Probe: return "probe";
  }
  return "?";
}

namespace {

double now_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Face areas from the current box (stress = force / current area).
void follow_box(System& s) {
  const Vec3 L = box_size(s);
  s.walls[XLo].area = s.walls[XHi].area = L.y * L.z;
  s.walls[YLo].area = s.walls[YHi].area = L.x * L.z;
  s.walls[ZLo].area = s.walls[ZHi].area = L.x * L.y;
}

void servo(Wall& w, double target) {
  w.servo = true;
  // A wall cannot pull (walls.hpp): a path that asks for tension holds the target at zero,
  // and the wall then leaves the sample (the paper's path h ends so).
  w.target = std::max(0.0, target);
}

void fixed(Wall& w, double inward_speed) {
  w.servo = false;
  w.velocity = inward_speed * w.normal;
}

/// Ramp from `from` towards `to` by at most `step`.
double ramp(double from, double to, double step) {
  return to > from ? std::min(to, from + step) : std::max(to, from - step);
}

struct Start {
  double sx, sy, sz, ez, ev, eq, broken;
  std::size_t row;
};

/// The first criterion met at the last row, or "" if none.
std::string check_stop(const Stop& st, const LabSeries& r, const Start& s0, const System& s) {
  const std::size_t k = r.rows() - 1;
  auto at = [&](std::size_t c) { return r.col[c][k]; };
  if (std::abs(at(lab_col("eps_1")) - s0.ez) >= st.axial_strain) return "axial_strain";
  if (std::abs(at(lab_col("eps_v")) - s0.ev) >= st.volumetric_strain) return "volumetric_strain";
  if (std::abs(at(lab_col("eps_q")) - s0.eq) >= st.shear_strain) return "shear_strain";
  if (at(lab_col("sigma_1")) >= st.sigma_1) return "sigma_1";
  if (at(lab_col("p")) >= st.p_max) return "p_max";
  if (at(lab_col("p")) <= st.p_min) return "p_min";
  if (std::abs(at(lab_col("q"))) >= st.q_max) return "q_max";
  const double n = double(s.bonds.size()), db = at(lab_col("bonds_broken")) - s0.broken;
  if (n > 0 && std::isfinite(st.breakage_increment)) {
    const double base = st.breakage_count == BreakageCount::Points ? n : n - s0.broken;
    if (base <= 0 || db / base >= st.breakage_increment) return "breakage";
  }
  if (st.wall_contact_lost)
    for (const auto& w : s.wall_states())
      if (w.n_contacts == 0) return "wall_contact";
  return "";
}

} // namespace

StageResult run_stage(Sample& sample, const Stage& st, int stage_index, const LabControl& ctl,
                      LabReference& ref, LabSeries& out) {
  System& s = sample.system;
  if (s.walls.size() != 6)
    throw NumericalError(fmt::format("laboratory stage '{}': the sample has {} walls, not the six "
                                     "of the box (sample.hpp)", st.name, s.walls.size()));
  const double t0 = now_seconds();
  follow_box(s);
  if (out.rows() == 0) lab_measure(sample, ref, stage_index, out);
  const std::size_t r0 = out.rows() - 1;
  auto last = [&](const char* name) { return out[name].back(); };
  const double sx0 = 0.5 * (out.sigma_wall[6 * r0 + XLo] + out.sigma_wall[6 * r0 + XHi]);
  const double sy0 = 0.5 * (out.sigma_wall[6 * r0 + YLo] + out.sigma_wall[6 * r0 + YHi]);
  const double sz0 = last("sigma_1");
  const Start s0{sx0, sy0, sz0, last("eps_1"), last("eps_v"), last("eps_q"),
                 last("bonds_broken"), r0};
  const Vec3 L0 = box_size(s);

  // Direction of a probe in (p, q), unit length: ds1/dt = a1, ds3/dt = a3 per unit path length.
  const double len = std::hypot(st.dp, st.dq);
  const double dp = len > 0 ? st.dp / len : 0.0, dq = len > 0 ? st.dq / len : 0.0;
  const double a1 = dp + 2.0 / 3.0 * dq, a3 = dp - 1.0 / 3.0 * dq;
  bool strain_driven = st.kind == StageKind::Oedometer;
  if (st.kind == StageKind::Probe)
    strain_driven = st.control == ProbeControl::Strain || (st.control == ProbeControl::Auto && a1 > 0);
  if (st.kind == StageKind::Probe && strain_driven && !(a1 > 0))
    throw NumericalError(fmt::format("probe '{}': strain control needs sigma_1 to rise along the "
                                     "path (dp + 2/3 dq > 0)", st.name));
  // Isotropic target: the pressure, or the largest pressure so far over the OCR.
  const double P = st.ocr > 0 ? ref.max_p / st.ocr : st.pressure;

  // Wall set-up of the protocol.
  if (st.kind == StageKind::Oedometer) {
    for (int k = 0; k < 6; ++k) fixed(s.walls[std::size_t(k)], 0.0);
    fixed(s.walls[ZHi], st.strain_rate * L0.z);
  } else if (strain_driven) {
    fixed(s.walls[ZLo], 0.5 * st.strain_rate * L0.z);
    fixed(s.walls[ZHi], 0.5 * st.strain_rate * L0.z);
  }

  StageResult res;
  res.name = st.name;
  res.first_row = r0;
  const double time0 = s.time();
  std::array<double, 3> target{sx0, sy0, sz0};
  const long every = std::max(1L, ctl.measure_every);
  for (long k = 1;; ++k) {
    follow_box(s);
    const double dt = s.dt();
    if (st.kind == StageKind::Isotropic) {
      for (int a = 0; a < 3; ++a) target[std::size_t(a)] = ramp(target[std::size_t(a)], P, st.rate * dt);
      for (int w = 0; w < 6; ++w) servo(s.walls[std::size_t(w)], target[std::size_t(w / 2)]);
    } else if (st.kind == StageKind::Probe) {
      if (strain_driven) {
        // Lateral target from the measured axial stress, so that the path holds:
        // s3 - s3_0 = (s1 - s1_0) a3 / a1.
        const auto& ws = s.wall_states();
        const double s1 = 0.5 * (ws[ZLo].stress + ws[ZHi].stress);
        const double d3 = (s1 - sz0) * a3 / a1;
        for (int w = XLo; w <= YHi; ++w) servo(s.walls[std::size_t(w)], (w < YLo ? sx0 : sy0) + d3);
      } else {
        const double t = st.rate * (s.time() - time0 + dt);
        for (int w = 0; w < 6; ++w) {
          const double base = w < YLo ? sx0 : (w < ZLo ? sy0 : sz0);
          servo(s.walls[std::size_t(w)], base + t * (w < ZLo ? a3 : a1));
        }
      }
    }
    s.step();
    const bool at_limit = k >= st.stop.max_steps;
    if (k % every != 0 && !at_limit) continue;
    lab_measure(sample, ref, stage_index, out);
    if (ref.snapshots && ctl.snapshot_every > 0 && (out.rows() - 1) % std::size_t(ctl.snapshot_every) == 0)
      ref.snapshots->add(s);
    const double p = last("p");
    if (!std::isfinite(p) || !std::isfinite(last("q")))
      throw NumericalError(fmt::format("stage '{}': the wall stresses are not finite at step {}",
                                       st.name, s.step_count()));
    ref.max_p = std::max(ref.max_p, p);
    std::string why = check_stop(st.stop, out, s0, s);
    if (why.empty() && st.kind == StageKind::Isotropic) {
      // Held at the target: every axis within the tolerance and the sample in equilibrium.
      bool ok = last("unbalanced") < st.unbalanced;
      for (int a = 0; a < 3 && ok; ++a) {
        const double sa = 0.5 * (out.sigma_wall[out.sigma_wall.size() - 6 + std::size_t(2 * a)] +
                                 out.sigma_wall[out.sigma_wall.size() - 5 + std::size_t(2 * a)]);
        ok = target[std::size_t(a)] == P && std::abs(sa / P - 1.0) < st.tolerance;
      }
      if (ok) why = "target";
    }
    if (why.empty() && at_limit) why = "max_steps";
    if (!why.empty()) {
      res.stop_reason = why;
      res.steps = k;
      break;
    }
  }
  // Leave every wall at rest: the next stage sets its own control.
  for (Wall& w : s.walls) {
    w.velocity = {};
    w.servo = false;
  }
  res.last_row = out.rows() - 1;
  res.wall_seconds = now_seconds() - t0;
  return res;
}

} // namespace clastic::dem
