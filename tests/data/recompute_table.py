# The export's results table recomputed from its own CSVs with scipy, an implementation apart
# from rewardlab's: every line's medians, statistic and p. Prints one line per disagreement
# and exits 1 if there is any; prints "checked N lines" otherwise.
# Usage: python3 recompute_table.py EXPORT_FOLDER
import csv, re, sys
import numpy as np
import scipy.stats as st

folder = sys.argv[1]
read = lambda name: list(csv.DictReader(open(f"{folder}/{name}.csv", encoding="utf-8")))
measures, ratings, tests = read("measures"), read("ratings"), read("tests")
value = {(m["participant"], m["phase"], m["metric"]): float(m["value"]) for m in measures}
group = {m["participant"]: m["group"] for m in measures}
errors = {}
for r in ratings:
    errors.setdefault((r["participant"], r["phase"]), {})[int(r["pair"])] = float(r["abs_error"])

def close(a, b, what, line):
    if a == "" and b is None:
        return True
    if a == "" or b is None or not np.isclose(float(a), b, rtol=1e-9, atol=1e-12):
        print(f"line {line}: {what} exported {a!r}, scipy {b!r}")
        return False
    return True

bad = 0
for t in tests:
    before, after = re.match(r".*: (\S+) → (\S+) ", t["comparison"]).groups()
    metric, test = t["metric"], t["test"]
    people = sorted(p for p in group if (p, before, metric) in value and (p, after, metric) in value)
    if test == "wilcoxon_pooled_demos":
        mine = [p for p in people if group[p] == t["group"]]
        x = [errors[(p, before)][k] for p in mine for k in sorted(errors[(p, before)])]
        y = [errors[(p, after)][k] for p in mine for k in sorted(errors[(p, after)])]
        r = st.wilcoxon(x, y)
        med = (np.median(x), np.median(y))
    elif test == "wilcoxon":
        mine = [p for p in people if group[p] == t["group"]]
        x = [value[(p, before, metric)] for p in mine]
        y = [value[(p, after, metric)] for p in mine]
        r = st.wilcoxon(x, y)
        med = (np.median(x), np.median(y))
    else:
        change = lambda g: [value[(p, after, metric)] - value[(p, before, metric)] for p in people if group[p] == g]
        x, y = change("target"), change("control")
        r = st.mannwhitneyu(x, y)
        med = (np.median(x), np.median(y))
    ok = close(t["median_before"], med[0], "median_before", t["line"])
    ok &= close(t["median_after"], med[1], "median_after", t["line"])
    ok &= close(t["statistic"], float(r.statistic), "statistic", t["line"])
    ok &= close(t["p"], float(r.pvalue), "p", t["line"])
    bad += not ok
print(f"checked {len(tests)} lines")
sys.exit(1 if bad else 0)
