// Populations of grain crushing tests on MPI ranks and threads (crush.hpp).
#include "clastic/dem/crush/crush.hpp"

#include "clastic/core/error.hpp"
#include "clastic/core/mpi.hpp"
#include "clastic/dem/engine/random.hpp"

#include <fmt/format.h>

#include <exception>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace clastic::dem {

std::uint64_t population_seed(std::uint64_t base_seed, std::size_t i) {
  return derive_seed(base_seed, 0x6772616E00000000ULL + i); // "gran" tag: apart from GrainStream
}

PopulationOutcome
run_population(std::size_t n, std::uint64_t base_seed, int threads,
               const std::function<CrushOutcome(std::size_t, std::uint64_t)>& crush,
               double confidence) {
  PopulationOutcome out;
  out.grains.resize(n);
  // Grain k runs on rank k % size (mpi::mine), on one of that rank's threads; every result is
  // a function of the grain's seed only, so the outcome is the same for any ranks x threads.
  std::vector<std::size_t> local;
  for (std::size_t k = 0; k < n; ++k)
    if (mpi::mine(k)) local.push_back(k);
  // Errors must not cross the parallel region: keep each grain's and decide after the loop.
  std::vector<std::exception_ptr> error(n);
  const auto count = static_cast<long>(local.size());
#ifdef _OPENMP
  const int nt = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
#endif
  for (long i = 0; i < count; ++i) {
    const std::size_t k = local[static_cast<std::size_t>(i)];
    try {
      out.grains[k] = crush(k, population_seed(base_seed, k));
      out.grains[k].seed = population_seed(base_seed, k);
    } catch (...) {
      error[k] = std::current_exception();
    }
  }
  // Every rank learns every grain's error message, so that all of them throw together (one
  // rank throwing alone would leave the others waiting in the exchange below). The lowest
  // grain's error is thrown: as itself on the rank that ran it, as an Error naming it elsewhere.
  std::vector<std::string> message(n);
  for (std::size_t k = 0; k < n; ++k) {
    if (!error[k]) continue;
    try {
      std::rethrow_exception(error[k]);
    } catch (const std::exception& e) {
      message[k] = *e.what() ? e.what() : "error without a message";
    } catch (...) {
      message[k] = "unknown error";
    }
  }
  message = mpi::combine_bytes(message);
  for (std::size_t k = 0; k < n; ++k) {
    if (message[k].empty()) continue;
    if (error[k]) std::rethrow_exception(error[k]);
    throw Error(
        fmt::format("grain {} (on MPI rank {}): {}", k, k % std::size_t(mpi::size()), message[k]));
  }
  mpi::combine(out.grains);

  std::vector<double> strengths;
  for (const auto& g : out.grains)
    if (g.failed) strengths.push_back(g.strength);
  out.n_failed = strengths.size();
  // Fewer than 3 strengths give no fit: the outcome says so by rank.n == 0.
  if (strengths.size() < 3) return out;
  out.rank = weibull_rank_fit(strengths);
  out.mle = weibull_mle_fit(strengths, confidence);
  return out;
}

} // namespace clastic::dem
