// Checkpoints of `clastic lab` (lab_checkpoint.hpp): the file layout, its identity checks and
// the serialisation of the laboratory's own state; the System's state is System::save_state.
#include "clastic/dem/lab/lab_checkpoint.hpp"

#include "clastic/core/error.hpp"
#include "clastic/core/files.hpp"
#include "clastic/dem/engine/checkpoint_io.hpp"

#include <fmt/format.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <type_traits>

namespace clastic::dem {

namespace {

constexpr char kMagic[] = "clastic-lab-checkpoint";
constexpr std::uint32_t kVersion = 3; // 2: checksum at the end; 3: contact law index and parameters
constexpr std::uint8_t kRun = 0, kProbe = 1;

static_assert(std::is_trivially_copyable_v<StageCursor>);

void put_series(StateWriter& o, const LabSeries& s) {
  for (const auto& c : s.col)
    o.put(c);
  o.put(s.sigma), o.put(s.sigma_wall);
}
void get_series(StateReader& in, LabSeries& s) {
  for (auto& c : s.col)
    in.get(c);
  in.get(s.sigma), in.get(s.sigma_wall);
}
void put_entries(StateWriter& o, const std::vector<PvdEntry>& e) {
  o.put(std::uint64_t(e.size()));
  for (const auto& x : e)
    o.put(x.time), o.put(x.file);
}
void get_entries(StateReader& in, std::vector<PvdEntry>& e) {
  std::uint64_t n = 0;
  in.get(n);
  e.clear();
  for (std::uint64_t k = 0; k < n; ++k) {
    PvdEntry x;
    in.get(x.time), in.get(x.file);
    e.push_back(std::move(x));
  }
}
void put_stage(StateWriter& o, const StageResult& r) {
  o.put(r.name), o.put(r.stop_reason), o.put(std::uint64_t(r.first_row));
  o.put(std::uint64_t(r.last_row)), o.put(r.steps), o.put(r.wall_seconds);
}
void get_stage(StateReader& in, StageResult& r) {
  std::uint64_t a = 0, b = 0;
  in.get(r.name), in.get(r.stop_reason), in.get(a), in.get(b), in.get(r.steps),
      in.get(r.wall_seconds);
  r.first_row = a, r.last_row = b;
}

/// What a checkpoint must have been written from besides the input text: the sample (a
/// sample file may have changed under the same input).
struct SampleId {
  std::int64_t n_grains; // 64 bits: no padding in the bytes written
  double grain_diameter, ball_diameter;
  std::uint64_t seed, n_balls, n_bonds;
};
SampleId sample_id(const Sample& s) {
  return {s.n_grains, s.grain_diameter,      s.ball_diameter,
          s.seed,     s.system.balls.size(), s.system.bonds.size()};
}

void put_header(StateWriter& o, std::uint8_t kind, const LabCheckpoints& ck, const Sample& s) {
  o.put(std::string(kMagic));
  o.put(kVersion);
  o.put(kind);
  o.put(ck.input_text);
  o.put(sample_id(s));
  o.put(s.input);
}

/// The first line where two texts differ, as "line N: 'a' against 'b'".
std::string first_difference(const std::string& here, const std::string& there, int& line) {
  std::istringstream a(here), b(there);
  std::string la, lb;
  line = 1;
  for (;; ++line) {
    const bool ga = bool(std::getline(a, la)), gb = bool(std::getline(b, lb));
    if (!ga && !gb) break;
    if (!ga) la = "<end of file>";
    if (!gb) lb = "<end of file>";
    if (la != lb || !ga || !gb)
      return fmt::format("line {} is '{}' here and '{}' in the checkpoint's input", line, la, lb);
  }
  return "the texts differ in their line ends";
}

// The checkpoint's bytes, its checksum verified and removed (a file that is not a lab
// checkpoint at all is named as such first).
std::string read_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError(fmt::format("{}: cannot open the checkpoint", path));
  std::stringstream ss;
  ss << f.rdbuf();
  std::string bytes = ss.str();
  if (bytes.size() < sizeof(std::uint64_t) + sizeof(kMagic) - 1 ||
      bytes.compare(sizeof(std::uint64_t), sizeof(kMagic) - 1, kMagic) != 0)
    throw IoError(fmt::format("{}: not a clastic lab checkpoint", path));
  unseal(bytes, path, "checkpoint", version_hint(bytes, sizeof(kMagic) - 1, kVersion));
  return bytes;
}

/// Check magic, version, kind, input and sample; leaves `in` at the body.
void get_header(StateReader& in, const std::string& bytes, const std::string& path,
                std::uint8_t kind, const LabCheckpoints& ck, const Sample& s) {
  if (bytes.size() < sizeof(std::uint64_t) + sizeof(kMagic) - 1 ||
      bytes.compare(sizeof(std::uint64_t), sizeof(kMagic) - 1, kMagic) != 0)
    throw IoError(fmt::format("{}: not a clastic lab checkpoint", path));
  std::string magic, text, prep;
  std::uint32_t version = 0;
  std::uint8_t k = 0;
  in.get(magic), in.get(version);
  if (version != kVersion)
    throw IoError(fmt::format("{}: lab checkpoint version {} (this build reads {})", path, version,
                              kVersion));
  in.get(k);
  if (k != kind)
    throw IoError(fmt::format("{}: a {} checkpoint where the {} one was expected", path,
                              k == kProbe ? "probe's" : "run's",
                              kind == kProbe ? "probe's" : "run's"));
  in.get(text);
  if (text != ck.input_text) {
    int line = 1;
    const std::string what = first_difference(ck.input_text, text, line);
    throw InputError(SourceLocation{ck.input_name, line}, "--resume", path,
                     "the checkpoint was written for another input: " + what,
                     "the unchanged input file the checkpoint came from");
  }
  SampleId id{};
  in.get(id), in.get(prep);
  const SampleId now = sample_id(s);
  std::string diff;
  auto differs = [&](const char* what, double a, double b) {
    if (a != b && diff.empty()) diff = fmt::format("{} {} in the checkpoint, {} here", what, a, b);
  };
  differs("n_grains", double(id.n_grains), double(now.n_grains));
  differs("n_balls", double(id.n_balls), double(now.n_balls));
  differs("n_bonds", double(id.n_bonds), double(now.n_bonds));
  differs("grain_diameter", id.grain_diameter, now.grain_diameter);
  differs("ball_diameter", id.ball_diameter, now.ball_diameter);
  differs("sample_seed", double(id.seed), double(now.seed));
  if (diff.empty() && prep != s.input) diff = "the preparation input of the sample file differs";
  if (!diff.empty())
    throw InputError(SourceLocation{ck.input_name, 1}, "--resume", path,
                     "the checkpoint was written from another sample: " + diff,
                     "the sample (file) the checkpoint came from");
}

} // namespace

