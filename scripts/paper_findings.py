#!/usr/bin/python3
"""The paper's findings (Zou et al. Sect. 3.4 and 5, (i)-(viii)) beside the
numbers measured in a scripts/reproduce-paper.sh output directory: one row
per finding with the paper's statement, the run's measurement, the criterion
and a verdict (agree, differs, or not run). Writes OUTDIR/findings.json and
OUTDIR/findings.md (a Markdown table) and prints the table.

Each criterion is the paper's own number with the slack stated in the row
(e.g. "within a factor 1.5 of the paper's ~35%"), because the paper quotes
approximate values from one simulation; the measured values are printed so a
reader can judge a different slack. The verdict says whether twmock on this
galaxy shows the paper's finding, not whether twmock is right: docs/
REPRODUCTION.md explains each "differs".

    /usr/bin/python3 scripts/paper_findings.py OUTDIR [--mode full|quick]
"""
import argparse
import csv
import json
import math
import os
import statistics as st
from collections import defaultdict

import numpy as np

import twplot as tp

FINDINGS = []


class NotRun(Exception):
    pass


def finding(fn):
    FINDINGS.append(fn)
    return fn


class Out:
    def __init__(self, path):
        self.path = path
        self.status = {}
        with open(os.path.join(path, "status.tsv"), newline="") as f:
            for r in csv.DictReader(f, delimiter="\t"):
                self.status[r["step"]] = r

    def run(self, name):
        s = self.status.get(name)
        if s is None:
            raise NotRun(f"run {name} was not made")
        if s["rc"] != "0":
            raise NotRun(f"run {name} failed: {s['message']}")
        return os.path.join(self.path, "runs", name)

    def csv(self, name, file="results.csv"):
        path = os.path.join(self.run(name), file)
        with open(path, newline="") as f:
            return list(csv.DictReader(f))


def in_box(phi, incl):
    """The paper's optimal region (Sect. 4.6): 10 <~ phi <~ 75 or 105 <~ phi <~ 170, 15 <~ i <~ 70."""
    return (10 <= phi <= 75 or 105 <= phi <= 170) and 15 <= incl <= 70


def f(row, key):
    v = row.get(key, "")
    return None if v == "" else float(v)


def pct(x, digits=1):
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{100 * x:+.{digits}f}%"


def apct(x, digits=1):
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{100 * x:.{digits}f}%"


def median(xs):
    return st.median(xs) if xs else math.nan


def quantile(xs, q):
    return float(np.percentile(xs, q)) if xs else math.nan


def row(fid, topic, paper, measured, ok, criterion, figure=""):
    return {"id": fid, "topic": topic, "paper": paper, "twmock": measured,
            "verdict": "agree" if ok else "differs", "criterion": criterion, "figure": figure}


def by_view(rows, method, extra=()):
    """{(phi, incl, *extra values): row} for one method."""
    out = {}
    for r in rows:
        if r["method"] == method:
            out[(float(r["phi_bar"]), float(r["incl"])) + tuple(r[k] for k in extra)] = r
    return out


