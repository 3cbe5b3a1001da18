# Face-on, side-on and end-on views of the galaxy (Zou et al. Fig. 1), for
# scripts/plot_views.py: phi_bar = 0, i = 0 is face-on with the bar along X;
# phi_bar = 0, i = 90 side-on; phi_bar = 90, i = 90 end-on. No PSF, no noise,
# 0.2" spaxels. The TW rows of these views are undefined (i = 0, 90) and unused.
#   twmock run configs/reproduce/views.yaml --out out/views
view:
  phi_bar: [0, 90]
  incl: [0, 90]
observation:
  fov_kpc: 24
  spaxel_arcsec: 0.2
  psf: {type: none, fwhm_arcsec: 0}
  noise: {enabled: false}
tw:
  methods: [tw_average]
  # A whole number of 0.2" spaxels (aligned footprint), centred on a spaxel.
  slit_width_arcsec: 1.0
output:
  dir: out/views
  maps: true
