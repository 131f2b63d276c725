#!/usr/bin/python3
"""Sampling bias of the two Weibull estimators, computed independently with NumPy, for the
tolerances of tests/dem/test_weibull.cpp and the table in docs/grains.md.

R samples of N strengths from Weibull(m = 2.8, sigma0 = 1) (NumPy's generator, not ours).
rank: least squares of ln(-ln P_s,i) on ln sigma_i, P_s,i = i / (N + 1), i = 1 strongest.
mle:  Newton on the likelihood equation sum x^m ln x / sum x^m - 1/m - mean ln x = 0.
Prints mean and standard deviation of m_hat / m and the mean of ln sigma0_hat for each N.
Run: /usr/bin/python3 THIS_FILE
"""
import numpy as np

rng = np.random.default_rng(20240601)
m_true, R = 2.8, 20000
for N in (30, 100):
    x = np.sort(rng.weibull(m_true, size=(R, N)), axis=1)[:, ::-1]  # strongest first
    lx = np.log(x)
    y = np.log(-np.log(np.arange(1, N + 1) / (N + 1)))
    xc = lx - lx.mean(axis=1, keepdims=True)
    m_rank = (xc * (y - y.mean())).sum(axis=1) / (xc * xc).sum(axis=1)
    ln_s_rank = lx.mean(axis=1) - y.mean() / m_rank
    m = np.full(R, m_true)
    for _ in range(60):  # Newton, from the true value: converges in a few steps
        w = np.exp(m[:, None] * (lx - lx.max(axis=1, keepdims=True)))
        s0, s1, s2 = w.sum(1), (w * lx).sum(1), (w * lx * lx).sum(1)
        g = s1 / s0 - 1 / m - lx.mean(1)
        dg = s2 / s0 - (s1 / s0) ** 2 + 1 / m ** 2
        m = m - g / dg
    w = np.exp(m[:, None] * lx)
    ln_s_mle = np.log(w.mean(axis=1)) / m
    print(f"N={N:4d}  rank m/m0 mean {np.mean(m_rank / m_true):.4f} sd {np.std(m_rank / m_true):.4f}"
          f"  ln s0 {np.mean(ln_s_rank):+.5f} | mle m/m0 mean {np.mean(m / m_true):.4f}"
          f" sd {np.std(m / m_true):.4f}  ln s0 {np.mean(ln_s_mle):+.5f}")
