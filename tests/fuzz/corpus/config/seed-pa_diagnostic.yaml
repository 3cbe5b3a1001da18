# Empirical PA diagnostic: scatter of the slit measurements against trial dPA (pa_scan.csv),
# on mocks made with a known misalignment dPA (view.dpa).
# Zou, Shen, Bureau & Li, Sect. 4.5.2 (Fig. 16). Runs on the built-in galaxy, or on a snapshot:
#   twmock run configs/paper/pa_diagnostic.yaml --snapshot SNAP.hdf5 --out out/pa_diagnostic
# With a snapshot, give snapshot.omega_true (--set snapshot.omega_true=...) for rel_error.
view:
  phi_bar: [30, 45, 60, 120]
  incl: [30, 45, 60]
  dpa: {from: -10, to: 10, step: 1}
observation:
  psf: {fwhm_arcsec: 2.0}
tw:
  methods: [tw_average]
  slit_width_arcsec: 1.2
  slits: all
  footprint: exact
  pa_scan: {enabled: true, dpa_min_deg: -10, dpa_max_deg: 10, step_deg: 1}
output:
  dir: out/pa_diagnostic
