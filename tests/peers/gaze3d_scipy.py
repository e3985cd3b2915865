"""Peer for tests/gaze3d_stats.rs: scipy.stats and numpy on the same data.

Reads {"samples": [[...], ...], "anova": [[[...], ...], ...], "pairs": [[[x...], [y...]], ...]}
and writes, per entry, mean/std (ddof=1) and normaltest (K2, p); f_oneway (F, p);
spearmanr (rho, p).
"""
import json
import sys

import numpy as np
from scipy import stats

request = json.load(sys.stdin)
out = {"summary": [], "normal": [], "anova": [], "spearman": []}
for values in request["samples"]:
    a = np.asarray(values, dtype=float)
    out["summary"].append([float(np.mean(a)), float(np.std(a, ddof=1))])
    k2, p = stats.normaltest(a)
    out["normal"].append([float(k2), float(p)])
for groups in request["anova"]:
    f, p = stats.f_oneway(*[np.asarray(g, dtype=float) for g in groups])
    out["anova"].append([float(f), float(p)])
for x, y in request["pairs"]:
    r = stats.spearmanr(x, y)
    out["spearman"].append([float(r.statistic), float(r.pvalue)])
if "trials" in request:
    # The paper's protocol, independently: drop the first 10 of 50, average 40.
    trials = request["trials"]
    truth = np.array([t["truth"] for t in trials])
    est = np.array([np.mean(np.array(t["samples"])[10:], axis=0) for t in trials])
    err = est - truth
    euclid = np.linalg.norm(err, axis=1)
    subjects = sorted({t["subject"] for t in trials})
    groups = [euclid[[t["subject"] == s for t in trials]] for s in subjects]
    out["protocol"] = {
        "euclid": euclid.tolist(),
        "summary": [float(np.mean(euclid)), float(np.std(euclid, ddof=1))],
        "axis": [[float(np.mean(err[:, i])), float(np.std(err[:, i], ddof=1))] for i in range(3)],
        "normal": [float(v) for v in stats.normaltest(euclid)],
        "anova": [float(v) for v in stats.f_oneway(*groups)],
        "spearman": [[float(v) for v in stats.spearmanr(truth[:, i], err[:, i])] for i in range(3)],
    }
json.dump(out, sys.stdout)
