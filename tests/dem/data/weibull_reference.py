#!/usr/bin/python3
"""Reference values for tests/dem/test_weibull.cpp, computed independently with SciPy.

Data: the 23 ball-bearing fatigue lives of Lieblein & Zelen (1956), J. Res. NBS 57(5), in
millions of revolutions, a standard Weibull example (Lawless 2003, Statistical Models and Methods
for Lifetime Data, gives the MLE shape 2.102 and scale 81.88 for it).

Prints: the maximum-likelihood (m, sigma0) from scipy.stats.weibull_min.fit with the location
fixed at 0, refined by brentq on the likelihood equation; the 95 % profile-likelihood (likelihood-ratio) intervals of m and sigma0, found with
scipy.optimize (brentq on the profile, the inner maximisation by minimize_scalar); and the rank
fit (P_s,i = i / (N + 1), i = 1 strongest) by numpy.polyfit. Run: /usr/bin/python3 THIS_FILE
"""
import numpy as np
from scipy import optimize, stats

x = np.array([17.88, 28.92, 33.00, 41.52, 42.12, 45.60, 48.48, 51.84, 51.96, 54.12, 55.56,
              67.80, 68.64, 68.64, 68.88, 84.12, 93.12, 98.64, 105.12, 105.84, 127.92, 128.04,
              173.40])
n = len(x)


def loglik(m, s):
    return np.sum(stats.weibull_min.logpdf(x, m, loc=0, scale=s))


# scipy's general-purpose fit, refined to machine precision by solving the likelihood equation
# for m: sum x^m ln x / sum x^m - 1/m - mean ln x = 0 (the score of the profile likelihood).
m_fit, _, _ = stats.weibull_min.fit(x, floc=0)
lx = np.log(x)
m_hat = optimize.brentq(lambda m: np.sum(x ** m * lx) / np.sum(x ** m) - 1 / m - lx.mean(),
                        0.5 * m_fit, 2 * m_fit, xtol=1e-14)
assert abs(m_hat - m_fit) < 1e-3 * m_hat
s_hat = np.mean(x ** m_hat) ** (1 / m_hat)
lmax = loglik(m_hat, s_hat)
cut = lmax - 0.5 * stats.chi2.ppf(0.95, 1)


def prof_m(m):  # scale maximised out in closed form
    s = np.mean(x ** m) ** (1 / m)
    return loglik(m, s)


def prof_s(s):  # shape maximised out numerically
    r = optimize.minimize_scalar(lambda lm: -loglik(np.exp(lm), s), bounds=(-5, 5),
                                 method="bounded", options={"xatol": 1e-12})
    return -r.fun


m_lo = optimize.brentq(lambda m: prof_m(m) - cut, 0.3 * m_hat, m_hat, xtol=1e-13)
m_hi = optimize.brentq(lambda m: prof_m(m) - cut, m_hat, 3 * m_hat, xtol=1e-13)
s_lo = optimize.brentq(lambda s: prof_s(s) - cut, 0.5 * s_hat, s_hat, xtol=1e-11)
s_hi = optimize.brentq(lambda s: prof_s(s) - cut, s_hat, 2 * s_hat, xtol=1e-11)

xs = np.sort(x)[::-1]
ps = np.arange(1, n + 1) / (n + 1)
slope, icpt = np.polyfit(np.log(xs), np.log(-np.log(ps)), 1)
r2 = np.corrcoef(np.log(xs), np.log(-np.log(ps)))[0, 1] ** 2

print(f"mle m      {m_hat:.10f}")
print(f"mle sigma0 {s_hat:.10f}")
print(f"loglik     {lmax:.10f}")
print(f"m 95% CI   [{m_lo:.10f}, {m_hi:.10f}]")
print(f"s0 95% CI  [{s_lo:.10f}, {s_hi:.10f}]")
print(f"rank m     {slope:.10f}")
print(f"rank s0    {np.exp(-icpt / slope):.10f}")
print(f"rank R^2   {r2:.10f}")
