# Grid recasting: disk PA not on the grid axes, with and without recasting.
# Zou, Shen, Bureau & Li, Sect. 4.4 (Fig. 12). Runs on the built-in galaxy, or on a snapshot:
#   twmock run configs/paper/recasting.yaml --snapshot SNAP.hdf5 --out out/recasting
# With a snapshot, give snapshot.omega_true (--set snapshot.omega_true=...) for rel_error.
view:
  phi_bar: {from: 15, to: 165, step: 30}
  incl: 45
  pa_disk: {from: 0, to: 90, step: 5}
observation:
  fov_kpc: 20  # the paper's 20 x 20 kpc field (Sect. 4.3): 105 x 105 spaxels of 0.194 kpc
  psf: {fwhm_arcsec: 2.0}
  recast: [false, true]
tw:
  methods: [tw_average, tw_fit]
  slit_width_arcsec: 1.2
  # Without recasting the slits are rotated on the grid: irregular (whole
  # spaxels) or exact (fractional spaxels) footprints.
  footprint: [irregular, exact]
output:
  dir: out/recasting
