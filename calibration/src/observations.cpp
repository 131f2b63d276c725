// Reading laboratory paths from DEM and element-test records (observations.hpp).
#include "clastic/calibration/observations.hpp"

#include "clastic/core/error.hpp"
#include "clastic/core/record.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace clastic::calibration {

const char* control_name(Control c) {
  switch (c) {
  case Control::Isotropic:
    return "isotropic";
  case Control::Oedometric:
    return "oedometric";
  case Control::ProbeStress:
    return "probe_stress";
  case Control::ProbeStrain:
    return "probe_strain";
  }
  return "?";
}

namespace {

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v)
    s += (s.empty() ? "" : ", ") + x;
  return s.empty() ? "(none)" : s;
}

[[noreturn]] void bad(const SourceLocation& where, const std::string& key, const std::string& value,
                      const std::string& problem, const std::string& allowed) {
  throw InputError(where, key, value, problem, allowed);
}

void check_kind(const RecordReader& r, const std::string& file, const std::string& kind,
                const SourceLocation& where) {
  const std::string k = r.attribute("/", "kind");
  if (k != kind)
    bad(where, "record", file, "a record of kind '" + k + "'", "a record of kind '" + kind + "'");
}

void check_exists(const std::string& file, const SourceLocation& where) {
  if (!std::filesystem::exists(file)) bad(where, "record", file, "no such file", "an HDF5 record");
}

std::vector<double> need(const RecordReader& r, const std::string& path, const std::string& file,
                         const SourceLocation& where) {
  if (!r.has(path)) bad(where, "record", file, "has no dataset " + path, "a complete record");
  return r.reals(path);
}

/// A record's columns of one series group, as Rows (strains from the run's start): the lab's
/// axial eps_1 and e_macro, or the element test's eps_a and e; breakage may be absent (zeros).
Rows columns(const RecordReader& r, const std::string& group, const char* axial,
             const char* void_ratio, bool breakage_required, const std::string& file,
             const SourceLocation& where) {
  Rows c;
  c.p = need(r, group + "p", file, where);
  c.q = need(r, group + "q", file, where);
  c.eps_a = need(r, group + axial, file, where);
  c.eps_v = need(r, group + "eps_v", file, where);
  c.eps_q = need(r, group + "eps_q", file, where);
  c.e = need(r, group + void_ratio, file, where);
  c.breakage = breakage_required || r.has(group + "breakage")
                   ? need(r, group + "breakage", file, where)
                   : std::vector<double>(c.p.size(), 0.0);
  return c;
}

/// Rows [first, last] of the columns, strains made relative to the first row, rows below p_min
/// (after the first) dropped, and (b_stop > 0) rows after that much further breakage.
Rows slice(const Rows& c, std::size_t first, std::size_t last, const Selection& sel,
           double b_stop) {
  Rows r;
  for (std::size_t i = first; i <= last && i < c.p.size(); ++i) {
    if (i > first && c.p[i] < sel.p_min) continue;
    if (i > first && b_stop > 0 && c.breakage[i] - c.breakage[first] > b_stop) break;
    r.p.push_back(c.p[i]);
    r.q.push_back(c.q[i]);
    r.eps_a.push_back(c.eps_a[i] - c.eps_a[first]);
    r.eps_v.push_back(c.eps_v[i] - c.eps_v[first]);
    r.eps_q.push_back(c.eps_q[i] - c.eps_q[first]);
    r.e.push_back(c.e[i]);
    r.breakage.push_back(c.breakage[i]);
  }
  return r;
}

void start_state(Path& path, double p_max_before) {
  path.p0 = path.rows.p.front();
  path.q0 = path.rows.q.front();
  path.e0 = path.rows.e.front();
  path.b0 = path.rows.breakage.front();
  path.p_max_before = std::max(p_max_before, path.p0);
}

void check_rows(const Path& path, const SourceLocation& where) {
  if (path.rows.size() < 2)
    bad(where, "data", path.name, "no rows in the window (p_min, breakage_stop)",
        "a path with at least one row after its start");
}

} // namespace

