# Pattern-speed errors from an error in the disk PA.
# Zou, Shen, Bureau & Li, Sect. 4.5.1 (Fig. 13). Runs on the built-in galaxy, or on a snapshot:
#   twmock run configs/paper/pa_error.yaml --snapshot SNAP.hdf5 --out out/pa_error
# With a snapshot, give snapshot.omega_true (--set snapshot.omega_true=...) for rel_error.
view:
  phi_bar: {from: 15, to: 165, step: 15}
  # As in the paper (and Debattista 2003): i > 90 deg views the disk from below.
  incl: {from: 15, to: 165, step: 15}
  dpa: {from: -10, to: 10, step: 1}
observation:
  fov_kpc: 20  # the paper's 20 x 20 kpc field (Sect. 4.3): 105 x 105 spaxels of 0.194 kpc
  psf: {fwhm_arcsec: 2.0}
tw:
  methods: [tw_average, tw_fit]
  slit_width_arcsec: 1.2
  footprint: exact
output:
  dir: out/pa_error
