// Reading a study input (docs/study.md). Each stage's input is the study's own text for that
// section, cut out line for line (every other line left empty), so that the stage's command
// reads it with the study file's line numbers and key paths: an error in `lab.iso.stages[1]`
// names study.yaml and its line, whether it is found before the run or by the stage.
#include "clastic/study/study.hpp"

#include "clastic/calibration/io.hpp"
#include "clastic/core/error.hpp"
#include "clastic/core/input.hpp"
#include "clastic/core/record.hpp"
#include "clastic/dem/crush/crush.hpp"
#include "clastic/dem/samples/sample_prepare.hpp"
#include "clastic/study/tables.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>
#include <thread>

namespace clastic::study {

const char* kind_name(StageKind k) {
  switch (k) {
  case StageKind::Prepare:
    return "prepare";
  case StageKind::Crush:
    return "crush";
  case StageKind::Lab:
    return "lab";
  case StageKind::Calibrate:
    return "calibrate";
  case StageKind::Specimen:
    return "specimen";
  case StageKind::Fem:
    return "fem";
  }
  return "?";
}

std::uint64_t fnv1a(const std::string& bytes, std::uint64_t h) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

const ParamTable& study_table() {
  static const ParamTable t(
      "study", "A study from grains to continuum (`clastic study`, docs/study.md).",
      {
          text("name", "", "the study's name (default: the input's stem)"),
          integer("jobs", 0, 0, 4096,
                  "stages run at once on this machine, one thread each (0: its cores)"),
          real("checkpoint_minutes", "min", 2.0, 0.0, 1e6,
               "wall minutes between the DEM stages' checkpoints (a killed study resumes there)"),
          integer("checkpoint_every", 0, 0, 1000000000000L,
                  "and/or time steps between them (0: by minutes only)"),
      });
  return t;
}

const ParamTable& study_sample_table() {
  static const ParamTable t(
      "sample",
      "The study's sample: `file:` a sample file, or `prepare:` a `clastic prepare` "
      "input (grain, bond_strength, sample) written in block style.",
      {text("file", "", "a sample written by `clastic prepare` (relative to the study file)")});
  return t;
}

const ParamTable& element_test_compare_table() {
  static const ParamTable t(
      "comparison.element_test",
      "Every DEM path replayed by the element-test driver with each fitted material.",
      {integer("increments", 200, 10, 1000000, "driver increments per path"),
       positive("p_min", "Pa", 1e5,
                "paths are compared from their first row at this mean stress (the part of a "
                "test before forces act between grains is left out; the specimens too)")});
  return t;
}

const ParamTable& specimen_compare_table() {
  static const ParamTable t =
      ParamTable(
          "comparison.specimen",
          "The deal.II axisymmetric specimen on chosen DEM paths (`paths: [run/path]`) with the "
          "chosen fits (`fits: [...]`; default all), from the path's start state, driven like it.",
          {integer("increments", 100, 5, 100000,
                   "load increments per specimen (fem.loading.load_step = 1 / increments)")})
          // `steps` is the glossary's time steps of a DEM stage.
          .renamed("steps", "increments");
  return t;
}

const ParamTable& fem_problem_table() {
  static const ParamTable t(
      "fem.<name>",
      "A boundary-value problem (`input:` a `clastic fem` input without its "
      "material, in block style) run with a fitted material.",
      {text("fit", std::nullopt, "the calibration whose fitted material it uses")});
  return t;
}

std::vector<const ParamTable*> study_param_tables() {
  return {&study_table(), &study_sample_table(), &element_test_compare_table(),
          &specimen_compare_table(), &fem_problem_table()};
}

namespace {

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> out;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line))
    out.push_back(line);
  return out;
}

bool blank_or_comment(const std::string& line) {
  const auto k = line.find_first_not_of(" \t\r");
  return k == std::string::npos || line[k] == '#';
}

std::size_t indent_of(const std::string& line) {
  const auto k = line.find_first_not_of(' ');
  return k == std::string::npos ? line.size() : k;
}

