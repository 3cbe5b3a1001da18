# twmock quickstart: the built-in barred galaxy (no snapshot path), a small
# grid of bar angles and inclinations at the paper's fiducial setting
# (2 arcsec seeing, 1.2 arcsec slits, no binning; Zou et al. Sect. 4.1).
#   twmock run configs/quickstart.yaml --out out/quickstart
# Every key is documented in docs/CONFIG.md.
model:
  n_particles: 1000000
  omega_bar_kms_kpc: 36.3
view:
  phi_bar: [30, 45, 60]
  incl: [30, 45, 60]
observation:
  distance_mpc: 100
  spaxel_arcsec: 0.4
  psf: {type: gaussian, fwhm_arcsec: 2.0}
  noise: {enabled: true}
tw:
  methods: [tw_average, tw_fit]
  slit_width_arcsec: 1.2
  slits: inner
output:
  dir: out/quickstart