@finding
def xc_vsys(o):
    rows = o.csv("xc_vsys")
    cfg = tp.config(o.run("xc_vsys"))
    spaxel = cfg["observation"]["spaxel_arcsec"] * tp.kpc_per_arcsec(cfg["observation"]["distance_mpc"])
    # The paper's estimator is the box fit (tw.xc_vsys.mode paper_box); twmock's
    # default (light) is reported beside it in 3.4b.
    modes = by_view(rows, "tw_average", ("tw.xc_vsys.mode",))
    fit = {k: r for k, r in modes.items() if k[2] == "paper_box"}
    light = {k[:2]: r for k, r in modes.items() if k[2] == "light"}
    fixed = {k[:2]: r for k, r in modes.items() if k[2] == "fixed"}
    box = [(k, r) for k, r in fit.items() if in_box(k[0], k[1]) and f(r, "xc") is not None]
    xc = [abs(f(r, "xc")) / spaxel for _, r in box]
    vs = [abs(f(r, "vsys")) for _, r in box]
    rng = cfg["tw"]["xc_vsys"]
    bound = sum(1 for _, r in box if abs(abs(f(r, "xc")) * 1e3 - rng["xc_range_pc"][1]) < 1
                or abs(abs(f(r, "vsys")) - rng["vsys_range_kms"][1]) < 1e-3)
    def changes(fitted):
        out = []
        for k in (k for k, _ in box):
            r, o0 = fitted.get(k[:2] if fitted is light else k), fixed.get(k[:2])
            if r is not None and o0 is not None and f(o0, "omega_p") and f(r, "omega_p") is not None:
                out.append(abs(f(r, "omega_p") - f(o0, "omega_p")) / f(o0, "omega_p"))
        return out
    ch, ch_light = changes(fit), changes(light)
    n = len(box)
    yield row("3.4a", "Xc, Vsys fitted offsets (in-box views)",
              "Vsys <~ 8 km/s, Xc <~ 1 spaxel (always <~ 2)",
              f"max |Vsys| {max(vs, default=math.nan):.1f} km/s, max |Xc| {max(xc, default=math.nan):.2f} spaxel, "
              f"median |Xc| {median(xc):.2f}; {bound} of {n} views on a bound of the search range",
              n > 0 and max(xc) <= 2 and median(xc) <= 1 and sum(v <= 8 for v in vs) >= 0.9 * n,
              "|Xc| <= 2 spaxels in every in-box view ('always'), median |Xc| <= 1, |Vsys| <= 8 km/s in >= 90% "
              "('generally')", "fig06_xc_vsys.png")
    yield row("3.4b", "Omega_p change from the offsets (TW averaging, in-box views)", "<~ 3%",
              f"median {apct(median(ch))}, max {apct(max(ch, default=math.nan))}; {sum(c > 0.03 for c in ch)} of "
              f"{len(ch)} views > 3% (paper box); light (twmock's default): median {apct(median(ch_light))}, max "
              f"{apct(max(ch_light, default=math.nan))}", len(ch) > 0 and max(ch) <= 0.03, "every in-box view <= 3%",
              "fig07_xc_vsys_change.png")


def face_on_re(o):
    """Projected half-light radius from the face-on map of the views run (kpc)."""
    run = o.run("views")
    res = tp.where(tp.read_csv(os.path.join(run, "results.csv")), phi_bar=0, incl=0)
    m = tp.map_of_task(run, res[0]["task"])
    fl = np.clip(m["flux"], 0, None)
    ny, nx = fl.shape
    e = m["extent"]
    d = (e[1] - e[0]) / nx
    X, Y = np.meshgrid(e[0] + d * (np.arange(nx) + 0.5), e[2] + d * (np.arange(ny) + 0.5))
    r = np.hypot(X, Y).ravel() * tp.kpc_per_arcsec(m["header"]["DISTMPC"])
    order = np.argsort(r)
    cum = np.cumsum(fl.ravel()[order])
    return float(r[order][np.searchsorted(cum, 0.5 * cum[-1])])


@finding
def convergence(o):
    slits = [s for s in o.csv("convergence", "slits.csv") if s["inner"] == "1"]
    slits = [s for s in tp.used_slits(slits)]
    d_om = median([f(s, "converge_dist_kpc") for s in slits if f(s, "converge_dist_kpc") is not None])
    d_num = median([f(s, "converge_dist_num_kpc") for s in slits if f(s, "converge_dist_num_kpc") is not None])
    d_den = median([f(s, "converge_dist_den_kpc") for s in slits if f(s, "converge_dist_den_kpc") is not None])
    re = face_on_re(o)
    d_int = min(d_num, d_den)
    yield row("(i)a", "Omega_p converges before the two integrals", "Omega_p by ~3 kpc, integrals by ~8 kpc",
              f"median over {len(slits)} inner slits: Omega_p {d_om:.1f} kpc, int V Sigma {d_num:.1f} kpc, "
              f"int X Sigma {d_den:.1f} kpc", d_om < 0.75 * d_int,
              "Omega_p distance < 0.75 x the smaller integral distance (paper: 0.4)", "fig08_convergence.png")
    yield row("(i)b", "Omega_p convergence distance in Re", "~3 kpc = 1.3 Re (Re = 2.4 kpc)",
              f"{d_om:.1f} kpc = {d_om / re:.2f} Re (face-on Re {re:.2f} kpc)",
              1.3 / 1.5 <= d_om / re <= 1.3 * 1.5, "within a factor 1.5 of 1.3 Re", "fig08_convergence.png")
    yield row("(i)c", "integrals' convergence distance in Re", "~8 kpc = 3.3 Re",
              f"{d_int:.1f} kpc = {d_int / re:.2f} Re", 3.3 / 1.5 <= d_int / re <= 3.3 * 1.5,
              "within a factor 1.5 of 3.3 Re", "fig08_convergence.png")


