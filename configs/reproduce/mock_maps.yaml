# The mock maps of Zou et al. Figs. 3-4: phi_bar = 45, i = 45, seeing 0" and
# 2", 1.2" and 0.4" pseudo-slits, the paper's 20 x 20 kpc field, sky and noise
# on; maps written for scripts/plot_mock_maps.py and plot_pseudo_slits.py.
#   twmock run configs/reproduce/mock_maps.yaml --out out/mock_maps
view: {phi_bar: 45, incl: 45}
observation:
  fov_kpc: 20
  psf: {type: gaussian, fwhm_arcsec: [0, 2]}
  noise: {enabled: true}
tw:
  methods: [tw_average, tw_fit]
  slit_width_arcsec: [0.4, 1.2]
  slits: all
output:
  dir: out/mock_maps
  maps: true
