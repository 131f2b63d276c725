// Single-grain platen crushing (seed paper section 2; McDowell & Bolton 1998; docs/grains.md).
//
// One grain between two rigid platens normal to z; the upper platen moves down at a constant,
// slow speed. The platen force F(displacement) is recorded; the grain's failure is decided by a
// documented criterion (FailureDetector below), and its characteristic stress is
//     sigma = F_peak / D^2,
// D the grain's bounding diameter (5 d for HCP-57): a property of the grain type, the same for
// every orientation, as McDowell & Bolton's d is the nominal grain size. The initial platen gap
// (the grain's height along z, 4.27 d to 5 d for HCP-57 by orientation) is recorded beside it.
//
// Parts: the failure criterion and the population runner (seeds, threads, Weibull analysis) are
// independent of the engine; crush_grain() runs one test on the DEM engine (system.hpp): balls
// and contact bonds of the grain, two rigid walls as platens, local damping, the time step from
// the critical one.
#pragma once

#include "clastic/core/input.hpp"
#include "clastic/core/params.hpp"
#include "clastic/dem/engine/bonds.hpp"
#include "clastic/dem/grains/grain.hpp"
#include "clastic/dem/grains/grain_strength.hpp"
#include "clastic/dem/grains/weibull.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace clastic::dem {

/// Failure criterion of a crushing test, fed one sample of the platen force at a time.
///
/// The grain has failed at the first sample where the force has fallen below
/// (1 - drop_fraction) times the largest force seen so far, provided that largest force exceeds
/// `min_peak` (so that contact chatter before the grain is loaded is not a failure). Its
/// strength is that largest force: the peak before the first major drop, i.e. the first major
/// fracture of the grain (McDowell & Bolton 1998 read the force at the first major split;
/// later peaks from trapped fragments, seed paper section 2, do not count).
class FailureDetector {
public:
  FailureDetector(double drop_fraction, double min_peak);
  /// Feed (platen displacement, platen force); returns true from the sample of failure on.
  bool feed(double displacement, double force);
  [[nodiscard]] bool failed() const { return failed_; }
  [[nodiscard]] double peak_force() const { return peak_; }
  [[nodiscard]] double peak_displacement() const { return peak_u_; }

private:
  double drop_, min_peak_;
  double peak_ = 0, peak_u_ = 0;
  bool failed_ = false;
};

/// What one grain's crushing test gives.
struct CrushOutcome {
  std::uint64_t seed = 0;
  bool failed = false;               ///< false: the test ended (max strain) before the criterion
  double peak_force = 0;             ///< [N]
  double peak_displacement = 0;      ///< platen displacement at the peak [m]
  double strength = 0;               ///< peak_force / D^2 [Pa]
  double initial_gap = 0;            ///< platen gap at first contact = grain height along z [m]
  std::int32_t bonds_broken = 0;     ///< at the end of the test
  std::int32_t n_fragments = 0;      ///< connected pieces over the intact bonds at the end
  std::int32_t largest_fragment = 0; ///< balls in the largest piece at the end
};

/// The platens and the loading (the `crush` section).
struct PlatenSpec {
  double speed = 0.05;               ///< upper platen speed [m/s]
  double kn = 4e6, ks = 4e6;         ///< platen stiffness [N/m]
  double friction = 0.5;             ///< platen-ball friction [-]
  double damping = 0.7;              ///< local damping alpha (PFC) [-]
  double dt_safety = 0.8;            ///< time step / critical time step [-]
  double max_strain = 0.2;           ///< stop at this platen travel / D [-]
  double post_failure_strain = 0.02; ///< further travel / D after failure, for the fragments
  double drop_fraction = 0.5;        ///< failure: force below (1 - drop) x peak [-]
  double min_peak_ratio = 0.1;       ///< failure only once the peak exceeds this x normal_strength
  long sample_every = 50;            ///< steps between samples of the curve
};

