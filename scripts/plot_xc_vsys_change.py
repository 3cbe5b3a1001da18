#!/usr/bin/python3
"""Fractional change of Omega_p when the fitted Xc and Vsys offsets are
applied, (Omega_p - Omega_p,0) / Omega_p,0 against the fixed-centre value
Omega_p,0, for TW averaging (filled) and TW fitting (small grey), against the
inclination for each bar angle (paper Fig. 7). From a twmock run of
configs/paper/xc_vsys.yaml (tw.xc_vsys.mode swept over light, paper_box,
fixed; the fitted offsets are the paper's box fit, paper_box).

    /usr/bin/python3 scripts/plot_xc_vsys_change.py out/xc_vsys -o fig07_xc_vsys_change.png
"""
import matplotlib.pyplot as plt

import twplot as tp


def paired_changes(rows, method):
    """(phi, incl, change) for every view with both a fitted and a fixed row."""
    fixed = {(r["phi_bar"], r["incl"]): tp.num(r, "omega_p") for r in rows
             if r["method"] == method and r["tw.xc_vsys.mode"] == "fixed"}
    out = []
    for r in rows:
        if r["method"] != method or r["tw.xc_vsys.mode"] != "paper_box":
            continue
        o, o0 = tp.num(r, "omega_p"), fixed.get((r["phi_bar"], r["incl"]))
        if o is not None and o0:
            out.append((float(r["phi_bar"]), float(r["incl"]), (o - o0) / o0))
    return out


def main():
    ap = tp.parser(__doc__)
    ap.add_argument("run", help="twmock run directory (configs/paper/xc_vsys.yaml)")
    args = ap.parse_args()
    rows = tp.run_file(args.run, "results.csv")
    if "tw.xc_vsys.mode" not in rows[0]:
        tp.die(f"{args.run}: tw.xc_vsys.mode is not swept (configs/paper/xc_vsys.yaml sweeps it)")
    phis = tp.values(rows, "phi_bar")
    fig, ax = plt.subplots(figsize=(5.4, 4.2))
    for phi, incl, ch in paired_changes(rows, "tw_fit"):
        ax.plot(incl + (0.6 if phi > 90 else -0.6), 100 * ch, ".", color="0.6", ms=3)
    for phi, incl, ch in paired_changes(rows, "tw_average"):
        c, mk = tp.phi_style(phi, phis)
        ax.plot(incl + (0.6 if phi > 90 else -0.6), 100 * ch, mk, color=c, ms=5)
    for v in (-3, 3):
        ax.axhline(v, color="0.6", ls=":", lw=0.8)
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel(r"$i$ (deg)")
    ax.set_ylabel(r"$(\Omega_{\rm p} - \Omega_{\rm p,0}) / \Omega_{\rm p,0}$ (%)")
    ax.set_title("TW averaging (symbols), TW fitting (grey dots); dotted: the paper's 3%", fontsize=9)
    tp.phi_legend(ax, phis, loc="lower right")
    fig.tight_layout()
    tp.save(fig, args.output)


if __name__ == "__main__":
    main()
