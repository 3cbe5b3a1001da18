#!/usr/bin/python3
"""Empirical disk-PA diagnostic (paper Fig. 14): the goodness
1 - (s - s_min) / (s_max - s_min) of the trial misalignment dPA for the three
scatters, (a) opposite slit pairs (red), (b) all slits about their mean
(green) and (c) their sum (blue), one panel per bar angle (columns) and
inclination (rows), on mocks made with the true PA. Solid: Xc and Vsys
fitted; dashed (with a second run given by --no-offsets): fixed at zero.
From pa_scan.csv of a twmock run of configs/paper/pa_diagnostic.yaml.

    /usr/bin/python3 scripts/plot_pa_diagnostic.py out/pa_diagnostic --no-offsets out/pa_diagnostic_fixed -o fig14.png
"""
import matplotlib.pyplot as plt

import twplot as tp

SCATTERS = [("goodness_pairs", "tab:red", "(a) pairs"), ("goodness_mean", "tab:green", "(b) mean"),
            ("goodness_sum", "tab:blue", "(c) sum")]


def main():
    ap = tp.parser(__doc__)
    ap.add_argument("run", help="twmock run directory with pa_scan.csv")
    ap.add_argument("--no-offsets", default=None, help="the same campaign with tw.xc_vsys.mode: fixed (dashed)")
    ap.add_argument("--dpa", type=float, default=0.0, help="the mocks' true misalignment view.dpa [deg]")
    args = ap.parse_args()
    runs = [(tp.where(tp.run_file(args.run, "pa_scan.csv"), dpa=args.dpa), "-")]
    if args.no_offsets:
        runs.append((tp.where(tp.run_file(args.no_offsets, "pa_scan.csv"), dpa=args.dpa), "--"))
    if not runs[0][0]:
        tp.die(f"{args.run}: no pa_scan rows with dpa = {args.dpa:g}")
    phis = tp.values(runs[0][0], "phi_bar")
    incls = tp.values(runs[0][0], "incl")
    fig, axes = plt.subplots(len(incls), len(phis), figsize=(2.3 * len(phis) + 0.4, 2.0 * len(incls) + 0.6),
                             sharex=True, sharey=True, squeeze=False)
    for i, incl in enumerate(incls):
        for j, phi in enumerate(phis):
            ax = axes[i][j]
            for rows, ls in runs:
                sel = tp.where(rows, phi_bar=phi, incl=incl)
                for col, colour, label in SCATTERS:
                    pts = sorted((float(r["trial_dpa"]), tp.num(r, col)) for r in sel if tp.num(r, col) is not None)
                    if pts:
                        ax.plot(*zip(*pts), ls, color=colour, lw=1.0, label=label if ls == "-" else None)
            ax.axvline(0, color="0.6", lw=0.6)
            ax.set_ylim(-0.05, 1.05)
            if i == 0:
                ax.set_title(rf"$\phi_{{\rm bar}}={phi:g}^\circ$", fontsize=9)
            if j == len(phis) - 1:
                ax.yaxis.set_label_position("right")
                ax.set_ylabel(rf"$i={incl:g}^\circ$", fontsize=9)
    for ax in axes[-1]:
        ax.set_xlabel(r"$\delta$PA$_{\rm disk}$ (deg)", fontsize=8)
    for row in axes:
        row[0].set_ylabel("goodness", fontsize=8)
    axes[0][0].legend(fontsize=6, loc="lower left")
    fig.tight_layout()
    tp.save(fig, args.output)


if __name__ == "__main__":
    main()