@finding
def slit_selection(o):
    rows = o.csv("slit_selection")
    views = defaultdict(dict)
    for r in rows:
        views[(float(r["phi_bar"]), float(r["incl"]), r["method"])][r["tw.slits"]] = r
    d_all, err_in, err_all, d_fit = [], [], [], []
    for (phi, incl, method), v in views.items():
        if not in_box(phi, incl) or "inner" not in v or "all" not in v:
            continue
        e_in, e_all = f(v["inner"], "rel_error"), f(v["all"], "rel_error")
        if method == "tw_average" and e_in is not None and e_all is not None:
            d_all.append(e_all - e_in)
            err_in.append(abs(e_in))
            err_all.append(abs(e_all))
        fit = views.get((phi, incl, "tw_fit"), {}).get("inner")
        if method == "tw_average" and fit is not None and e_in is not None and f(fit, "rel_error") is not None:
            d_fit.append(f(fit, "rel_error") - e_in)
    n = len(d_all)
    frac = sum(x < 0 for x in d_all) / n if n else math.nan
    yield row("(ii)a", "all slits biased low against inner slits (TW averaging, in-box views)",
              "all slits > 5% low, inner ~5% low (phi 45, i 45)",
              f"all - inner: median {pct(median(d_all))}, lower in {sum(x < 0 for x in d_all)} of {n} views",
              n > 0 and median(d_all) < 0 and frac >= 2 / 3, "median < 0 and lower in >= 2/3 of the views",
              "fig09_slit_comparison.png")
    yield row("(ii)b", "inner slits accurate, outer slits worse", "inner within ~5%",
              f"median |error|: inner {apct(median(err_in))}, all {apct(median(err_all))}",
              n > 0 and median(err_in) <= 0.05 and median(err_all) > median(err_in),
              "inner median |error| <= 5% and all-slit median |error| larger", "fig09_slit_comparison.png")
    yield row("(ii)c", "TW fitting lower than TW averaging (inner slits, in-box views)", "slightly lower",
              f"fit - average: median {pct(median(d_fit), 2)}, lower in {sum(x < 0 for x in d_fit)} of {len(d_fit)}",
              len(d_fit) > 0 and median(d_fit) < 0 and sum(x < 0 for x in d_fit) >= 2 / 3 * len(d_fit),
              "median < 0 and lower in >= 2/3 of the views ('systematically')", "fig09_slit_comparison.png")
    cfg = tp.config(o.run("slit_selection"))
    if not cfg["model"]["spiral"]["enabled"] or cfg["snapshot"]["path"]:
        yield {"id": "(ii)d", "topic": "outer slits pulled toward the spiral's pattern speed",
               "paper": "outer slits tend to Omega_spiral ~ 21", "twmock": "slit_selection ran without the model's "
               "spiral (or on a snapshot of unknown spiral speed)", "verdict": "not run", "criterion": "",
               "figure": "fig09_slit_comparison.png"}
        return
    om_b, om_s = cfg["model"]["omega_bar_kms_kpc"], cfg["model"]["spiral"]["omega_kms_kpc"]
    sp = [s for s in o.csv("slit_selection", "slits.csv") if s["tw.slits"] == "all"
          and float(s["phi_bar"]) == 45 and float(s["incl"]) == 45]
    # The paper's "three outer slits" (Figs. 8-9): the three offsets just beyond the inner ones; their
    # Omega_p "systematically decreases" with offset and "slowly tends to Omega_spiral".
    beyond = sorted({round(abs(float(s["offset_arcsec"])), 6) for s in sp if s["inner"] == "0"})[:3]
    means = []
    for b in beyond:
        oms = [f(s, "omega_p") for s in sp if round(abs(float(s["offset_arcsec"])), 6) == b
               and f(s, "omega_p") is not None]
        means.append(st.mean(oms) if oms else math.nan)
    inner = [f(s, "omega_p") for s in sp if s["inner"] == "1" and f(s, "omega_p") is not None]
    ok = (len(means) == 3 and all(a > b for a, b in zip(means, means[1:]))
          and abs(means[-1] - om_s) < abs(means[-1] - om_b))
    yield row("(ii)d", "the three outer slit offsets pulled toward the spiral's pattern speed (spiral on, "
              "phi 45, i 45)", "decrease with offset, tending to Omega_spiral ~ 21 (Omega_bar 36.3)",
              "pair means " + ", ".join(f'{m:.1f} at {b:.1f}"' for m, b in zip(means, beyond))
              + f"; inner slits median {median(inner):.1f} (Omega_b {om_b:g}, Omega_s {om_s:g})", ok,
              "decreasing with offset, the outermost closer to Omega_s than to Omega_b", "fig09_slit_comparison.png")


