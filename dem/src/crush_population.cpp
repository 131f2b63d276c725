// Populations of grain crushing tests on threads (crush.hpp).
#include "clastic/dem/crush.hpp"

#include "clastic/core/error.hpp"
#include "clastic/dem/random.hpp"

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
  // Errors must not cross the parallel region: keep the first (lowest index) and rethrow.
  std::vector<std::exception_ptr> error(n);
  const auto count = static_cast<long>(n);
#ifdef _OPENMP
  const int nt = threads > 0 ? threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
#endif
  for (long i = 0; i < count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    try {
      out.grains[k] = crush(k, population_seed(base_seed, k));
      out.grains[k].seed = population_seed(base_seed, k);
    } catch (...) {
      error[k] = std::current_exception();
    }
  }
  for (const auto& e : error)
    if (e) std::rethrow_exception(e);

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