/// The force-displacement curve of one test, one entry per sample.
struct CrushCurve {
  std::vector<double> displacement;             ///< platen travel [m]
  std::vector<double> force;                    ///< mean of the two platen forces [N]
  std::vector<double> force_upper, force_lower; ///< each platen's force, compression positive
  std::vector<double> bonds_broken;
};

struct CrushRun {
  CrushOutcome outcome;
  CrushCurve curve;
  std::vector<BreakEvent> breaks;
  std::vector<std::int32_t> fragment_sizes; ///< balls per connected piece at the end, largest first
  long steps = 0;
  double dt = 0; ///< time step used [s]
  std::size_t n_balls = 0, n_bonds = 0;
  double bounding_diameter = 0; ///< D [m]
};

/// Crush the grain of seed `seed` between platens normal to z (crush_grain.cpp).
[[nodiscard]] CrushRun crush_grain(const GrainSpec& grain, const BondStrengthSpec& bonds,
                                   const PlatenSpec& platen, std::uint64_t seed);

const ParamTable& crush_param_table();
[[nodiscard]] PlatenSpec platen_spec_from(const ParamValues& v);

/// Everything a `clastic crush` input file sets: sections grain, bond_strength, crush.
struct CrushSetup {
  GrainSpec grain;
  std::uint64_t seed = 1;
  BondStrengthSpec bonds;
  PlatenSpec platen;
  std::size_t n_grains = 100;
  int threads = 0;
  std::size_t curves = 10;
  double confidence = 0.95;
  std::vector<ParamValues> values; ///< for the record's /parameters
};
[[nodiscard]] CrushSetup read_crush_setup(const InputFile& input);

/// Seed of grain i of a population with base seed `base_seed` (random.hpp: independent streams,
/// the same for any thread count).
[[nodiscard]] std::uint64_t population_seed(std::uint64_t base_seed, std::size_t i);

struct PopulationOutcome {
  std::vector<CrushOutcome> grains; ///< in grain order, whatever the threads
  std::size_t n_failed = 0;
  WeibullRankFit rank; ///< over the failed grains' strengths
  WeibullMleFit mle;
};

/// Run `crush(i, seed_i)` for i = 0 .. n - 1, each result kept at its index, then fit Weibull
/// statistics to the strengths of the grains that failed (none, rank.n == 0, when fewer than 3
/// failed). Under MPI (clastic/core/mpi.hpp) rank r runs the grains i with i % size == r, each
/// rank on `threads` OpenMP threads (0: the default), and every rank gets every outcome; on one
/// rank it is a plain thread loop. The result does not depend on the rank or thread count when
/// `crush` is a pure function of its arguments. A grain's error is thrown on every rank.
[[nodiscard]] PopulationOutcome
run_population(std::size_t n, std::uint64_t base_seed, int threads,
               const std::function<CrushOutcome(std::size_t, std::uint64_t)>& crush,
               double confidence = 0.95);

/// A population of crushing tests and all that goes into its record.
struct CrushPopulation {
  PopulationOutcome population;
  std::vector<CrushRun> runs; ///< every grain's run (curves of the first `curves` kept)
};
/// Under MPI every rank runs its share of the grains (run_population) and then gets every run
/// (curves, breaks, fragments) through pack_crush_run / unpack_crush_run.
[[nodiscard]] CrushPopulation crush_population(const CrushSetup& setup);

/// A run as bytes and back (crush_exchange.cpp): everything but the outcome, which travels as
/// the plain struct it is. unpack(pack(r)) equals r field by field, bitwise.
[[nodiscard]] std::string pack_crush_run(const CrushRun& run);
[[nodiscard]] CrushRun unpack_crush_run(const std::string& bytes);

/// Record layout (docs/grains.md): /grains/*, /weibull/*, /curves/grain_<i>/*, /breaks/*.
void write_crush_record(RecordWriter& w, const CrushSetup& setup, const CrushPopulation& c);

} // namespace clastic::dem