std::vector<Path> read_lab_record(const std::string& file, const Selection& sel,
                                  const SourceLocation& where) {
  check_exists(file, where);
  const RecordReader r(file);
  check_kind(r, file, "lab", where);
  // z is the axial axis (sigma_1 = s_z): eps_1 is the element test's eps_a.
  const Rows main = columns(r, "series/", "eps_1", "e_macro", true, file, where);
  const std::vector<double>& p = main.p;
  std::vector<Path> out;
  // Stages: names, types and row ranges.
  std::vector<std::string> stage_names, stage_types;
  std::vector<std::int64_t> first, last;
  if (!sel.stages.empty()) {
    (void)need(r, "stages/first_row", file, where); // present, or a message naming the file
    (void)need(r, "stages/last_row", file, where);
    first = r.integers("stages/first_row");
    last = r.integers("stages/last_row");
    stage_names = r.strings("stages/stage_name");
    stage_types = r.strings("stages/stage_type");
  }
  for (const auto& want : sel.stages) {
    const auto it = std::find(stage_names.begin(), stage_names.end(), want);
    if (it == stage_names.end())
      bad(where, "stages", want, "no such stage in " + file, "one of: " + joined(stage_names));
    const auto k = static_cast<std::size_t>(it - stage_names.begin());
    const auto f = static_cast<std::size_t>(first[k]), l = static_cast<std::size_t>(last[k]);
    Path path;
    path.name = want;
    path.source = file;
    const std::string& type = stage_types[k];
    if (type == "isotropic")
      path.control = Control::Isotropic;
    else if (type == "oedometer")
      path.control = Control::Oedometric;
    else
      bad(where, "stages", want, "a stage of type '" + type + "' (probes: give them as probes)",
          "isotropic or oedometer stages");
    // The stage's first row is the previous stage's end state: start there.
    const std::size_t from = f > 0 ? f - 1 : 0;
    path.rows = slice(main, from, l, sel, 0.0);
    check_rows(path, where);
    double pmax = 0;
    for (std::size_t i = 0; i <= from; ++i)
      pmax = std::max(pmax, p[i]);
    start_state(path, pmax);
    out.push_back(std::move(path));
  }
  if (!sel.probes.empty()) {
    const auto have = r.has("probes") ? r.list("probes") : std::vector<std::string>{};
    double pmax = 0;
    for (double x : p)
      pmax = std::max(pmax, x);
    for (const auto& want : sel.probes) {
      if (std::find(have.begin(), have.end(), want) == have.end())
        bad(where, "probes", want, "no such probe in " + file, "one of: " + joined(have));
      const Rows pr =
          columns(r, "probes/" + want + "/series/", "eps_1", "e_macro", true, file, where);
      Path path;
      path.name = want;
      path.source = file;
      const double dp = r.real_attribute("/probes/" + want, "dp");
      const double dq = r.real_attribute("/probes/" + want, "dq");
      const double len = std::hypot(dp, dq);
      path.dp = dp / len;
      path.dq = dq / len;
      const std::string control = r.attribute("/probes/" + want, "control");
      path.control = control == "strain" ? Control::ProbeStrain : Control::ProbeStress;
      path.rows = slice(pr, 0, pr.p.size() - 1, sel, sel.breakage_stop);
      check_rows(path, where);
      start_state(path, pmax);
      out.push_back(std::move(path));
    }
  }
  return out;
}

std::vector<Path> read_element_test_record(const std::string& file, const Selection& sel,
                                           const SourceLocation& where) {
  check_exists(file, where);
  const RecordReader r(file);
  check_kind(r, file, "element_test", where);
  const Rows all = columns(r, "series/", "eps_a", "e", false, file, where);
  const std::vector<double>& p = all.p;
  const auto stage = need(r, "series/stage", file, where);
  const auto nst = r.shape("stages/stage_status").at(0);
  std::vector<std::string> names;
  for (std::size_t k = 0; k < nst; ++k)
    names.push_back("stage_" + std::to_string(k));
  std::vector<Path> out;
  for (const auto& want : sel.stages) {
    const auto it = std::find(names.begin(), names.end(), want);
    if (it == names.end())
      bad(where, "stages", want, "no such stage in " + file, "one of: " + joined(names));
    const auto k = static_cast<double>(it - names.begin());
    std::size_t f = 0, l = 0;
    bool any = false;
    for (std::size_t i = 0; i < stage.size(); ++i)
      if (stage[i] == k) {
        if (!any) f = i;
        l = i;
        any = true;
      }
    if (!any) bad(where, "stages", want, "the stage has no rows", "a stage that ran");
    const std::string goal = r.attribute("/stages", "goal_" + std::to_string(static_cast<int>(k)));
    Path path;
    path.name = want;
    path.source = file;
    const std::size_t from = f > 0 ? f - 1 : 0;
    path.rows = slice(all, from, l, sel, sel.breakage_stop);
    check_rows(path, where);
    double pmax = 0;
    for (std::size_t i = 0; i <= from; ++i)
      pmax = std::max(pmax, p[i]);
    start_state(path, pmax);
    const double dp = path.rows.p.back() - path.p0, dq = path.rows.q.back() - path.q0;
    if (std::abs(dq) <= 1e-9 * std::abs(dp)) {
      path.control = Control::Isotropic;
    } else {
      const double len = std::hypot(dp, dq);
      path.dp = dp / len;
      path.dq = dq / len;
      path.control = goal.rfind("eps_a", 0) == 0 ? Control::ProbeStrain : Control::ProbeStress;
    }
    out.push_back(std::move(path));
  }
  return out;
}

} // namespace clastic::calibration
