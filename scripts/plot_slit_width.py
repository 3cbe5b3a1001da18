#!/usr/bin/python3
"""Slit width test (paper Fig. 17): Omega_p of the individual inner slits
(small circles, colour = offset) and of TW averaging (black circle) and TW
fitting (black star) against the pseudo-slit width, for one view (default
phi_bar = 45, i = 45). From a twmock run of configs/paper/slit_width.yaml.

    /usr/bin/python3 scripts/plot_slit_width.py out/slit_width -o fig17_slit_width.png
"""
import twplot as tp


def main():
    ap = tp.parser(__doc__)
    ap.add_argument("run", help="twmock run directory (configs/paper/slit_width.yaml)")
    ap.add_argument("--phi", type=float, default=45.0)
    ap.add_argument("--incl", type=float, default=45.0)
    args = ap.parse_args()
    tp.omega_vs_parameter(args.run, "slit_width", "slit width (arcsec)", args.output, args.phi, args.incl)


if __name__ == "__main__":
    main()
