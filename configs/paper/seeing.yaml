# Spatial resolution: seeing FWHM 0-5 arcsec.
# Zou, Shen, Bureau & Li, Sect. 4.8 (Fig. 18). Runs on the built-in galaxy, or on a snapshot:
#   twmock run configs/paper/seeing.yaml --snapshot SNAP.hdf5 --out out/seeing
# With a snapshot, give snapshot.omega_true (--set snapshot.omega_true=...) for rel_error.
view:
  phi_bar: {from: 15, to: 165, step: 15}
  incl: {from: 15, to: 75, step: 15}
observation:
  fov_kpc: 20  # the paper's 20 x 20 kpc field (Sect. 4.3): 105 x 105 spaxels of 0.194 kpc
  psf: {type: gaussian, fwhm_arcsec: {from: 0, to: 5, step: 0.5}}
tw:
  methods: [tw_average, tw_fit]
  slit_width_arcsec: 1.2
output:
  dir: out/seeing
