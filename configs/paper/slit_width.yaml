# Slit width.
# Zou, Shen, Bureau & Li, Sect. 4.7 (Fig. 17). Runs on the built-in galaxy, or on a snapshot:
#   twmock run configs/paper/slit_width.yaml --snapshot SNAP.hdf5 --out out/slit_width
# With a snapshot, give snapshot.omega_true (--set snapshot.omega_true=...) for rel_error.
view:
  phi_bar: {from: 15, to: 165, step: 15}
  incl: {from: 15, to: 75, step: 15}
observation:
  fov_kpc: 20  # the paper's 20 x 20 kpc field (Sect. 4.3): 105 x 105 spaxels of 0.194 kpc
  psf: {fwhm_arcsec: 2.0}
tw:
  methods: [tw_average, tw_fit]
  slit_width_arcsec: {from: 0.4, to: 2.0, step: 0.4}
  # Widths that are not whole spaxels need a rotated-rectangle footprint.
  footprint: exact
output:
  dir: out/slit_width