/// A section of the study as a stage input: the lines of `body` (a block mapping under a key at
/// `key_column`), every other line empty, line 1 the marker that names the study file and the
/// section (core/input.cpp). Throws for a flow-style body.
std::string cut_out(const Section& parent, const std::string& key, int& body_indent) {
  const Section body = parent.child(key);
  const InputFile& file = parent.file();
  int key_column = -1, key_line = -1;
  for (const auto& kv : parent.node())
    if (kv.first.Scalar() == key) {
      key_column = kv.first.Mark().column;
      key_line = kv.first.Mark().line;
    }
  const auto m = body.node().Mark();
  if (!body.is_map() || body.node().Style() == YAML::EmitterStyle::Flow || m.line <= key_line)
    body.fail("", "<" + std::string(body.is_map() ? "flow mapping" : "not a mapping") + ">",
              "a stage section must be a block mapping (one key per line) so that its lines "
              "keep their numbers",
              key + ": on its own line, then one key per line, indented");
  const auto lines = split_lines(file.text());
  std::vector<std::string> out(lines.size());
  out[0] = "# clastic study stage " + body.path() + " of " + file.name();
  for (std::size_t i = static_cast<std::size_t>(m.line); i < lines.size(); ++i) {
    if (!blank_or_comment(lines[i]) && static_cast<int>(indent_of(lines[i])) <= key_column) break;
    if (i == 0) continue;
    out[i] = lines[i];
  }
  body_indent = m.column;
  std::string text;
  for (const auto& l : out)
    text += l + "\n";
  return text;
}

std::string canonical(const YAML::Node& node) {
  YAML::Emitter e;
  e.SetMapFormat(YAML::Flow);
  e.SetSeqFormat(YAML::Flow);
  e << node;
  return e.c_str();
}

/// A stage whose input is the study's section `parent.key` (cut out line for line).
Stage section_stage(StageKind kind, const std::string& name, const Section& parent,
                    const std::string& key, const std::string& section) {
  Stage st;
  st.kind = kind;
  st.name = name;
  st.section = section;
  st.text = cut_out(parent, key, st.body_indent);
  st.canonical = canonical(parent.child(key).node());
  return st;
}

std::vector<std::string> name_list(const Section& s, const std::string& key) {
  std::vector<std::string> out;
  if (!s.has(key)) return out;
  const Section list = s.child(key);
  if (!list.is_sequence()) s.fail(key, list.scalar(), "not a list", "[name, ...]");
  for (const auto& item : list.items())
    out.push_back(item.scalar());
  return out;
}

void check_name(const Section& parent, const std::string& name) {
  const bool ok = !name.empty() && std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
  if (!ok) parent.fail(name, name, "a stage name must be a word", "letters, digits, _ and -");
}

} // namespace

