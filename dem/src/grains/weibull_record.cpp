// Writing Weibull fits into an HDF5 record (layout in weibull.hpp and docs/grains.md).
#include "clastic/core/record.hpp"
#include "clastic/dem/grains/weibull.hpp"

namespace clastic::dem {

void write_weibull(RecordWriter& w, const std::string& group, const WeibullRankFit& rank,
                   const WeibullMleFit& mle) {
  const auto one = [](double x) { return std::vector<double>{x}; };
  const std::string r = group + "/rank", m = group + "/mle";
  w.write(r + "/weibull_modulus", one(rank.m));
  w.write(r + "/weibull_scale", one(rank.sigma0));
  w.write(r + "/r_squared", one(rank.r_squared));
  w.write(r + "/strength", rank.sigma);
  w.write(r + "/survival_probability", rank.survival);
  w.attribute("/" + r, "estimator",
              "rank: P_s,i = i / (N + 1), i = 1 strongest; least squares "
              "of ln(-ln P_s) on ln sigma");
  w.attribute("/" + r, "n", std::int64_t(rank.n));
  w.write(m + "/weibull_modulus", one(mle.m));
  w.write(m + "/weibull_scale", one(mle.sigma0));
  w.write(m + "/weibull_modulus_ci", std::vector<double>{mle.m_lo, mle.m_hi});
  w.write(m + "/weibull_scale_ci", std::vector<double>{mle.sigma0_lo, mle.sigma0_hi});
  w.attribute("/" + m, "estimator", "maximum likelihood; intervals from the profile likelihood");
  w.attribute("/" + m, "confidence", mle.confidence);
  w.attribute("/" + m, "n", std::int64_t(mle.n));
  w.attribute("/" + m, "log_likelihood", mle.log_likelihood);
}

} // namespace clastic::dem
