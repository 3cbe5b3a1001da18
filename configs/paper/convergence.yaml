# Convergence of the TW integrals with slit length.
# Zou, Shen, Bureau & Li, Sect. 4.1 (Fig. 8). Runs on the built-in galaxy, or on a snapshot:
#   twmock run configs/paper/convergence.yaml --snapshot SNAP.hdf5 --out out/convergence
# With a snapshot, give snapshot.omega_true (--set snapshot.omega_true=...) for rel_error.
# The built-in galaxy as the paper's disk needs it here (docs/MODEL.md): radial
# streaming along the bar, so that short slits are biased, and an m = 2 that
# co-rotates with the bar beyond it to 8 kpc, so that the integrals go on
# changing after Omega_p has settled (the paper: ~8 kpc against ~3 kpc).
model:
  bar_streaming: 1
  outer_m2: {amplitude: 0.35, r_inner_kpc: 4, r_outer_kpc: 8}
view: {phi_bar: 45, incl: 45}
observation:
  fov_kpc: 20  # the paper's 20 x 20 kpc field (Sect. 4.3): 105 x 105 spaxels of 0.194 kpc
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