StudySpec read_study(const InputFile& input) {
  const Section root = input.root();
  root.only_keys({"study", "crush", "sample", "lab", "calibration", "comparison", "fem"});
  StudySpec spec;
  spec.file = std::filesystem::absolute(input.name()).lexically_normal().string();
  const std::filesystem::path base = std::filesystem::path(spec.file).parent_path();
  const ParamValues sv =
      root.has("study") ? root.child("study").read(study_table()) : study_table().defaults();
  spec.name = sv.text("name").empty() ? std::filesystem::path(input.name()).stem().string()
                                      : sv.text("name");
  spec.jobs = static_cast<int>(sv.integer("jobs"));
  if (spec.jobs == 0)
    spec.jobs = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  spec.checkpoint_minutes = sv.real("checkpoint_minutes");
  spec.checkpoint_every = sv.integer("checkpoint_every");

  // The sample.
  std::size_t prepare = SIZE_MAX;
  const bool has_sample = root.has("sample");
  const Section ss = has_sample ? root.child("sample") : root;
  if (!has_sample) {
    // No sample: every laboratory run must be given as a record or name its own sample.
  } else if (ss.has("prepare")) {
    ss.only_keys({"prepare"});
    Stage st = section_stage(StageKind::Prepare, "sample", ss, "prepare", "sample.prepare");
    // The prepare input read as `clastic prepare` will read it: its errors now, with lines.
    (void)dem::read_prepare_setup(*InputFile::parse(st.text, input.name(), st.section));
    prepare = spec.stages.size();
    spec.stages.push_back(std::move(st));
  } else {
    const ParamValues v = ss.read(study_sample_table());
    std::filesystem::path f = v.text("file");
    v.require(!f.empty(), "file", "no sample", "file: a sample file, or prepare: an input");
    if (f.is_relative()) f = base / f;
    v.require(std::filesystem::exists(f), "file", "no such file", "a sample file");
    spec.sample_file = f.lexically_normal().string();
  }

  // The grains crushed one by one (Weibull statistics of their strengths, docs/grains.md).
  if (root.has("crush")) {
    Stage st = section_stage(StageKind::Crush, "grains", root, "crush", "crush");
    (void)dem::read_crush_setup(*InputFile::parse(st.text, input.name(), st.section));
    spec.stages.push_back(std::move(st)); // one thread: it runs beside the sample and lab stages
  }

  // The laboratory runs.
  const Section ls = root.child("lab");
  if (ls.keys().empty())
    ls.fail("", "<empty>", "no laboratory run", "name: {lab: ..., stages: [...]}");
  std::map<std::string, std::size_t> lab_index;
  for (const auto& name : ls.keys()) {
    check_name(ls, name);
    Stage st = section_stage(StageKind::Lab, name, ls, name, "lab." + name);
    const Section body = ls.child(name);
    if (body.has("record")) {
      // A run already made (reference records, an earlier study): no stage, its record used.
      body.only_keys({"record"});
      std::filesystem::path f = body.child("record").scalar();
      if (f.is_relative()) f = base / f;
      const auto fail = [&](const std::string& why) {
        body.fail("record", body.child("record").scalar(), why, "a `clastic lab` record");
      };
      if (!std::filesystem::exists(f)) fail("no such file");
      std::string kind;
      try {
        kind = RecordReader(f.string()).attribute("/", "kind");
      } catch (const Error&) {
        fail("not a Clastic record");
      }
      if (kind != "lab") fail("a record of kind '" + kind + "'");
      spec.run_records[name] = f.lexically_normal().string();
      spec.lab_runs.push_back(name);
      continue;
    }
    if (body.has("sample")) {
      const Section own = body.child("sample");
      if (!own.has("file"))
        own.fail("", "<mapping>", "a study's lab run takes the study's sample",
                 "no sample section, or sample: {file: ...} for a sample of its own");
      st.own_sample = true;
    } else {
      if (!has_sample)
        ls.fail(name, "<mapping>", "a laboratory run without a sample",
                "a study sample: section, sample: {file: ...} in the run, or record: FILE");
      const std::string file = prepare == SIZE_MAX ? spec.sample_file : std::string("<prepared>");
      st.text += std::string(static_cast<std::size_t>(st.body_indent), ' ') +
                 fmt::format("sample: {{file: '{}'}}\n", file);
    }
    if (prepare != SIZE_MAX && !st.own_sample) st.deps.push_back(prepare);
    // Threads: a fan's probes run on threads (lab.threads, at most the probes).
    int probes = 0;
    if (body.has("stages"))
      for (const auto& s : body.child("stages").items())
        if (s.has("probes")) probes += static_cast<int>(s.child("probes").items().size());
    st.threads = std::max(1, std::min(probes, spec.jobs));
    lab_index[name] = spec.stages.size();
    spec.lab_runs.push_back(name);
    spec.stages.push_back(std::move(st));
  }

  // The calibrations: `data: - {run: NAME, ...}` names lab runs.
  std::map<std::string, std::size_t> fit_index;
  if (root.has("calibration")) {
    const Section cs = root.child("calibration");
    for (const auto& name : cs.keys()) {
      check_name(cs, name);
      Stage st = section_stage(StageKind::Calibrate, name, cs, name, "calibration." + name);
      const Section body = cs.child(name);
      std::set<std::size_t> deps;
      for (const auto& item : body.child("data").items()) {
        if (!item.has("run")) continue;
        const std::string run = item.child("run").scalar();
        const auto it = lab_index.find(run);
        if (spec.run_records.count(run)) continue;
        if (it == lab_index.end()) {
          std::string allowed;
          for (const auto& r : spec.lab_runs)
            allowed += (allowed.empty() ? "" : ", ") + r;
          item.fail("run", run, "no such laboratory run in the study", "one of: " + allowed);
        }
        deps.insert(it->second);
      }
      st.deps.assign(deps.begin(), deps.end());
      if (body.has("optimiser") && body.child("optimiser").has("threads"))
        st.threads =
            std::clamp(std::stoi(body.child("optimiser").child("threads").scalar()), 1, spec.jobs);
      fit_index[name] = spec.stages.size();
      spec.fits.push_back(name);
      spec.stages.push_back(std::move(st));
    }
  }

  // The comparisons.
  if (root.has("comparison")) {
    const Section cs = root.child("comparison");
    cs.only_keys({"element_test", "specimen"});
    if (cs.has("element_test")) {
      const ParamValues v = cs.child("element_test").read(element_test_compare_table());
      spec.increments = static_cast<int>(v.integer("increments"));
      spec.p_min = v.real("p_min");
    }
    if (cs.has("specimen")) {
      const Section sp = cs.child("specimen");
      const ParamValues v = sp.read(specimen_compare_table(), {"paths", "fits"});
      spec.specimen.increments = static_cast<int>(v.integer("increments"));
      spec.specimen.paths = name_list(sp, "paths");
      spec.specimen.fits = name_list(sp, "fits");
      if (spec.specimen.fits.empty()) spec.specimen.fits = spec.fits;
      for (const auto& f : spec.specimen.fits)
        if (!fit_index.count(f))
          sp.fail("fits", f, "no such calibration in the study", "names under calibration:");
      for (const auto& p : spec.specimen.paths) {
        const auto slash = p.find('/');
        if (slash == std::string::npos || std::find(spec.lab_runs.begin(), spec.lab_runs.end(),
                                                    p.substr(0, slash)) == spec.lab_runs.end())
          sp.fail("paths", p, "not RUN/PATH with RUN a laboratory run of the study",
                  "e.g. isotropic/g (a probe) or oedometer/load (a stage)");
        for (const auto& f : spec.specimen.fits) {
          Stage st;
          st.kind = StageKind::Specimen;
          st.run = p.substr(0, slash);
          st.path = p.substr(slash + 1);
          st.fit = f;
          st.name = st.run + "-" + st.path + "-" + f;
          st.canonical = fmt::format("{{specimen: {}, fit: {}, increments: {}}}", p, f,
                                     spec.specimen.increments);
          st.deps = {fit_index.at(f)};
          if (lab_index.count(st.run)) st.deps.insert(st.deps.begin(), lab_index.at(st.run));
          spec.stages.push_back(std::move(st));
        }
      }
    }
  }

  // Boundary-value problems with a fitted material.
  if (root.has("fem")) {
    const Section fs = root.child("fem");
    for (const auto& name : fs.keys()) {
      check_name(fs, name);
      const Section problem = fs.child(name);
      const ParamValues v = problem.read(fem_problem_table(), {"input"});
      const std::string fit = v.text("fit");
      v.require(fit_index.count(fit) > 0, "fit", "no such calibration in the study",
                "names under calibration:");
      Stage st;
      st.kind = StageKind::Fem;
      st.name = name;
      st.fit = fit;
      st.section = "fem." + name + ".input";
      st.text = cut_out(problem, "input", st.body_indent);
      st.canonical = canonical(problem.node());
      if (problem.child("input").has("material"))
        problem.child("input").fail("material", "<mapping>", "the study gives the fitted material",
                                    "no material section");
      st.deps = {fit_index.at(fit)};
      spec.stages.push_back(std::move(st));
    }
  }
  return spec;
}

} // namespace clastic::study