@finding
def binning(o):
    rows = o.csv("binning")
    try:
        rows += o.csv("binning_severe")
    except NotRun:
        pass
    base = {}
    for r in rows:
        if r["method"] == "tw_average" and f(r, "target_sn") == 0 and f(r, "omega_p") is not None:
            base[(r["phi_bar"], r["incl"])] = f(r, "omega_p")
    mild, severe, worst = [], [], {}
    for r in rows:
        if r["method"] != "tw_average" or not f(r, "target_sn") or f(r, "omega_p") is None:
            continue
        key = (r["phi_bar"], r["incl"])
        if key not in base or f(r, "n_bins") is None:
            continue
        c = (f(r, "omega_p") - base[key]) / f(r, "omega_true")
        nb = f(r, "n_bins")
        (mild if nb >= 200 else severe).append(c)
        if key not in worst or nb < worst[key][0]:
            worst[key] = (nb, c)
    w = [c for _, c in worst.values()]
    nb_w = median([n for n, _ in worst.values()])
    yield row("(iii)a", ">= 200 bins: no significant change (TW averaging, against unbinned)", "no effect",
              f"median |change| {apct(median([abs(c) for c in mild]))}, 90th percentile "
              f"{apct(quantile([abs(c) for c in mild], 90))} ({len(mild)} mocks)",
              len(mild) > 0 and median([abs(c) for c in mild]) < 0.02, "median |change| < 2%", "fig11_binning.png")
    yield row("(iii)b", "< 200 bins: Omega_p underestimated", "almost always low, by up to ~15%",
              f"median change {pct(median(severe))} ({len(severe)} mocks); at each view's fewest bins "
              f"(median {nb_w:.0f}): median {pct(median(w))}, range {pct(min(w, default=math.nan))} to "
              f"{pct(max(w, default=math.nan))}",
              len(severe) > 0 and median(severe) < 0 and median(w) < 0, "median change < 0, also at the fewest bins",
              "fig11_binning.png")
    try:
        bm = tp.where(o.csv("binned_maps"), method="tw_average")
    except NotRun:
        return
    paper = {50: 516, 100: 142, 150: 64, 200: 36}
    pairs = [(int(f(r, "target_sn")), f(r, "n_bins")) for r in bm if f(r, "target_sn") in paper and f(r, "n_bins")]
    ratios = [nb / paper[sn] for sn, nb in pairs]
    yield row("(iii)c", "S/N scale: bins at target S/N 50, 100, 150, 200 (phi 45, i 45)", "516, 142, 64, 36 bins",
              ", ".join(f"{nb:.0f}" for _, nb in sorted(pairs)) + f" bins (x{median(ratios):.1f})",
              len(ratios) > 0 and all(1 / 1.5 <= q <= 1.5 for q in ratios), "each within a factor 1.5",
              "fig10_binned_maps.png")


