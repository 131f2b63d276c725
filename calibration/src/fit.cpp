// The objective, the NLopt multi-start and the uncertainty at the optimum (fit.hpp).
#include "clastic/calibration/fit.hpp"

#include "clastic/core/error.hpp"
#include "clastic/core/log.hpp"
#include "clastic/core/mpi.hpp"

#include <Eigen/Dense>
#include <boost/math/distributions/students_t.hpp>
#include <fmt/format.h>
#include <nlopt.hpp>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <random>
#include <thread>

namespace clastic::calibration {

namespace {

constexpr double kPenalty = 1e30; // an objective no admissible fit reaches

/// The optimisation variable of each free parameter: log(value) or value (fractions: of the
/// fraction).
double to_var(const FreeParameter& f, double v) {
  return f.log ? std::log(v) : v;
}
double from_var(const FreeParameter& f, double y) {
  return f.log ? std::exp(y) : y;
}

/// Every real value of the trial material: the fixed ones, then the free ones (fractions after
/// the parameter they refer to).
std::map<std::string, double> values_at(const CalibrationSetup& s, const std::vector<double>& x) {
  std::map<std::string, double> v = s.fixed;
  for (std::size_t i = 0; i < s.free.size(); ++i)
    if (s.free[i].fraction_of.empty()) v[s.free[i].name] = x[i];
  for (std::size_t i = 0; i < s.free.size(); ++i)
    if (!s.free[i].fraction_of.empty()) v[s.free[i].name] = x[i] * v.at(s.free[i].fraction_of);
  return v;
}

constitutive::MaterialPtr material_at(const CalibrationSetup& s, const std::vector<double>& x) {
  return constitutive::build_material(
      constitutive::material_values(s.model, values_at(s, x), s.texts, "calibration"));
}

double rms_of(const std::vector<double>& r) {
  double a = 0;
  for (double x : r)
    a += x * x;
  return r.empty() ? 0.0 : std::sqrt(a / double(r.size()));
}

} // namespace

double objective(const CalibrationSetup& setup, const std::vector<double>& x,
                 std::vector<double>* residuals, std::vector<PathFit>* paths) {
  constitutive::MaterialPtr mat;
  try {
    mat = material_at(setup, x);
  } catch (const InputError&) {
    return kPenalty; // outside the model's relations: never the optimum
  }
  const bool has_breakage = [&] {
    for (const auto& iv : mat->internals())
      if (iv.name == "breakage") return true;
    return false;
  }();
  if (residuals) residuals->clear();
  if (paths) paths->clear();
  double total = 0;
  for (const Path& path : setup.paths) {
    const Replay rep = replay(*mat, path, setup.forward);
    const std::size_t n = path.rows.size() - 1; // row 0 is the start
    const double w = 1.0 / std::sqrt(double(n));
    // The quantities each control measures (the control variable itself is not a residual).
    std::vector<
        std::pair<const char*, std::pair<const std::vector<double>*, const std::vector<double>*>>>
        q;
    const auto add = [&](const char* name, const std::vector<double>& m,
                         const std::vector<double>& o) {
      q.push_back({name, {&m, &o}});
    };
    const Rows& o = path.rows;
    const Rows& m = rep.rows;
    switch (path.control) {
    case Control::Isotropic:
      add("e", m.e, o.e);
      break;
    case Control::Oedometric:
      add("p", m.p, o.p);
      add("q", m.q, o.q);
      add("e", m.e, o.e);
      break;
    case Control::ProbeStress:
      add("eps_v", m.eps_v, o.eps_v);
      add("eps_q", m.eps_q, o.eps_q);
      break;
    case Control::ProbeStrain:
      add("q", m.q, o.q);
      add("p", m.p, o.p);
      add("eps_v", m.eps_v, o.eps_v);
      break;
    }
    if (has_breakage) add("breakage", m.breakage, o.breakage);
    PathFit pf;
    pf.name = path.name;
    pf.rows = n;
    pf.weight = w;
    double share = 0;
    for (const auto& [name, mo] : q) {
      const std::string nm = name;
      const double scale = nm == "e"       ? setup.scales.e
                           : nm == "eps_v" ? setup.scales.eps_v
                           : nm == "eps_q" ? setup.scales.eps_q
                           : nm == "p"     ? setup.scales.p
                           : nm == "q"     ? setup.scales.q
                                           : setup.scales.breakage;
      std::vector<double> r;
      for (std::size_t i = 1; i <= n; ++i)
        r.push_back(((*mo.first)[i] - (*mo.second)[i]) / scale);
      for (double ri : r) {
        share += w * w * ri * ri;
        if (residuals) residuals->push_back(w * ri);
      }
      pf.rms[nm] = rms_of(r);
    }
    total += share;
    pf.objective = share;
    if (paths) {
      pf.replay = rep;
      paths->push_back(std::move(pf));
    }
  }
  return std::isfinite(total) ? total : kPenalty;
}

namespace {

struct Context {
  const CalibrationSetup* setup;
  std::atomic<long>* evaluations; ///< every evaluation of the fit (all threads)
  long own = 0;                   ///< this optimisation's own (one thread)
};

double nlopt_objective(const std::vector<double>& y, std::vector<double>&, void* data) {
  auto* c = static_cast<Context*>(data);
  std::vector<double> x(y.size());
  for (std::size_t i = 0; i < y.size(); ++i)
    x[i] = from_var(c->setup->free[i], y[i]);
  ++*c->evaluations;
  ++c->own;
  return objective(*c->setup, x);
}

/// The radical inverse of i in base b (Halton).
double halton(unsigned i, unsigned b) {
  double f = 1, r = 0;
  while (i > 0) {
    f /= b;
    r += f * (i % b);
    i /= b;
  }
  return r;
}

constexpr unsigned kPrimes[] = {2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37, 41, 43, 47, 53};

/// One local optimisation from y0 in the box [lo, hi] (variables): BOBYQA, Sbplx if BOBYQA
/// fails.
StartResult local(const CalibrationSetup& s, const std::vector<double>& y0,
                  const std::vector<double>& lo, const std::vector<double>& hi,
                  std::atomic<long>& evals, nlopt::algorithm first = nlopt::LN_BOBYQA) {
  StartResult out;
  const std::size_t k = y0.size();
  // The start's own evaluations, both methods if BOBYQA fails (counted in its Context: the
  // shared total moves with the other threads' starts too).
  long own = 0;
  for (const nlopt::algorithm alg : {first, nlopt::LN_SBPLX}) {
    std::vector<double> y = y0;
    double f = kPenalty;
    Context ctx{&s, &evals};
    nlopt::opt o(alg, static_cast<unsigned>(k));
    o.set_lower_bounds(lo);
    o.set_upper_bounds(hi);
    o.set_min_objective(nlopt_objective, &ctx);
    o.set_xtol_rel(s.optimiser.tolerance);
    o.set_ftol_rel(s.optimiser.tolerance);
    o.set_maxeval(s.optimiser.max_evaluations);
    bool ok = true;
    try {
      o.optimize(y, f);
    } catch (const std::exception&) { // roundoff_limited and the like: keep the best point
      ok = o.last_optimum_value() < kPenalty;
      f = o.last_optimum_value();
    }
    out.end.resize(k);
    for (std::size_t i = 0; i < k; ++i)
      out.end[i] = y[i];
    out.objective = f;
    own += ctx.own;
    out.evaluations = static_cast<int>(own);
    out.method = alg == nlopt::LN_BOBYQA ? "bobyqa" : "sbplx";
    if (ok && f < kPenalty) break;
  }
  return out;
}

/// A start's result as bytes (MPI exchange): start, end (k each), objective, evaluations,
/// method.
std::string start_bytes(const StartResult& r) {
  std::string b;
  const auto put = [&b](const void* p, std::size_t n) { b.append(static_cast<const char*>(p), n); };
  put(r.start.data(), r.start.size() * sizeof(double));
  put(r.end.data(), r.end.size() * sizeof(double));
  put(&r.objective, sizeof r.objective);
  put(&r.evaluations, sizeof r.evaluations);
  b += r.method;
  return b;
}
StartResult start_from_bytes(const std::string& b, std::size_t k) {
  StartResult r;
  const std::size_t fixed = 2 * k * sizeof(double) + sizeof r.objective + sizeof r.evaluations;
  if (b.size() < fixed)
    throw NumericalError("calibration: a start's result was lost between ranks");
  std::size_t at = 0;
  const auto get = [&](void* p, std::size_t n) {
    std::memcpy(p, b.data() + at, n);
    at += n;
  };
  r.start.resize(k);
  r.end.resize(k);
  get(r.start.data(), k * sizeof(double));
  get(r.end.data(), k * sizeof(double));
  get(&r.objective, sizeof r.objective);
  get(&r.evaluations, sizeof r.evaluations);
  r.method = b.substr(at);
  return r;
}

} // namespace

FitResult calibrate(const CalibrationSetup& setup, const Log* log) {
  const auto& model = constitutive::material_model(setup.model);
  const ParamTable& table = model.table();
  const std::size_t k = setup.free.size();
  if (k == 0) throw InputError({"calibration", 0, 0}, "free", "", "no free parameter", "a list");
  if (setup.paths.empty())
    throw InputError({"calibration", 0, 0}, "data", "", "no path", "one or more paths");
  // Free parameters: declared by the model, numeric, bounds inside the declared ones.
  std::vector<double> lo(k), hi(k), y_start(k);
  for (std::size_t i = 0; i < k; ++i) {
    const FreeParameter& f = setup.free[i];
    const ParamSpec* spec = table.find(f.name);
    const std::string key = "free[" + std::to_string(i) + "]";
    if (!spec || (spec->kind != ParamKind::Real && spec->kind != ParamKind::Integer)) {
      std::string names;
      for (const auto& sp : table.specs())
        if (sp.kind == ParamKind::Real) names += (names.empty() ? "" : ", ") + sp.name;
      throw InputError({"calibration", 0, 0}, key + ".name", f.name,
                       "not a real parameter of model " + setup.model, "one of: " + names);
    }
    if (!(f.lo < f.hi))
      throw InputError({"calibration", 0, 0}, key + ".lo", fmt::format("{}", f.lo),
                       "lo must be below hi", fmt::format("lo < {}", f.hi));
    if (f.log && !(f.lo > 0))
      throw InputError({"calibration", 0, 0}, key + ".lo", fmt::format("{}", f.lo),
                       "a log-scaled parameter needs a positive lower bound",
                       "lo > 0, or scale: linear");
    if (f.fraction_of.empty()) {
      const auto outside = [&](double v) {
        const bool below = spec->lo_open ? !(v > spec->lo) : !(v >= spec->lo);
        const bool above = spec->hi_open ? !(v < spec->hi) : !(v <= spec->hi);
        return below || above;
      };
      if (outside(f.lo) || outside(f.hi))
        throw InputError({"calibration", 0, 0}, key, fmt::format("[{}, {}]", f.lo, f.hi),
                         "bounds outside the declared ones of " + f.name, spec->allowed());
    }
    lo[i] = to_var(f, f.lo);
    hi[i] = to_var(f, f.hi);
    // The start: the given value (for a fraction: of the parameter it refers to), else the
    // middle of the box.
    double v = 0;
    if (const auto it = setup.fixed.find(f.name); it != setup.fixed.end()) {
      v = it->second;
      if (!f.fraction_of.empty()) v /= setup.fixed.at(f.fraction_of);
      if (!(v >= f.lo && v <= f.hi))
        throw InputError({"calibration", 0, 0}, "material." + f.name, fmt::format("{}", it->second),
                         "start value outside the free bounds",
                         fmt::format("[{}, {}]", f.lo, f.hi));
      y_start[i] = to_var(f, v);
    } else {
      y_start[i] = 0.5 * (lo[i] + hi[i]);
    }
  }

  // Starts: the given values, then scrambled Halton points in the box (seeded).
  const int n_starts = std::max(1, setup.optimiser.starts);
  std::mt19937 rng(setup.optimiser.seed);
  std::uniform_real_distribution<double> u01(0, 1);
  std::vector<double> shift(k);
  for (auto& x : shift)
    x = u01(rng);
  std::vector<std::vector<double>> y0(std::size_t(n_starts), y_start);
  for (int s = 1; s < n_starts; ++s)
    for (std::size_t i = 0; i < k; ++i) {
      const double h = std::fmod(halton(unsigned(s), kPrimes[i % 16]) + shift[i], 1.0);
      y0[std::size_t(s)][i] = lo[i] + h * (hi[i] - lo[i]);
    }

  FitResult res;
  std::atomic<long> evals{0};
  res.starts.resize(std::size_t(n_starts));
  std::atomic<int> next{0}, done{0};
  // Progress over the starts, the cross-check and the profiles (each a unit), drawn by the
  // calling thread only.
  const double units = n_starts + (setup.optimiser.global_check ? 1 : 0) +
                       (setup.optimiser.profiles ? double(k) : 0);
  std::unique_ptr<Progress> progress;
  if (log) progress = std::make_unique<Progress>(*log, "calibrate", units);
  const std::thread::id caller = std::this_thread::get_id();
  // Under mpirun each rank runs the starts it owns (mpi::mine, round-robin), on its threads;
  // then every rank gets every start's result (bytes copied: the same for any rank count) and
  // goes on with the same cross-check, uncertainty and profiles.
  std::vector<int> owned;
  for (int s = 0; s < n_starts; ++s)
    if (mpi::mine(std::size_t(s))) owned.push_back(s);
  const int n_owned = int(owned.size());
  const auto worker = [&] {
    for (int q = next++; q < n_owned; q = next++) {
      const int s = owned[std::size_t(q)];
      StartResult r = local(setup, y0[std::size_t(s)], lo, hi, evals);
      r.start = y0[std::size_t(s)];
      res.starts[std::size_t(s)] = std::move(r);
      ++done;
      if (progress && std::this_thread::get_id() == caller) progress->update(done.load());
    }
  };
  const int nt = std::clamp(setup.optimiser.threads, 1, std::max(1, n_owned));
  std::vector<std::thread> pool;
  for (int t = 1; t < nt; ++t)
    pool.emplace_back(worker);
  worker();
  for (auto& t : pool)
    t.join();
  if (mpi::size() > 1) {
    std::vector<std::string> bytes(static_cast<std::size_t>(n_starts));
    for (int s : owned)
      bytes[std::size_t(s)] = start_bytes(res.starts[std::size_t(s)]);
    const std::vector<std::string> all = mpi::combine_bytes(bytes);
    for (int s = 0; s < n_starts; ++s)
      res.starts[std::size_t(s)] = start_from_bytes(all[std::size_t(s)], k);
  }
  // The evaluations so far: those of the starts, on every rank alike.
  long start_evals = 0;
  for (const auto& r : res.starts)
    start_evals += r.evaluations;
  evals = start_evals;

  if (setup.optimiser.global_check) {
    // CRS2 (controlled random search with local mutation, Kaelo & Ali 2006) over the box,
    // polished by BOBYQA: the cross-check that the multi-start has not missed a basin.
    nlopt::srand(setup.optimiser.seed);
    Context ctx{&setup, &evals};
    nlopt::opt g(nlopt::GN_CRS2_LM, static_cast<unsigned>(k));
    g.set_lower_bounds(lo);
    g.set_upper_bounds(hi);
    g.set_min_objective(nlopt_objective, &ctx);
    g.set_maxeval(setup.optimiser.max_evaluations);
    g.set_ftol_rel(1e-8);
    std::vector<double> y = y_start;
    double f = kPenalty;
    const long before = evals.load();
    try {
      g.optimize(y, f);
    } catch (const std::exception&) {
    }
    StartResult r = local(setup, y, lo, hi, evals);
    r.start = y_start;
    r.method = "crs2+" + r.method;
    r.evaluations += static_cast<int>(evals.load() - before) - r.evaluations;
    res.starts.push_back(std::move(r));
  }
  double units_done = n_starts + (setup.optimiser.global_check ? 1 : 0);
  if (progress) progress->update(units_done);
  for (auto& s : res.starts) // report values, not variables
    for (std::size_t i = 0; i < k; ++i) {
      s.start[i] = from_var(setup.free[i], s.start[i]);
      s.end[i] = from_var(setup.free[i], s.end[i]);
    }
  std::size_t best = 0;
  for (std::size_t s = 1; s < res.starts.size(); ++s)
    if (res.starts[s].objective < res.starts[best].objective) best = s;
  res.objective = res.starts[best].objective;
  // The same optimum: within 1e-6 relative, or (noise-free data) both below 1e-10 absolute.
  for (const auto& st : res.starts)
    if (st.objective - res.objective <= 1e-6 * res.objective + 1e-10) ++res.starts_at_optimum;
  res.evaluations = evals.load();

  const std::vector<double> x_best = res.starts[best].end;
  std::vector<double> y_best(k);
  for (std::size_t i = 0; i < k; ++i)
    y_best[i] = to_var(setup.free[i], x_best[i]);

  // Uncertainty: Jacobian of the residuals in the variables by central differences.
  std::vector<double> r0;
  (void)objective(setup, x_best, &r0, &res.paths);
  const std::size_t n = r0.size();
  res.n_residuals = n;
  Eigen::MatrixXd J(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(k));
  for (std::size_t i = 0; i < k; ++i) {
    const double h =
        1e-5 * std::max(1.0, std::abs(y_best[i])) * (setup.free[i].log ? 1.0 : (hi[i] - lo[i]));
    std::vector<double> xp = x_best, xm = x_best, rp, rm;
    xp[i] = from_var(setup.free[i], y_best[i] + h);
    xm[i] = from_var(setup.free[i], y_best[i] - h);
    (void)objective(setup, xp, &rp);
    (void)objective(setup, xm, &rm);
    for (std::size_t j = 0; j < n; ++j)
      J(long(j), long(i)) = (j < rp.size() && j < rm.size()) ? (rp[j] - rm[j]) / (2 * h) : 0.0;
  }
  const double dof = std::max(1.0, double(n) - double(k));
  res.residual_variance = res.objective / dof;
  const Eigen::MatrixXd A = J.transpose() * J;
  // Scaled to unit diagonal for the condition number (the variables' units drop out).
  Eigen::VectorXd d = A.diagonal().cwiseSqrt();
  std::vector<bool> insensitive(k, false);
  double dmax = d.maxCoeff();
  // A parameter whose effect on the weighted residuals (per unit of its optimisation variable,
  // log for most: per relative change) is below a millionth of the largest one's is taken as
  // one the data do not see (round-off in the driver's held conditions gives ~1e-9).
  for (std::size_t i = 0; i < k; ++i)
    insensitive[i] = !(d[long(i)] > 1e-6 * dmax);
  Eigen::MatrixXd As = A;
  for (long i = 0; i < long(k); ++i)
    for (long j = 0; j < long(k); ++j)
      As(i, j) = (d[i] > 0 && d[j] > 0) ? A(i, j) / (d[i] * d[j]) : (i == j ? 1.0 : 0.0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(As);
  const double emin = std::max(eig.eigenvalues().minCoeff(), 0.0);
  res.condition_number =
      emin > 0 ? eig.eigenvalues().maxCoeff() / emin : std::numeric_limits<double>::infinity();
  // Heteroscedasticity-consistent (sandwich) covariance, HC1 (White 1980; MacKinnon & White
  // 1985): (J^T J)^+ J^T diag(r^2) J (J^T J)^+ n / (n - k). The quantities of a path (void ratio,
  // strains, breakage) carry errors of different size in their scales, so one pooled residual
  // variance s^2 (J^T J)^+ would give some intervals too narrow and others too wide.
  const Eigen::MatrixXd Ainv = A.completeOrthogonalDecomposition().pseudoInverse();
  Eigen::MatrixXd meat = Eigen::MatrixXd::Zero(A.rows(), A.cols());
  for (std::size_t j = 0; j < n; ++j) {
    const Eigen::VectorXd g = J.row(static_cast<Eigen::Index>(j)).transpose();
    meat += (r0[j] * r0[j]) * (g * g.transpose());
  }
  const Eigen::MatrixXd cov_y = (double(n) / dof) * (Ainv * meat * Ainv);
  const boost::math::students_t t_dist(dof);
  const double t95 = boost::math::quantile(t_dist, 0.975);
  res.names.clear();
  for (std::size_t i = 0; i < k; ++i) {
    const FreeParameter& f = setup.free[i];
    res.names.push_back(f.name);
    const double sy = std::sqrt(std::max(cov_y(long(i), long(i)), 0.0));
    const double ref = f.fraction_of.empty() ? 1.0 : values_at(setup, x_best).at(f.fraction_of);
    const double est = x_best[i] * ref;
    res.estimate.push_back(est);
    if (insensitive[i]) {
      res.lower.push_back(-std::numeric_limits<double>::infinity());
      res.upper.push_back(std::numeric_limits<double>::infinity());
      res.standard_error.push_back(std::numeric_limits<double>::infinity());
    } else {
      // Interval in the variable (log: multiplicative), mapped back; the fraction's reference
      // taken at its estimate.
      res.lower.push_back(from_var(f, y_best[i] - t95 * sy) * ref);
      res.upper.push_back(from_var(f, y_best[i] + t95 * sy) * ref);
      res.standard_error.push_back(f.log ? est * sy : sy * ref);
    }
  }
  res.correlation.assign(k, std::vector<double>(k, 0.0));
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = 0; j < k; ++j) {
      const double a = cov_y(long(i), long(i)), b = cov_y(long(j), long(j));
      res.correlation[i][j] =
          (a > 0 && b > 0) ? cov_y(long(i), long(j)) / std::sqrt(a * b) : (i == j ? 1.0 : 0.0);
    }

  // What the data cannot pin, in words.
  for (std::size_t i = 0; i < k; ++i) {
    const FreeParameter& f = setup.free[i];
    if (insensitive[i]) {
      res.warnings.push_back(f.name + " is not identified by these paths: the objective does "
                                      "not depend on it (its estimate is its start value)");
      continue;
    }
    const double lo_v = from_var(f, lo[i]), hi_v = from_var(f, hi[i]);
    const double ref = f.fraction_of.empty() ? 1.0 : values_at(setup, x_best).at(f.fraction_of);
    if (res.lower[i] <= lo_v * ref || res.upper[i] >= hi_v * ref)
      res.warnings.push_back(fmt::format("{} is poorly identified: its 95 % interval [{:.4g}, "
                                         "{:.4g}] reaches the free bounds [{:.4g}, {:.4g}]",
                                         f.name, res.lower[i], res.upper[i], lo_v * ref,
                                         hi_v * ref));
  }
  for (std::size_t i = 0; i < k; ++i)
    for (std::size_t j = i + 1; j < k; ++j)
      if (!insensitive[i] && !insensitive[j] && std::abs(res.correlation[i][j]) > 0.99)
        res.warnings.push_back(fmt::format(
            "{} and {} are strongly correlated (r = {:.3f}): the paths pin a combination of them",
            res.names[i], res.names[j], res.correlation[i][j]));
  if (res.condition_number > 1e10 && std::isfinite(res.condition_number)) {
    const Eigen::VectorXd v = eig.eigenvectors().col(0);
    std::string dir;
    for (std::size_t i = 0; i < k; ++i)
      if (std::abs(v[long(i)]) > 0.1)
        dir += fmt::format("{}{:+.2f} {}", dir.empty() ? "" : " ", v[long(i)], res.names[i]);
    res.warnings.push_back(fmt::format("near-singular direction (condition number {:.3g}): {} "
                                       "(in the optimisation variables)",
                                       res.condition_number, dir));
  }
  if (res.starts_at_optimum * 10 < res.starts.size() * 9)
    res.warnings.push_back(fmt::format("only {} of {} starts reached the best objective: the "
                                       "objective has other minima in the box",
                                       res.starts_at_optimum, res.starts.size()));
  if (setup.optimiser.profiles && k > 0) {
    // Profiles: along each variable, the others re-optimised (BOBYQA from the optimum's values).
    // s^2 floored at 1e-14 (residuals of 1e-7 of their scales): noise-free data have s^2 near
    // zero, where differences of round-off would count as significant.
    const double s2 = std::max(res.residual_variance, 1e-14);
    for (std::size_t i = 0; i < k; ++i) {
      Profile pr;
      std::vector<double> ys;
      for (int side : {-1, 1})
        for (double frac : {1.0 / 32, 1.0 / 16, 1.0 / 8, 1.0 / 4, 1.0 / 2, 1.0})
          ys.push_back(y_best[i] + frac * ((side < 0 ? lo[i] : hi[i]) - y_best[i]));
      std::sort(ys.begin(), ys.end());
      for (double yi : ys) {
        double f = kPenalty;
        if (k == 1) {
          std::vector<double> x = x_best;
          x[0] = from_var(setup.free[0], yi);
          f = objective(setup, x);
          ++evals;
        } else {
          // The sub-problem over the others: a setup whose free list lacks i, with i fixed.
          CalibrationSetup sub = setup;
          sub.free.erase(sub.free.begin() + static_cast<std::ptrdiff_t>(i));
          const FreeParameter& fi = setup.free[i];
          std::vector<double> y0s, los, his;
          for (std::size_t j = 0; j < k; ++j)
            if (j != i) {
              y0s.push_back(y_best[j]);
              los.push_back(lo[j]);
              his.push_back(hi[j]);
            }
          // Fixed: the free one's value (a fraction keeps its reference free or fixed).
          std::map<std::string, double> fixed = setup.fixed;
          const double xi = from_var(fi, yi);
          if (fi.fraction_of.empty()) {
            fixed[fi.name] = xi;
          } else {
            // Express the fixed fraction through a pseudo-reference: keep it as a fraction by
            // turning the others' values into fixed ones where needed.
            fixed[fi.name] = xi * values_at(setup, x_best).at(fi.fraction_of);
          }
          sub.fixed = fixed;
          sub.optimiser.max_evaluations = std::min(setup.optimiser.max_evaluations, 500);
          const StartResult r = local(sub, y0s, los, his, evals);
          f = r.objective;
        }
        pr.value.push_back(from_var(setup.free[i], yi) *
                           (setup.free[i].fraction_of.empty()
                                ? 1.0
                                : values_at(setup, x_best).at(setup.free[i].fraction_of)));
        pr.objective.push_back(f);
        pr.delta.push_back((f - res.objective) / s2);
      }
      const std::size_t half = pr.delta.size() / 2;
      double below = 0, above = 0;
      for (std::size_t j = 0; j < half; ++j)
        below = std::max(below, pr.delta[j]);
      for (std::size_t j = half; j < pr.delta.size(); ++j)
        above = std::max(above, pr.delta[j]);
      pr.bounded_below = below >= 3.84;
      pr.bounded_above = above >= 3.84;
      if (!insensitive[i] && (!pr.bounded_below || !pr.bounded_above))
        res.warnings.push_back(fmt::format(
            "{}: the profile of the objective stays within the 95 % level (chi^2_1 = 3.84) up "
            "to the {} bound{}: the data do not bound it there",
            setup.free[i].name,
            !pr.bounded_below && !pr.bounded_above ? "lower and the upper"
            : !pr.bounded_below                    ? "lower"
                                                   : "upper",
            !pr.bounded_below && !pr.bounded_above ? "s" : ""));
      res.profiles.push_back(std::move(pr));
      if (progress) progress->update(++units_done);
    }
  }
  if (progress) progress->finish();
  res.evaluations = evals.load();
  res.values = values_at(setup, x_best);
  return res;
}

} // namespace clastic::calibration
