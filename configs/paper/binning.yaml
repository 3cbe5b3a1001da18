# Spatial (Voronoi) binning to increasing target S/N.
# Zou, Shen, Bureau & Li, Sect. 4.3 (Figs. 10-11). Runs on the built-in galaxy, or on a snapshot:
#   twmock run configs/paper/binning.yaml --snapshot SNAP.hdf5 --out out/binning
# With a snapshot, give snapshot.omega_true (--set snapshot.omega_true=...) for rel_error.
view:
  phi_bar: {from: 15, to: 165, step: 30}
  incl: {from: 15, to: 75, step: 15}
observation:
  fov_kpc: 20  # the paper's 20 x 20 kpc field (Sect. 4.3): 105 x 105 spaxels of 0.194 kpc
  psf: {fwhm_arcsec: 2.0}
  noise: {enabled: true}
  # 0 = no binning; the paper's maps: 50 (516 bins), 100 (142), 150 (64), 200 (36).
  # S/N of Poisson counts in ADU: the scale of the paper's bin counts (twmock
  # gives 501, 118, 50, 27 at phi 45, i 45; in electrons ~3.5x as many bins,
  # docs/BINNING.md "S/N scale"). Bins average flux and velocity, as the paper's.
  binning: {target_sn: [0, 10, 25, 50, 100, 150, 200], counts: adu, average: both}
tw:
  methods: [tw_average, tw_fit]
  slit_width_arcsec: 1.2
output:
  dir: out/binning
