// The step loop of one laboratory stage: wall control per protocol, rows, stop criteria
// (lab.hpp, docs/lab-tests.md "Protocols").
#include "clastic/dem/lab/lab.hpp"

#include "clastic/core/error.hpp"
#include "clastic/dem/io/vtk.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

namespace clastic::dem {

const char* stage_kind_name(StageKind k) {
  switch (k) {
  case StageKind::Oedometer:
    return "oedometer";
  case StageKind::Isotropic:
    return "isotropic";
  case StageKind::Probe:
    return "probe";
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

/// How far the stage has come towards each of its stop criteria, the largest (for the ETA):
/// changes over their limits, the isotropic ramp as (p - p0) / (P - p0), steps over max_steps.
double stage_fraction(const Stage& st, const LabSeries& r, const Start& s0, long k, double P,
                      std::size_t n_bonds) {
  const std::size_t i = r.rows() - 1;
  auto at = [&](std::size_t c, std::size_t row) { return r.col[c][row]; };
  const Stop& sp = st.stop;
  double f = double(k) / double(std::max(1L, sp.max_steps));
  auto rise = [&](double now, double from, double limit) {
    if (std::isfinite(limit) && limit != from) f = std::max(f, (now - from) / (limit - from));
  };
  rise(std::abs(at(lab_col("eps_1"), i) - s0.ez), 0, sp.axial_strain);
  rise(std::abs(at(lab_col("eps_v"), i) - s0.ev), 0, sp.volumetric_strain);
  rise(std::abs(at(lab_col("eps_q"), i) - s0.eq), 0, sp.shear_strain);
  rise(at(lab_col("sigma_1"), i), s0.sz, sp.sigma_1);
  const double p = at(lab_col("p"), i), p0 = at(lab_col("p"), s0.row);
  if (sp.p_max > p0) rise(p, p0, sp.p_max);
  if (sp.p_min < p0) rise(p, p0, sp.p_min);
  rise(std::abs(at(lab_col("q"), i)), std::abs(at(lab_col("q"), s0.row)), sp.q_max);
  if (std::isfinite(sp.breakage_increment) && n_bonds > 0) {
    const double base =
        sp.breakage_count == BreakageCount::Points ? double(n_bonds) : double(n_bonds) - s0.broken;
    if (base > 0)
      rise((at(lab_col("bonds_broken"), i) - s0.broken) / base, 0, sp.breakage_increment);
  }
  if (st.kind == StageKind::Isotropic) rise(p, p0, P);
  return std::clamp(f, 0.0, 1.0);
}

} // namespace

StageResult run_stage(Sample& sample, const Stage& st, int stage_index, const LabControl& ctl,
                      LabReference& ref, LabSeries& out) {
  StageCursor cursor;
  StageResult res;
  (void)run_stage(sample, st, stage_index, ctl, ref, out, cursor, {}, res);
  return res;
}

bool run_stage(Sample& sample, const Stage& st, int stage_index, const LabControl& ctl,
               LabReference& ref, LabSeries& out, StageCursor& cur, const StageHooks& hooks,
               StageResult& res) {
  System& s = sample.system;
  if (s.walls.size() != 6)
    throw NumericalError(fmt::format("laboratory stage '{}': the sample has {} walls, not the six "
                                     "of the box (sample.hpp)",
                                     st.name, s.walls.size()));
  const double t0 = now_seconds(), seconds_before = cur.seconds;
  auto last = [&](const char* name) { return out[name].back(); };

  // Direction of a probe in (p, q), unit length: ds1/dt = a1, ds3/dt = a3 per unit path length.
  const double len = std::hypot(st.dp, st.dq);
  const double dp = len > 0 ? st.dp / len : 0.0, dq = len > 0 ? st.dq / len : 0.0;
  const double a1 = dp + 2.0 / 3.0 * dq, a3 = dp - 1.0 / 3.0 * dq;
  bool strain_driven = st.kind == StageKind::Oedometer;
  if (st.kind == StageKind::Probe)
    strain_driven =
        st.control == ProbeControl::Strain || (st.control == ProbeControl::Auto && a1 > 0);
  if (st.kind == StageKind::Probe && strain_driven && !(a1 > 0))
    throw NumericalError(fmt::format("probe '{}': strain control needs sigma_1 to rise along the "
                                     "path (dp + 2/3 dq > 0)",
                                     st.name));

  if (!cur.begun) {
    // The start of the stage: its reference state and the wall set-up of its protocol. A
    // resumed stage has both already (the cursor and the walls of the restored System).
    follow_box(s);
    if (out.rows() == 0) lab_measure(sample, ref, stage_index, out);
    const std::size_t r0 = out.rows() - 1;
    cur.begun = true;
    cur.k = 0;
    cur.sx0 = 0.5 * (out.sigma_wall[6 * r0 + XLo] + out.sigma_wall[6 * r0 + XHi]);
    cur.sy0 = 0.5 * (out.sigma_wall[6 * r0 + YLo] + out.sigma_wall[6 * r0 + YHi]);
    cur.sz0 = last("sigma_1");
    cur.ez0 = last("eps_1");
    cur.ev0 = last("eps_v");
    cur.eq0 = last("eps_q");
    cur.broken0 = last("bonds_broken");
    cur.row0 = r0;
    cur.length0 = box_size(s);
    cur.time0 = s.time();
    // Isotropic target: the pressure, or the largest pressure so far over the OCR.
    cur.target_p = st.ocr > 0 ? ref.max_p / st.ocr : st.pressure;
    cur.target = {cur.sx0, cur.sy0, cur.sz0};
    const Vec3 L0 = cur.length0;
    if (st.kind == StageKind::Oedometer) {
      for (int k = 0; k < 6; ++k)
        fixed(s.walls[std::size_t(k)], 0.0);
      fixed(s.walls[ZHi], st.strain_rate * L0.z);
    } else if (strain_driven) {
      fixed(s.walls[ZLo], 0.5 * st.strain_rate * L0.z);
      fixed(s.walls[ZHi], 0.5 * st.strain_rate * L0.z);
    }
  }
  const Start s0{cur.sx0, cur.sy0, cur.sz0,     cur.ez0,
                 cur.ev0, cur.eq0, cur.broken0, std::size_t(cur.row0)};
  const double sx0 = cur.sx0, sy0 = cur.sy0, sz0 = cur.sz0, P = cur.target_p;
  const double time0 = cur.time0;
  std::array<double, 3>& target = cur.target;

  res = StageResult{};
  res.name = st.name;
  res.first_row = s0.row;
  const long every = std::max(1L, ctl.measure_every);
  for (long k = cur.k + 1;; ++k) {
    follow_box(s);
    const double dt = s.dt();
    if (st.kind == StageKind::Isotropic) {
      for (int a = 0; a < 3; ++a)
        target[std::size_t(a)] = ramp(target[std::size_t(a)], P, st.rate * dt);
      for (int w = 0; w < 6; ++w)
        servo(s.walls[std::size_t(w)], target[std::size_t(w / 2)]);
    } else if (st.kind == StageKind::Probe) {
      if (strain_driven) {
        // Lateral target from the measured axial stress, so that the path holds:
        // s3 - s3_0 = (s1 - s1_0) a3 / a1.
        const auto& ws = s.wall_states();
        const double s1 = 0.5 * (ws[ZLo].stress + ws[ZHi].stress);
        const double d3 = (s1 - sz0) * a3 / a1;
        for (int w = XLo; w <= YHi; ++w)
          servo(s.walls[std::size_t(w)], (w < YLo ? sx0 : sy0) + d3);
      } else {
        const double t = st.rate * (s.time() - time0 + dt);
        for (int w = 0; w < 6; ++w) {
          const double base = w < YLo ? sx0 : (w < ZLo ? sy0 : sz0);
          servo(s.walls[std::size_t(w)], base + t * (w < ZLo ? a3 : a1));
        }
      }
    }
    s.step();
    cur.k = k;
    const bool at_limit = k >= st.stop.max_steps;
    if (k % every == 0 || at_limit) {
      lab_measure(sample, ref, stage_index, out);
      if (ref.snapshots && ctl.snapshot_every > 0 &&
          (out.rows() - 1) % std::size_t(ctl.snapshot_every) == 0)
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
      if (hooks.progress) hooks.progress(stage_fraction(st, out, s0, k, P, s.bonds.size()));
    }
    if (hooks.after_step) {
      cur.seconds = seconds_before + (now_seconds() - t0);
      if (!hooks.after_step(cur)) return false;
    }
  }
  // Leave every wall at rest: the next stage sets its own control.
  for (Wall& w : s.walls) {
    w.velocity = {};
    w.servo = false;
  }
  res.last_row = out.rows() - 1;
  cur.seconds = seconds_before + (now_seconds() - t0);
  res.wall_seconds = cur.seconds;
  return true;
}

} // namespace clastic::dem
