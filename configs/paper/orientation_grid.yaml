# Bar orientation and inclination: the full 703-view grid.
# Zou, Shen, Bureau & Li, Sect. 4.6 (Figs. 15-16). Runs on the built-in galaxy, or on a snapshot:
#   twmock run configs/paper/orientation_grid.yaml --snapshot SNAP.hdf5 --out out/orientation_grid
# With a snapshot, give snapshot.omega_true (--set snapshot.omega_true=...) for rel_error.
view:
  phi_bar: {from: 0, to: 180, step: 5}
  incl: {from: 0, to: 90, step: 5}
observation:
  fov_kpc: 20  # the paper's 20 x 20 kpc field (Sect. 4.3): 105 x 105 spaxels of 0.194 kpc
  psf: {fwhm_arcsec: 2.0}
tw:
  methods: [tw_average, tw_fit]
  slit_width_arcsec: 1.2
output:
  dir: out/orientation_grid