std::string probe_checkpoint_path(const std::string& run_checkpoint, const std::string& probe) {
  return run_checkpoint + ".probe_" + probe;
}

void write_lab_checkpoint(const LabCheckpoints& ck, const Sample& sample, const LabProgress& p) {
  StateWriter o;
  put_header(o, kRun, ck, sample);
  o.put(std::uint64_t(p.stage));
  o.put(p.cursor);
  o.put(p.length0), o.put(p.max_p);
  put_series(o, p.series);
  o.put(std::uint64_t(p.stages.size()));
  for (const auto& r : p.stages)
    put_stage(o, r);
  put_entries(o, p.snapshots);
  sample.system.save_state(o);
  write_text_atomic(ck.path, o.sealed_bytes());
}

void read_lab_checkpoint(const std::string& path, const LabCheckpoints& ck, Sample& sample,
                         LabProgress& p) {
  const std::string bytes = read_file(path);
  StateReader in(bytes, path);
  get_header(in, bytes, path, kRun, ck, sample);
  std::uint64_t stage = 0, n = 0;
  in.get(stage);
  p.stage = stage;
  in.get(p.cursor);
  in.get(p.length0), in.get(p.max_p);
  get_series(in, p.series);
  in.get(n);
  if (n > stage) throw IoError(fmt::format("{}: checkpoint corrupt (stage counts)", path));
  p.stages.assign(n, {});
  for (auto& r : p.stages)
    get_stage(in, r);
  get_entries(in, p.snapshots);
  sample.system.load_state(in);
  if (!in.done()) throw IoError(fmt::format("{}: trailing bytes after the checkpoint", path));
}

void write_probe_checkpoint(const std::string& path, const LabCheckpoints& ck,
                            const std::string& probe, const Sample& sample,
                            const ProbeProgress& p) {
  StateWriter o;
  put_header(o, kProbe, ck, sample);
  o.put(probe);
  o.put(p.branch_step);
  o.put(std::uint8_t(p.finished ? 1 : 0));
  if (p.finished) {
    o.put(to_bytes(p.result));
  } else {
    o.put(p.cursor);
    o.put(p.length0), o.put(p.max_p);
    put_series(o, p.series);
    put_entries(o, p.snapshots);
    sample.system.save_state(o);
  }
  write_text_atomic(path, o.sealed_bytes());
}

bool read_probe_checkpoint(const std::string& path, const LabCheckpoints& ck,
                           const std::string& probe, long branch_step, Sample& sample,
                           ProbeProgress& p) {
  if (!std::filesystem::exists(path)) return false;
  const std::string bytes = read_file(path);
  StateReader in(bytes, path);
  get_header(in, bytes, path, kProbe, ck, sample);
  std::string name;
  in.get(name);
  in.get(p.branch_step);
  if (name != probe || p.branch_step != branch_step)
    throw InputError(SourceLocation{ck.input_name, 1}, "--resume", path,
                     fmt::format("the probe checkpoint is of probe '{}' from step {}, not of "
                                 "probe '{}' from the branch point at step {}",
                                 name, p.branch_step, probe, branch_step),
                     "the probe checkpoints written beside the run's checkpoint");
  std::uint8_t fin = 0;
  in.get(fin);
  p.finished = fin != 0;
  if (p.finished) {
    std::string b;
    in.get(b);
    p.result = probe_from_bytes(b);
  } else {
    in.get(p.cursor);
    in.get(p.length0), in.get(p.max_p);
    get_series(in, p.series);
    get_entries(in, p.snapshots);
    sample.system.load_state(in);
  }
  if (!in.done()) throw IoError(fmt::format("{}: trailing bytes after the checkpoint", path));
  return true;
}

} // namespace clastic::dem
