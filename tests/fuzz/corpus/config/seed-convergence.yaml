# Convergence of the TW integrals with slit length.
# Zou, Shen, Bureau & Li, Sect. 4.1 (Figs. 5-6). Runs on the built-in galaxy, or on a snapshot:
#   twmock run configs/paper/convergence.yaml --snapshot SNAP.hdf5 --out out/convergence
# With a snapshot, give snapshot.omega_true (--set snapshot.omega_true=...) for rel_error.
view: {phi_bar: 45, incl: 45}
observation:
  psf: {fwhm_arcsec: 2.0}
tw:
  methods: [tw_average, tw_fit]
  slit_width_arcsec: 1.2
  slits: all
  half_length_kpc: 10
  convergence: {tolerance: 0.10}
output:
  dir: out/convergence
  profiles: true
