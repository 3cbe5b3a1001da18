# Determining Xc and Vsys: from the light (default), by the paper's box fit, or fixed at the true centre.
# Zou, Shen, Bureau & Li, Sect. 3.4 (Figs. 6-7). Runs on the built-in galaxy, or on a snapshot:
#   twmock run configs/paper/xc_vsys.yaml --snapshot SNAP.hdf5 --out out/xc_vsys
# With a snapshot, give snapshot.omega_true (--set snapshot.omega_true=...) for rel_error.
view:
  phi_bar: {from: 15, to: 165, step: 30}
  incl: {from: 15, to: 75, step: 15}
observation:
  fov_kpc: 20  # the paper's 20 x 20 kpc field (Sect. 4.3): 105 x 105 spaxels of 0.194 kpc
  psf: {fwhm_arcsec: 2.0}
tw:
  methods: [tw_average, tw_fit]
  slit_width_arcsec: 1.2
  xc_vsys:
    mode: [light, paper_box, fixed]
    xc_range_pc: [-400, 400]
    vsys_range_kms: [-10, 10]
output:
  dir: out/xc_vsys