@finding
def recasting(o):
    rows = tp.where(o.csv("recasting"), method="tw_average")
    spread = defaultdict(dict)
    fp_recast = sorted({r["footprint"] for r in rows if r["recast"] == "true"})[:1]
    for phi in tp.values(rows, "phi_bar"):
        for case, sel in (("irregular", lambda r: r["recast"] == "false" and r["footprint"] == "irregular"),
                          ("recast", lambda r: r["recast"] == "true" and r["footprint"] in fp_recast),
                          ("exact", lambda r: r["recast"] == "false" and r["footprint"] == "exact")):
            oms = [f(r, "omega_p") for r in tp.where(rows, phi_bar=phi) if sel(r) and f(r, "omega_p") is not None]
            if len(oms) > 1:
                spread[phi][case] = (max(oms) - min(oms)) / f(rows[0], "omega_true")
    mid = [s["recast"] for p, s in spread.items() if min(p, 180 - p) > 15 and "recast" in s]
    both = [(s["irregular"], s["recast"]) for s in spread.values() if "irregular" in s and "recast" in s]
    better = sum(r < i for i, r in both)
    yield row("(iv)a", "spread over PA_disk after recasting (phi_bar >~ 15)", "Delta = (max - min) / Omega <~ 2%",
              f"median Delta {apct(median(mid))} over {len(mid)} bar angles (max {apct(max(mid, default=math.nan))})",
              len(mid) > 0 and median(mid) <= 0.03, "median <= 3% (the paper's 2% with 50% slack)",
              "fig12_recasting.png")
    irr = [i for i, _ in both]
    yield row("(iv)b", "recasting reduces the spread", "up to 7% before, ~2% after (11% near phi 90)",
              f"smaller after recasting for {better} of {len(both)} bar angles; before: median "
              f"{apct(median(irr))}, max {apct(max(irr, default=math.nan))}",
              len(both) > 0 and better >= 2 / 3 * len(both), ">= 2/3 of the bar angles", "fig12_recasting.png")


def expected_sign(phi, incl, dpa):
    """+1 when dPA > 0 widens the projected angle between bar and assumed major
    axis (an overestimate, paper Sect. 4.5.1), -1 when it narrows it."""
    phi_obs = math.degrees(math.atan2(math.sin(math.radians(phi)) * math.cos(math.radians(incl)),
                                      math.cos(math.radians(phi)))) % 180.0
    widens = 0 < phi_obs < 90
    return (1 if widens else -1) * (1 if dpa > 0 else -1)


@finding
def pa_error(o):
    rows = tp.where(o.csv("pa_error"), method="tw_average")
    at5, small, small90, sign_ok, sign_n = [], [], [], 0, 0
    for r in rows:
        e = f(r, "rel_error")
        if e is None:
            continue
        phi, incl, dpa = float(r["phi_bar"]), float(r["incl"]), float(r["dpa"])
        if abs(incl - 90) < 15:
            continue
        if abs(abs(dpa) - 5) < 1e-9 and abs(phi - 90) >= 15:
            at5.append(abs(e))
        if 1 < abs(dpa) <= 2.5:  # small misalignments: 2 deg (2.5 in the quick grid)
            (small90 if abs(phi - 90) < 15 else small).append(abs(e))
        if 0 < abs(dpa) <= 2.5 and abs(phi - 90) >= 15:
            sign_n += 1
            sign_ok += (e > 0) == (expected_sign(phi, incl, dpa) > 0)
    m5 = median(at5)
    yield row("(v)a", "|error| at |dPA| = 5 deg (TW averaging, |phi - 90| >= 15)", "~35% for most views",
              f"median {apct(m5)} over {len(at5)} mocks (quartiles {apct(quantile(at5, 25))} - "
              f"{apct(quantile(at5, 75))})",
              len(at5) > 0 and 0.35 / 1.5 <= m5 <= 0.35 * 1.5, "median within a factor 1.5 of 35%",
              "fig13_pa_error.png")
    yield row("(v)b", "sign: overestimate when the bar-axis angle is widened", "systematic, as in Debattista (2003)",
              f"sign as expected in {sign_ok} of {sign_n} mocks with 0 < |dPA| <= 2.5",
              sign_n > 0 and sign_ok >= 0.9 * sign_n, ">= 90% of the mocks", "fig13_pa_error.png")
    yield row("(v)c", "bar near the minor axis: large errors already at small dPA",
              "very large for 75 < phi < 105 at dPA < 5",
              f"median |error| at 1 < |dPA| <= 2.5: {apct(median(small90))} for |phi - 90| < 15 "
              f"({len(small90)} mocks), "
              f"{apct(median(small))} elsewhere", len(small90) > 0 and median(small90) > 1.5 * median(small),
              "near-90 median > 1.5 x the rest ('very large')", "fig13_pa_error.png")


