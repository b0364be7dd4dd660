# Expected tail p-values for rewardlab's rank tests, from scipy (an independent implementation):
# the normal approximation's p far in its tail (down to 1e-300), where 1 - cdf loses every digit.
import json, numpy as np, scipy, scipy.stats as st, warnings
warnings.simplefilter("ignore")
rng = np.random.default_rng(2026)
cases = []
def w(x, y, note):
    r = st.wilcoxon(x, y)
    cases.append({"test": "wilcoxon", "x": list(map(float, x)), "y": list(map(float, y)),
                  "statistic": float(r.statistic), "p": float(r.pvalue), "note": note})
def m(x, y, note):
    r = st.mannwhitneyu(x, y)
    cases.append({"test": "mannwhitneyu", "x": list(map(float, x)), "y": list(map(float, y)),
                  "statistic": float(r.statistic), "p": float(r.pvalue), "note": note})
# Paired: every difference positive, n = 160 (the pooled demonstrations), with and without ties.
x = rng.normal(30, 10, 160); w(x + rng.uniform(1, 5, 160), x, "n = 160, every difference positive")
x = np.round(rng.normal(30, 10, 160)); w(x + np.round(rng.uniform(1, 5, 160)), x, "n = 160, every difference positive, ties")
x = rng.normal(30, 10, 120); d = rng.normal(2, 1, 120); w(x + d, x, "n = 120, mostly positive")
# Two samples wholly apart: p far in the tail, down to about 1e-300.
for n in [20, 60, 200, 700, 1300]:
    a = rng.normal(0, 1, n); b = rng.normal(100, 1, n)
    m(a, b, f"n = {n} each, wholly apart")
z = np.concatenate([np.linspace(0, 8, 9), np.linspace(10, 37, 10)])
json.dump({"about": f"scipy {scipy.__version__}: scipy.stats.wilcoxon(x, y) and mannwhitneyu(x, y), two-sided, default arguments; and scipy.stats.norm.sf(z) for the normal tail",
           "cases": cases,
           "normal_sf": [{"z": float(v), "sf": float(st.norm.sf(v))} for v in z]},
          open("rank_tails.json", "w"), indent=1)
