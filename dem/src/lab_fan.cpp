// A fan of stress-path probes from one state (lab.hpp run_fan; docs/lab-tests.md "Probe fans"):
// every probe branches from a copy of the same System (a System is a value: copying it is the
// checkpoint), probes are spread over OpenMP threads, one probe per thread, and round-robin over
// MPI ranks; the results travel between ranks as bytes, never as sums, so they are bitwise the
// same for any thread and rank count.
#include "clastic/core/error.hpp"
#include "clastic/core/mpi.hpp"
#include "clastic/dem/lab.hpp"
#include "clastic/dem/vtk.hpp"

#include <omp.h>

#include <cstring>
#include <memory>
#include <limits>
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
    need(n * sizeof(T));
    std::vector<T> v(n);
    std::memcpy(static_cast<void*>(v.data()), s_.data() + at_, n * sizeof(T));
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
  for (const auto& c : r.series.col) b.put_vector(c);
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
  for (auto& c : r.series.col) c = in.get_vector<double>();
  r.series.sigma = in.get_vector<double>();
  r.series.sigma_wall = in.get_vector<double>();
  r.breaks = in.get_vector<BreakEvent>();
  return r;
}

std::vector<ProbeResult> run_fan(const Sample& start, const std::vector<Stage>& probes,
                                 const LabControl& ctl, const LabReference& ref, int threads) {
  const std::size_t n = probes.size();
  std::vector<std::size_t> own;
  for (std::size_t k = 0; k < n; ++k)
    if (mpi::mine(k)) own.push_back(k);
  std::vector<std::string> bytes(n);
  const std::size_t n_events0 = start.system.break_events().size();
  const int nt = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
  for (std::size_t i = 0; i < own.size(); ++i) {
    const std::size_t k = own[i];
    try {
      Sample sm = start; // the branch: a copy of the complete state
      // One probe per thread: the probe's own loops stay serial (results do not depend on it).
      sm.system.set_min_parallel(std::numeric_limits<std::size_t>::max());
      LabReference r = ref;
      r.length0 = box_size(sm.system); // a probe's strains count from its start
      std::unique_ptr<SnapshotSeries> snaps;
      if (ctl.snapshot_every > 0 && !ctl.snapshot_dir.empty()) {
        snaps = std::make_unique<SnapshotSeries>(ctl.snapshot_dir, "probe_" + probes[k].name);
        snaps->add(sm.system);
      }
      r.snapshots = snaps.get();
      ProbeResult res;
      lab_measure(sm, r, int(k), res.series);
      res.stage = run_stage(sm, probes[k], int(k), ctl, r, res.series);
      const auto& ev = sm.system.break_events();
      res.breaks.assign(ev.begin() + std::ptrdiff_t(n_events0), ev.end());
      bytes[k] = '\0' + to_bytes(res);
    } catch (const std::exception& e) {
      // Sent as a message, so that every rank learns of it and none waits forever.
      bytes[k] = std::string(1, '\1') + e.what();
    }
  }
  const std::vector<std::string> all = mpi::combine_bytes(bytes);
  std::vector<ProbeResult> out;
  out.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::string& b = all[k];
    if (b.empty() || b[0] != '\0')
      throw NumericalError("probe '" + probes[k].name + "' failed: " + (b.empty() ? "no result" : b.substr(1)));
    out.push_back(probe_from_bytes(b.substr(1)));
  }
  return out;
}

} // namespace clastic::dem