@finding
def pa_diagnostic(o):
    rows = o.csv("pa_diagnostic", "pa_scan.csv")
    best = {}
    for r in rows:
        if r["task"] not in best and r["best_dpa_mean"] != "":
            best[r["task"]] = (float(r["dpa"]), float(r["incl"]), f(r, "best_dpa_pairs"), f(r, "best_dpa_mean"),
                               f(r, "best_dpa_sum"))
    err = {k: [abs(b[k] - b[0]) for b in best.values() if b[k] is not None and b[1] <= 60] for k in (2, 3, 4)}
    m = median(err[3])
    yield row("(v)d", "PA diagnostic (b), scatter about the mean: |best trial dPA - true dPA| (i <= 60)",
              "peaks off by a few degrees (<~ 5); not accurate enough",
              f"median {m:.1f} deg over {len(err[3])} mocks ((a) pairs {median(err[2]):.1f}, (c) sum "
              f"{median(err[4]):.1f}); exactly right in {sum(e == 0 for e in err[3])}",
              1.0 <= m <= 5.0, "median between 1 and 5 deg", "fig14_pa_diagnostic.png")


@finding
def orientation(o):
    run = o.run("orientation_grid")
    res = tp.where(tp.read_csv(os.path.join(run, "results.csv")), method="tw_average")
    slits = tp.by_task(tp.read_csv(os.path.join(run, "slits.csv")))
    inside, band, extreme, undefined_in = [], [], [], []
    for r in res:
        phi, incl = float(r["phi_bar"]), float(r["incl"])
        e = f(r, "rel_error")
        oms = [tp.num(s, "omega_p") for s in tp.used_slits(slits.get(int(r["task"]), []))]
        unc = float(np.std(oms)) / f(r, "omega_true") if len(oms) >= 2 else None
        if in_box(phi, incl):
            if e is None or unc is None:
                undefined_in.append(f"{phi:g}/{incl:g}")
            else:
                inside.append((abs(e), unc))
        elif 80 <= phi <= 100 and 15 <= incl <= 70 and e is not None:
            band.append(abs(e))
        elif (10 <= phi <= 75 or 105 <= phi <= 170) and (0 < incl < 15 or incl > 70) and e is not None:
            extreme.append(abs(e))
    n = len(inside) + len(undefined_in)
    good = sum(1 for e, u in inside if e < 0.1 and u < 0.1)
    med_in = median([e for e, _ in inside])
    more = ", ..." if len(undefined_in) > 6 else ""
    yield row("(vi)a", "inside 10-75 / 105-170 deg, 15 < i < 70: error and uncertainty <~ 10%", "<~ 10%",
              f"{good} of {len(inside)} defined views within 10% in both; {len(undefined_in)} of {n} undefined "
              f"(< 2 inner slits; phi/i {', '.join(undefined_in[:6])}{more}); median |error| {apct(med_in)}",
              n > 0 and good >= 0.9 * n, ">= 90% of all in-box views (undefined ones count as failures)",
              "fig15_orientation_maps.png")
    yield row("(vi)b", "bar near the minor axis (80 <= phi <= 100, 15 <= i <= 70)", "errors >~ 10%",
              f"median |error| {apct(median(band))}, max {apct(max(band, default=math.nan))} ({len(band)} views)",
              len(band) > 0 and max(band) >= 0.1 and median(band) > 2 * med_in,
              "max >= 10% and median > 2 x the in-box median", "fig16_omega_phibar.png")
    yield row("(vi)c", "nearly face-on (i < 15) or edge-on (i > 70), good phi_bar", "errors >~ 10%",
              f"median |error| {apct(median(extreme))} ({len(extreme)} defined views)",
              len(extreme) > 0 and median(extreme) >= 0.1, "median >= 10%", "fig15_orientation_maps.png")


def spread_at(rows, key, phi, incl, method="tw_average"):
    sel = [r for r in tp.where(rows, phi_bar=phi, incl=incl, method=method) if f(r, "omega_p") is not None]
    oms = {float(r[key]): f(r, "omega_p") for r in sel}
    return oms, (f(sel[0], "omega_true") if sel else None)


