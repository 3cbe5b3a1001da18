#!/usr/bin/python3
"""Spatial resolution test (paper Fig. 18): Omega_p of the individual inner
slits (small circles, colour = offset) and of TW averaging (black circle)
and TW fitting (black star) against the seeing FWHM, for one view (default
phi_bar = 45, i = 45). From a twmock run of configs/paper/seeing.yaml.

    /usr/bin/python3 scripts/plot_seeing.py out/seeing -o fig18_seeing.png
"""
import twplot as tp


def main():
    ap = tp.parser(__doc__)
    ap.add_argument("run", help="twmock run directory (configs/paper/seeing.yaml)")
    ap.add_argument("--phi", type=float, default=45.0)
    ap.add_argument("--incl", type=float, default=45.0)
    args = ap.parse_args()
    tp.omega_vs_parameter(args.run, "seeing_fwhm", "seeing FWHM (arcsec)", args.output, args.phi, args.incl)


if __name__ == "__main__":
    main()
