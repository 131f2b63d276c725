// The declared tables of `clastic lab` input files and their reading (lab_input.hpp;
// docs/lab-tests.md "Input"). Relations between keys are checked here with file:line.
#include "clastic/dem/lab/lab_input.hpp"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <set>

namespace clastic::dem {

namespace {

const std::vector<std::string> kStageTypes{"oedometer", "isotropic", "probe", "fan"};

const ParamTable& sample_table() {
  static const ParamTable t(
      "sample (lab)",
      "Where the laboratory sample comes from: `file`, a prepared sample (`clastic prepare`), or "
      "grains on an nx x ny x nz grid inside the six walls, apart (spacing > 1), packed by the "
      "first isotropic stage (a quick start for tests; not the paper's preparation).",
      {
          text("file", "",
               "prepared sample file; empty: a grid sample from `grain` and "
               "`bond_strength`"),
          integer("nx", 3, 1, 100, "grid sample: grains along x"),
          integer("ny", 3, 1, 100, "grid sample: grains along y"),
          integer("nz", 3, 1, 100, "grid sample: grains along z"),
          real("spacing", "-", 1.05, 1.0, 10.0, "grid sample: centre spacing / grain diameter D"),
          real("damping", "-", 0.7, 0.0, 1.0,
               "local damping alpha (PFC); with `file`: replaces the sample's if given", false,
               true),
          real("dt_safety", "-", 0.8, 0.0, 1.0,
               "time step / critical time step; with `file`: replaces the sample's if given", true,
               false),
      });
  return t;
}

const ParamTable& lab_table() {
  static const ParamTable t =
      ParamTable(
          "lab",
          "Walls of the box (z axial, x and y lateral), servo v = -G (sigma - target), "
          "G = alpha A / (kn N_c dt) (walls.hpp), record cadence, threads of a probe fan.",
          {
              positive("wall_kn", "N/m", 4e7, "wall normal stiffness"),
              real("wall_ks", "N/m", 0.0, 0.0, 1e30, "wall shear stiffness"),
              real("wall_friction", "-", 0.0, 0.0, 10.0,
                   "wall friction (0: smooth walls; the Love-Weber wall term then is exact)"),
              real("servo_alpha", "-", 0.5, 0.0, 1.0, "servo relaxation factor", true, false),
              positive("servo_v_max", "m/s", 1.0, "servo velocity cap"),
              integer("measure_every", 50, 1, 100000000,
                      "time steps between rows of the record (stop criteria are checked there)"),
              integer("threads", 0, 0, 4096,
                      "OpenMP threads over the probes of a fan (0: default)"),
              integer("snapshot_every", 0, 0, 100000000,
                      "rows between ParaView snapshots (0: none); folder: clastic lab --snapshots"),
              integer("checkpoint_every", 0, 0, 1000000000000L,
                      "checkpoint at time steps that are multiples of this (0: off); file: clastic "
                      "lab --checkpoint, default <record>.ckpt; continue with --resume"),
              real("checkpoint_minutes", "min", 0.0, 0.0, 1e6,
                   "checkpoint after this many wall-clock minutes since the last one (0: off)"),
          })
          .renamed("wall_kt", "wall_ks")
          .renamed("wall_mu", "wall_friction");
  return t;
}

const ParamTable& stop_table() {
  const double inf = kNoLimit;
  static const ParamTable t(
      "stages[].stop",
      "Stop criteria of a stage, first met wins (strains and breakage counted from the stage's "
      "start; stresses from the walls). Checked at every row of the record.",
      {
          real("axial_strain", "-", inf, 0.0, inf, "absolute change of eps_1 (natural strain)",
               true),
          real("volumetric_strain", "-", inf, 0.0, inf, "absolute change of eps_v", true),
          real("shear_strain", "-", inf, 0.0, inf, "absolute change of eps_q", true),
          real("sigma_1", "Pa", inf, 0.0, inf, "axial wall stress reaches", true),
          real("p_max", "Pa", inf, 0.0, inf, "mean wall stress reaches", true),
          real("p_min", "Pa", -inf, -inf, inf, "mean wall stress falls to"),
          real("q_max", "Pa", inf, 0.0, inf, "absolute q reaches", true),
          real("breakage_increment", "-", inf, 0.0, inf,
               "further breakage, counted as breakage_count says", true),
          choice("breakage_count", {"points", "intact"}, "points",
                 "points: (B - B0) / N_bonds; intact: (B - B0) / (N_bonds - B0)"),
          boolean("wall_contact_lost", false, "stop when a wall has no contact with the sample"),
          integer("max_steps", 10000000, 1, 1000000000000L, "safety net: steps of the stage"),
      });
  return t;
}

ParamSpec type_spec() {
  return choice("type", kStageTypes, std::nullopt, "the protocol of this stage");
}

const ParamTable& oedometer_table() {
  static const ParamTable t(
      "stages[] (oedometer)",
      "1D compression: lateral walls and the bottom fixed, the top wall moves down at "
      "strain_rate x the stage's initial height.",
      {type_spec(), text("name", "", "label"),
       positive("strain_rate", "1/s", 10.0, "axial strain rate")});
  return t;
}

const ParamTable& isotropic_table() {
  static const ParamTable t(
      "stages[] (isotropic)",
      "Six servo walls, each axis's target ramped at `rate` from its stress to `pressure` (or "
      "to the largest p so far / `ocr`), then held until every axis is within `tolerance` and "
      "the unbalanced force ratio below `unbalanced` (stop reason `target`).",
      {type_spec(), text("name", "", "label"),
       positive("pressure", "Pa", 0.0, "target pressure (or give ocr)"),
       real("ocr", "-", 0.0, 1.0, 1e6, "target = largest p so far / ocr (unloading)"),
       positive("rate", "Pa/s", 1e10, "ramp rate of the targets"),
       real("tolerance", "-", 0.01, 0.0, 1.0, "hold: relative error of every axis stress below",
            true),
       real("unbalanced", "-", 0.01, 0.0, 1e3, "hold: unbalanced force ratio below", true)});
  return t;
}

std::vector<ParamSpec> probe_specs(bool with_direction) {
  std::vector<ParamSpec> v{type_spec(), text("name", "", "label")};
  if (with_direction) {
    v.push_back(real("dp", "-", std::nullopt, -1e30, 1e30, "direction in (p, q): dp"));
    v.push_back(real("dq", "-", std::nullopt, -1e30, 1e30, "direction in (p, q): dq"));
  }
  v.push_back(choice("control", {"auto", "stress", "strain"}, "auto",
                     "stress: six servo walls on ramped targets; strain: axial walls at "
                     "strain_rate, lateral target from the measured sigma_1; auto: strain "
                     "where sigma_1 rises (dp + 2/3 dq > 0), else stress"));
  v.push_back(positive("rate", "Pa/s", 1e10, "stress control: path length in (p, q) per second"));
  v.push_back(positive("strain_rate", "1/s", 10.0, "strain control: axial strain rate"));
  return v;
}

const ParamTable& probe_table() {
  static const ParamTable t("stages[] (probe)",
                            "A straight stress path from the stage's start along (dp, dq): "
                            "dq/dp = k is (1, k), constant p (0, 1), constant sigma_3 (1, 3), "
                            "unloading (-1, -k).",
                            probe_specs(true));
  return t;
}

const ParamTable& fan_table() {
  static const ParamTable t("stages[] (fan)",
                            "Probes from one state (the last stage): each in `probes` branches "
                            "from a copy of it; threads and MPI ranks share them. Must be last.",
                            probe_specs(false));
  return t;
}

const ParamTable& fan_probe_table() {
  static const ParamTable t(
      "stages[].probes[]", "One probe of a fan: its name and direction in (p, q).",
      {text("name", std::nullopt, "label, unique in the fan (a group name of the record)"),
       real("dp", "-", std::nullopt, -1e30, 1e30, "direction in (p, q): dp"),
       real("dq", "-", std::nullopt, -1e30, 1e30, "direction in (p, q): dq"),
       choice("control", {"fan", "auto", "stress", "strain"}, "fan",
              "fan: the fan's control; else as for a probe")});
  return t;
}

Stop read_stop(const Section& item, std::vector<ParamValues>& values, bool need_criterion) {
  Stop st;
  if (!item.has("stop")) {
    if (need_criterion)
      item.fail("stop", "", "missing", "a stop mapping with at least one criterion");
    return st;
  }
  const auto v = item.child("stop").read(stop_table());
  values.push_back(v);
  st.axial_strain = v.real("axial_strain");
  st.volumetric_strain = v.real("volumetric_strain");
  st.shear_strain = v.real("shear_strain");
  st.sigma_1 = v.real("sigma_1");
  st.p_max = v.real("p_max");
  st.p_min = v.real("p_min");
  st.q_max = v.real("q_max");
  st.breakage_increment = v.real("breakage_increment");
  st.breakage_count =
      v.text("breakage_count") == "intact" ? BreakageCount::Intact : BreakageCount::Points;
  st.wall_contact_lost = v.boolean("wall_contact_lost");
  st.max_steps = v.integer("max_steps");
  v.require(!v.given("breakage_count") || v.given("breakage_increment"), "breakage_count",
            "given without breakage_increment", "breakage_increment as well");
  if (need_criterion) {
    bool any = false;
    for (const char* k : {"axial_strain", "volumetric_strain", "shear_strain", "sigma_1", "p_max",
                          "p_min", "q_max", "breakage_increment", "wall_contact_lost"})
      any = any || v.given(k);
    v.require(any, "max_steps", "no stop criterion besides the safety net",
              "at least one of axial_strain, volumetric_strain, shear_strain, sigma_1, p_max, "
              "p_min, q_max, breakage_increment, wall_contact_lost");
  }
  return st;
}

ProbeControl control_of(const std::string& c) {
  return c == "stress" ? ProbeControl::Stress
                       : (c == "strain" ? ProbeControl::Strain : ProbeControl::Auto);
}

/// Direction (dp, dq) and control: a zero direction, or strain control on a path where
/// sigma_1 does not rise, is an input error at the key.
void check_direction(const ParamValues& v, const std::string& where_key, double dp, double dq,
                     ProbeControl c) {
  v.require(std::hypot(dp, dq) > 0, "dq", "(dp, dq) = (0, 0) is no direction",
            "a non-zero (dp, dq)");
  v.require(c != ProbeControl::Strain || dp + 2.0 / 3.0 * dq > 0, where_key,
            fmt::format("strain control with dp + 2/3 dq = {:g}: sigma_1 would not rise",
                        dp + 2.0 / 3.0 * dq),
            "control: stress (or auto) for this direction");
}

std::string stage_label(const ParamValues& v, std::size_t index) {
  const std::string& n = v.text("name");
  return n.empty() ? fmt::format("{}{}", v.text("type"), index) : n;
}

} // namespace

std::vector<const ParamTable*> lab_param_tables() {
  return {&sample_table(),    &lab_table(),   &stop_table(), &oedometer_table(),
          &isotropic_table(), &probe_table(), &fan_table(),  &fan_probe_table()};
}

LabSetup read_lab_setup(const InputFile& input) {
  const Section root = input.root();
  root.only_keys({"sample", "grain", "bond_strength", "lab", "stages"});
  LabSetup out;
  const Section ssec = root.child("sample");
  const auto sv = ssec.read(sample_table());
  out.values.push_back(sv);
  out.sample_file = sv.text("file");
  if (!out.sample_file.empty()) {
    // damping and dt_safety may stand beside a file: they then replace the sample's (so that
    // one packed state can be run with other integration settings; lab_sample()).
    for (const char* k : {"nx", "ny", "nz", "spacing"})
      sv.require(!sv.given(k), k, "a grid key beside a sample file", "file or the grid keys");
    if (root.has("grain"))
      root.fail("grain", "<mapping>", "a prepared sample carries its grains",
                "no grain section with sample.file");
    // A bond_strength section beside the file redraws the sample's strengths (lab_sample()).
    if (root.has("bond_strength")) {
      const Section bsec = root.child("bond_strength");
      out.strength_override = bond_strength_spec_from(bsec);
      out.values.push_back(bsec.read(bond_strength_param_table(), {"factors"}));
    }
    // A relative path: the working directory first, then beside the input file.
    std::filesystem::path f(out.sample_file);
    if (f.is_relative() && !std::filesystem::exists(f))
      f = std::filesystem::path(input.name()).parent_path() / f;
    if (!std::filesystem::exists(f))
      throw InputError(sv.where("file"), sv.key_path("file"), out.sample_file,
                       "file not found (looked in the working directory and beside the input)",
                       "a sample written by `clastic prepare`");
    out.sample_file = f.string();
  } else {
    const auto gv = root.child("grain").read(grain_param_table());
    out.values.push_back(gv);
    out.grid.grain = grain_spec_from(gv);
    out.grid.seed = static_cast<std::uint64_t>(gv.integer("seed"));
    const Section bsec = root.child("bond_strength");
    out.grid.bonds = bond_strength_spec_from(bsec);
    out.values.push_back(bsec.read(bond_strength_param_table(), {"factors"}));
    out.grid.n = {int(sv.integer("nx")), int(sv.integer("ny")), int(sv.integer("nz"))};
    out.grid.spacing = sv.real("spacing");
    out.grid.damping = sv.real("damping");
    out.grid.dt_safety = sv.real("dt_safety");
  }

  ParamValues lv = root.has("lab") ? root.child("lab").read(lab_table()) : lab_table().defaults();
  out.values.push_back(lv);
  LabWalls& w = out.control.walls;
  w.kn = lv.real("wall_kn");
  w.ks = lv.real("wall_ks");
  w.friction = lv.real("wall_friction");
  lv.require(!(w.friction > 0) || w.ks > 0, "wall_friction", "friction needs a shear stiffness",
             "wall_ks > 0");
  w.alpha = lv.real("servo_alpha");
  w.v_max = lv.real("servo_v_max");
  out.control.measure_every = lv.integer("measure_every");
  out.threads = int(lv.integer("threads"));
  out.control.snapshot_every = lv.integer("snapshot_every");
  out.checkpoint_every = lv.integer("checkpoint_every");
  out.checkpoint_minutes = lv.real("checkpoint_minutes");

  const Section list = root.child("stages");
  if (!list.is_sequence()) list.fail("stages", "<mapping>", "not a list", "a list of stages");
  const auto items = list.items();
  if (items.empty()) list.fail("stages", "[]", "no stages", "at least one stage");
  for (std::size_t i = 0; i < items.size(); ++i) {
    const Section& it = items[i];
    if (!it.is_map())
      it.fail("type", it.scalar(), "a stage is not a mapping", "type: ... and keys");
    if (!it.has("type")) it.fail("type", "", "missing", "one of: oedometer, isotropic, probe, fan");
    const std::string type = it.child("type").scalar();
    Stage st;
    if (type == "oedometer") {
      const auto v = it.read(oedometer_table(), {"stop"});
      out.values.push_back(v);
      st.kind = StageKind::Oedometer;
      st.name = stage_label(v, i);
      st.strain_rate = v.real("strain_rate");
      st.stop = read_stop(it, out.values, true);
    } else if (type == "isotropic") {
      const auto v = it.read(isotropic_table(), {"stop"});
      out.values.push_back(v);
      st.kind = StageKind::Isotropic;
      st.name = stage_label(v, i);
      v.require(v.given("pressure") != v.given("ocr"), "pressure",
                v.given("pressure") ? "given with ocr" : "neither pressure nor ocr given",
                "exactly one of pressure, ocr");
      st.pressure = v.real("pressure");
      st.ocr = v.real("ocr");
      st.rate = v.real("rate");
      st.tolerance = v.real("tolerance");
      st.unbalanced = v.real("unbalanced");
      st.stop = read_stop(it, out.values, false);
    } else if (type == "probe" || type == "fan") {
      const bool fan = type == "fan";
      const auto v = it.read(fan ? fan_table() : probe_table(),
                             fan ? std::vector<std::string>{"stop", "probes"}
                                 : std::vector<std::string>{"stop"});
      out.values.push_back(v);
      st.kind = StageKind::Probe;
      st.name = stage_label(v, i);
      st.control = control_of(v.text("control"));
      st.rate = v.real("rate");
      st.strain_rate = v.real("strain_rate");
      st.stop = read_stop(it, out.values, true);
      if (!fan) {
        st.dp = v.real("dp");
        st.dq = v.real("dq");
        check_direction(v, "control", st.dp, st.dq, st.control);
      } else {
        if (i + 1 != items.size())
          it.fail("type", "fan", "a fan is not the last stage", "the fan as the last stage");
        const Section ps = it.child("probes");
        if (!ps.is_sequence() || ps.items().empty())
          it.fail("probes", ps.scalar(), "no probes", "a list of {name, dp, dq}");
        std::set<std::string> names;
        for (const Section& p : ps.items()) {
          const auto pv = p.read(fan_probe_table());
          out.values.push_back(pv);
          Stage pr = st;
          pr.name = pv.text("name");
          pv.require(!pr.name.empty() && pr.name.find('/') == std::string::npos, "name",
                     "empty or with '/'", "a plain label");
          pv.require(names.insert(pr.name).second, "name", "repeated in the fan",
                     "a name unique in the fan");
          pr.dp = pv.real("dp");
          pr.dq = pv.real("dq");
          if (pv.text("control") != "fan") pr.control = control_of(pv.text("control"));
          check_direction(pv, "control", pr.dp, pr.dq, pr.control);
          out.fan.push_back(pr);
        }
        out.fan_name = st.name;
        continue;
      }
    } else {
      it.fail("type", type, "unknown stage type", "one of: oedometer, isotropic, probe, fan");
    }
    out.stages.push_back(st);
  }
  return out;
}

} // namespace clastic::dem