@finding
def slit_width(o):
    rows = o.csv("slit_width")
    slits = tp.by_task(o.csv("slit_width", "slits.csv"))
    spreads = []
    for phi in tp.values(rows, "phi_bar"):
        for incl in tp.values(rows, "incl"):
            oms, t = spread_at(rows, "slit_width", phi, incl)
            if len(oms) > 1 and t:
                spreads.append(((phi, incl), (max(oms.values()) - min(oms.values())) / t))
    ref = dict(spreads).get((45.0, 45.0))
    ref_txt = apct(ref) if ref is not None else "n/a (view not run)"
    med = median([s for v, s in spreads if in_box(*v)])
    yield row("(vii)a", "TW averaging over slit widths 0.4-2.0\": (max - min) / Omega",
              "agree within ~3% (phi 45, i 45)",
              f"phi 45, i 45: {ref_txt}; in-box views: median {apct(med)}",
              (ref is None or ref <= 0.03) and med <= 0.03, "<= 3% at phi 45 i 45 and median over views <= 3%",
              "fig17_slit_width.png")
    scat = {}
    for task, ss in slits.items():
        s0 = ss[0]
        if float(s0["phi_bar"]) == 45 and float(s0["incl"]) == 45:
            oms = [tp.num(s, "omega_p") for s in tp.used_slits(ss) if s["inner"] == "1"]
            if len(oms) > 1:
                scat[float(s0["slit_width"])] = float(np.std(oms))
    if scat:
        lo, mid = min(scat), tp.closest(list(scat), 1.2)
        q = scat[lo] / scat[mid]
        yield row("(vii)b", f"slit-to-slit scatter of the narrowest ({lo:g}\") against 1.2\" slits (phi 45, i 45)",
                  "increases drastically for slits narrower than the seeing",
                  f"rms {scat[lo]:.2f} against {scat[mid]:.2f} km/s/kpc (x{q:.1f})", q > 1.5, "ratio > 1.5",
                  "fig17_slit_width.png")


@finding
def seeing(o):
    rows = o.csv("seeing")
    ch5, ch2 = [], []
    ref = {}
    for phi in tp.values(rows, "phi_bar"):
        for incl in tp.values(rows, "incl"):
            for method in ("tw_average", "tw_fit"):
                oms, t = spread_at(rows, "seeing_fwhm", phi, incl, method)
                if 0.0 in oms and 5.0 in oms and t:
                    c5 = (oms[5.0] - oms[0.0]) / t
                    c2 = (oms[2.0] - oms[0.0]) / t if 2.0 in oms else None
                    if phi == 45 and incl == 45:
                        ref[method] = (c5, c2)
                    if method == "tw_average" and in_box(phi, incl):
                        ch5.append(abs(c5))
                        if c2 is not None:
                            ch2.append(abs(c2))
    a = ref.get("tw_average")
    ftxt = "; ".join(f"{m}: 5\" {pct(c5, 2)}, 2\" {pct(c2, 2)}" for m, (c5, c2) in ref.items()) or "view not run"
    yield row("(viii)a", "(Omega(5\") - Omega(0\")) / Omega_true, phi 45, i 45", "< 1% (also at 2\")", ftxt,
              a is not None and abs(a[0]) < 0.01 and (a[1] is None or abs(a[1]) < 0.01),
              "TW averaging |change| < 1% at 5\" and 2\"", "fig18_seeing.png")
    yield row("(viii)b", "the same over all in-box views (TW averaging)", "no significant impact",
              f"|5\" - 0\"|: median {apct(median(ch5), 2)}, max {apct(max(ch5, default=math.nan), 2)} "
              f"({len(ch5)} views)",
              len(ch5) > 0 and median(ch5) < 0.01, "median < 1%", "fig18_seeing.png")


def markdown(rows):
    lines = ["| # | finding | paper | twmock (this run) | criterion | verdict |", "|---|---|---|---|---|---|"]
    for r in rows:
        cells = [r["id"], r["topic"], r["paper"], r["twmock"], r["criterion"], f"**{r['verdict']}**"]
        lines.append("| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |")
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out", help="scripts/reproduce-paper.sh output directory")
    ap.add_argument("--mode", default="full")
    args = ap.parse_args()
    o = Out(args.out)
    rows = []
    for fn in FINDINGS:
        try:
            rows.extend(fn(o))
        except NotRun as e:
            rows.append({"id": fn.__name__, "topic": fn.__name__.replace("_", " "), "paper": "", "twmock": str(e),
                         "verdict": "not run", "criterion": "", "figure": ""})
    with open(os.path.join(args.out, "findings.json"), "w") as fh:
        json.dump({"mode": args.mode, "findings": rows}, fh, indent=1)
    md = markdown(rows)
    with open(os.path.join(args.out, "findings.md"), "w") as fh:
        fh.write(md)
    print(md)


if __name__ == "__main__":
    main()
