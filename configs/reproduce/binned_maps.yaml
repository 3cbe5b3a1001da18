# Voronoi-binned maps of Zou et al. Fig. 10: phi_bar = 45, i = 45, 2" seeing,
# the paper's 20 x 20 kpc field and its five target S/N (0 = no binning),
# sky and noise on; maps written for scripts/plot_binned_maps.py.
#   twmock run configs/reproduce/binned_maps.yaml --out out/binned_maps
view: {phi_bar: 45, incl: 45}
observation:
  fov_kpc: 20
  psf: {fwhm_arcsec: 2.0}
  noise: {enabled: true}
  binning: {target_sn: [0, 50, 100, 150, 200]}
tw:
  methods: [tw_average, tw_fit]
  slit_width_arcsec: 1.2
output:
  dir: out/binned_maps
  maps: true
