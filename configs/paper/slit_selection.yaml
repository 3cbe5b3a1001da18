# Pseudo-slit selection: slits crossing the bar only, or all slits.
# Zou, Shen, Bureau & Li, Sect. 4.2 (Fig. 9). Runs on the built-in galaxy, or on a snapshot:
#   twmock run configs/paper/slit_selection.yaml --snapshot SNAP.hdf5 --out out/slit_selection
# With a snapshot, give snapshot.omega_true (--set snapshot.omega_true=...) for rel_error.
# The spiral population (Omega_s = 20.7, arms from 5 to 12 kpc, docs/MODEL.md)
# is what pulls the outer slits toward a lower pattern speed (Sect. 4.2).
model:
  spiral: {enabled: true}
view:
  phi_bar: {from: 15, to: 165, step: 15}
  incl: {from: 15, to: 75, step: 15}
observation:
  fov_kpc: 20  # the paper's 20 x 20 kpc field (Sect. 4.3): 105 x 105 spaxels of 0.194 kpc
  psf: {fwhm_arcsec: 2.0}
tw:
  methods: [tw_average, tw_fit]
  slit_width_arcsec: 1.2
  slits: [inner, all]
output:
  dir: out/slit_selection
