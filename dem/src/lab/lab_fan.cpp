// A fan of stress-path probes from one state (lab.hpp run_fan; docs/lab-tests.md "Probe fans"):
// every probe branches from a copy of the same System (a System is a value: copying it is the
// checkpoint), probes are spread over OpenMP threads, one probe per thread, and round-robin over
// MPI ranks; the results travel between ranks as bytes, never as sums, so they are bitwise the
// same for any thread and rank count.
#include "clastic/core/error.hpp"
#include "clastic/core/mpi.hpp"
#include "clastic/dem/io/vtk.hpp"
#include "clastic/dem/lab/lab.hpp"
#include "clastic/dem/lab/lab_checkpoint.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <type_traits>

namespace clastic::dem {

namespace {

class Bytes {
public:
  template <class T> void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    s_.append(reinterpret_cast<const char*>(&v), sizeof(T));
  }
  template <class T> void put_vector(const std::vector<T>& v) {
    put(std::uint64_t(v.size()));
    s_.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void put_string(const std::string& v) {
    put(std::uint64_t(v.size()));
    s_ += v;
  }
  [[nodiscard]] std::string str() && { return std::move(s_); }

private:
  std::string s_;
};

class Reader {
public:
  explicit Reader(const std::string& s) : s_(s) {}
  template <class T> T get() {
    T v;
    need(sizeof(T));
    std::memcpy(&v, s_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  template <class T> std::vector<T> get_vector() {
    const auto n = get<std::uint64_t>();
    // A count the bytes cannot hold is refused before n * sizeof(T) can wrap around.
    if (n > (s_.size() - at_) / sizeof(T))
      throw IoError("probe result: truncated bytes from another rank");
    std::vector<T> v(n);
    // An empty vector's data() may be null: memcpy with a null pointer is undefined even for
    // 0 bytes (C17 7.24.1; UndefinedBehaviorSanitizer on LabFan.ProbeResultBytesRoundTrip).
    if (n) std::memcpy(static_cast<void*>(v.data()), s_.data() + at_, n * sizeof(T));
    at_ += n * sizeof(T);
    return v;
  }
  std::string get_string() {
    const auto n = get<std::uint64_t>();
    need(n);
    std::string v = s_.substr(at_, n);
    at_ += n;
    return v;
  }

private:
  const std::string& s_;
  std::size_t at_ = 0;
  void need(std::size_t n) const {
    if (at_ + n > s_.size()) throw IoError("probe result: truncated bytes from another rank");
  }
};

} // namespace

std::string to_bytes(const ProbeResult& r) {
  Bytes b;
  b.put_string(r.stage.name);
  b.put_string(r.stage.stop_reason);
  b.put(std::uint64_t(r.stage.first_row));
  b.put(std::uint64_t(r.stage.last_row));
  b.put(r.stage.steps);
  b.put(r.stage.wall_seconds);
  for (const auto& c : r.series.col)
    b.put_vector(c);
  b.put_vector(r.series.sigma);
  b.put_vector(r.series.sigma_wall);
  b.put_vector(r.breaks);
  return std::move(b).str();
}

ProbeResult probe_from_bytes(const std::string& bytes) {
  Reader in(bytes);
  ProbeResult r;
  r.stage.name = in.get_string();
  r.stage.stop_reason = in.get_string();
  r.stage.first_row = in.get<std::uint64_t>();
  r.stage.last_row = in.get<std::uint64_t>();
  r.stage.steps = in.get<long>();
  r.stage.wall_seconds = in.get<double>();
  for (auto& c : r.series.col)
    c = in.get_vector<double>();
  r.series.sigma = in.get_vector<double>();
  r.series.sigma_wall = in.get_vector<double>();
  r.breaks = in.get_vector<BreakEvent>();
  return r;
}

std::vector<ProbeResult> run_fan(const Sample& start, const std::vector<Stage>& probes,
                                 const LabControl& ctl, const LabReference& ref, int threads) {
  return run_fan(start, probes, ctl, ref, threads, nullptr, {}, nullptr).probes;
}

namespace {

/// One probe from the branch point `start` (or from its checkpoint beside `resume`, the run's
/// checkpoint a resumed run read): its result as
/// bytes, '\0' + to_bytes(result), or '\2' when ck.stop_at_step ended it (a test's kill).
std::string run_probe(const Sample& start, const Stage& probe, std::size_t k, const LabControl& ctl,
                      const LabReference& ref, const LabCheckpoints* ck, const std::string& resume,
                      const Log* log) {
  const std::size_t n_events0 = start.system.break_events().size();
  const long branch_step = start.system.step_count();
  const bool keep = ck && ck->writes();
  const std::string path = ck ? probe_checkpoint_path(ck->path, probe.name) : std::string();
  const std::string from =
      resume.empty() ? std::string() : probe_checkpoint_path(resume, probe.name);
  Sample sm = start; // the branch: a copy of the complete state
  ProbeProgress pp;
  pp.branch_step = branch_step;
  const bool restored =
      ck && !from.empty() && read_probe_checkpoint(from, *ck, probe.name, branch_step, sm, pp);
  if (restored && pp.finished) {
    if (log) {
#pragma omp critical(clastic_lab_log)
      log->info(fmt::format("  probe {}: finished in the checkpoint {}", probe.name, from));
    }
    // Kept beside the checkpoint this session writes too, so that a further resume finds it.
    if (keep && from != path) write_probe_checkpoint(path, *ck, probe.name, sm, pp);
    return '\0' + to_bytes(pp.result);
  }
  if (!restored && keep) std::filesystem::remove(path); // a stale one of an earlier run
  // One probe per thread: the probe's own loops stay serial (results do not depend on it).
  sm.system.set_min_parallel(std::numeric_limits<std::size_t>::max());
  LabReference r = ref;
  ProbeResult res;
  StageCursor cursor;
  if (restored) {
    r.length0 = pp.length0;
    r.max_p = pp.max_p;
    res.series = std::move(pp.series);
    cursor = pp.cursor;
    if (log) {
#pragma omp critical(clastic_lab_log)
      log->info(fmt::format("  probe {}: resumed {} at step {}", probe.name, from,
                            sm.system.step_count()));
    }
  } else {
    r.length0 = box_size(sm.system); // a probe's strains count from its start
  }
  std::unique_ptr<LabSnapshots> snaps;
  if (ctl.snapshot_every > 0 && !ctl.snapshot_dir.empty()) {
    snaps = std::make_unique<LabSnapshots>(ctl.snapshot_dir, "probe_" + probe.name,
                                           restored ? pp.snapshots : std::vector<PvdEntry>{});
    if (!restored) snaps->add(sm.system);
  }
  r.snapshots = snaps.get();
  if (!restored) lab_measure(sm, r, int(k), res.series);

  StageHooks hooks;
  auto last_write = std::chrono::steady_clock::now();
  if (ck)
    hooks.after_step = [&](const StageCursor& c) {
      const long step = sm.system.step_count();
      const bool by_step = ck->every > 0 && step % ck->every == 0;
      const bool by_time =
          ck->minutes > 0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - last_write).count() >=
              60 * ck->minutes;
      if (keep && (by_step || by_time)) {
        ProbeProgress now;
        now.branch_step = branch_step;
        now.cursor = c;
        now.length0 = r.length0;
        now.max_p = r.max_p;
        now.series = res.series;
        if (snaps) now.snapshots = snaps->entries();
        write_probe_checkpoint(path, *ck, probe.name, sm, now);
        last_write = std::chrono::steady_clock::now();
        if (log) {
#pragma omp critical(clastic_lab_log)
          log->info(fmt::format("  probe {}: checkpoint at step {}: {}", probe.name, step, path));
        }
      }
      return !(ck->stop_at_step >= 0 && step >= ck->stop_at_step);
    };
  if (!run_stage(sm, probe, int(k), ctl, r, res.series, cursor, hooks, res.stage))
    return std::string(1, '\2');
  const auto& ev = sm.system.break_events();
  res.breaks.assign(ev.begin() + std::ptrdiff_t(n_events0), ev.end());
  if (keep) {
    // Finished: the result replaces the state, so that a resumed fan does not run it again.
    ProbeProgress done;
    done.branch_step = branch_step;
    done.finished = true;
    done.result = res;
    write_probe_checkpoint(path, *ck, probe.name, sm, done);
  }
  if (log) {
#pragma omp critical(clastic_lab_log)
    log->info(fmt::format("  probe {}: {} after {} steps ({:.3g} s)", probe.name,
                          res.stage.stop_reason, res.stage.steps, res.stage.wall_seconds));
  }
  return '\0' + to_bytes(res);
}

} // namespace

FanOutcome run_fan(const Sample& start, const std::vector<Stage>& probes, const LabControl& ctl,
                   const LabReference& ref, int threads, const LabCheckpoints* ck,
                   const std::string& resume, const Log* log) {
  const std::size_t n = probes.size();
  std::vector<std::size_t> own;
  for (std::size_t k = 0; k < n; ++k)
    if (mpi::mine(k)) own.push_back(k);
  std::vector<std::string> bytes(n);
  const int nt = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
  for (std::size_t i = 0; i < own.size(); ++i) {
    const std::size_t k = own[i];
    try {
      bytes[k] = run_probe(start, probes[k], k, ctl, ref, ck, resume, log);
    } catch (const std::exception& e) {
      // Sent as a message, so that every rank learns of it and none waits forever.
      bytes[k] = std::string(1, '\1') + e.what();
    }
  }
  const std::vector<std::string> all = mpi::combine_bytes(bytes);
  FanOutcome out;
  for (std::size_t k = 0; k < n; ++k) {
    const std::string& b = all[k];
    if (b.empty() || b[0] == '\1')
      throw NumericalError("probe '" + probes[k].name +
                           "' failed: " + (b.empty() ? "no result" : b.substr(1)));
    if (b[0] == '\2') out.complete = false;
  }
  if (!out.complete) return out;
  out.probes.reserve(n);
  for (std::size_t k = 0; k < n; ++k)
    out.probes.push_back(probe_from_bytes(all[k].substr(1)));
  return out;
}

} // namespace clastic::dem
