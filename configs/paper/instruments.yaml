# Which spectrographs and surveys can measure Omega_p? Zou, Shen, Bureau & Li,
# Sect. 4.9 (Tables 1-2) made a campaign: instrument and survey presets x
# distance x orientation on the built-in galaxy (docs/INSTRUMENTS.md). Each row
# says whether the TW profile converged inside the preset's field (status
# flagged, reason "... not converged inside the field" if not). Per preset:
#   twmock run configs/paper/instruments.yaml --out out/instruments
#   /usr/bin/python3 scripts/instrument_summary.py out/instruments
# On a snapshot: --snapshot SNAP.hdf5 --set snapshot.omega_true=... (or intrinsic).
# 16 presets x 3 distances x 9 views = 432 tasks.
snapshot:
  re_kpc: intrinsic  # the surveys' fields are given in Re (Table 2)
view:
  phi_bar: [15, 45, 75]
  incl: [30, 45, 60]
observation:
  instrument: [MaNGA-19, MaNGA-37, MaNGA-61, MaNGA-91, MaNGA-127, SAMI, MUSE, SAURON, PPak, VIRUS-P,
               MaNGA-primary, MaNGA-secondary, SAMI-survey, CALIFA, ATLAS3D, VENGA]
  distance_mpc: [50, 100, 200]
tw:
  methods: [tw_average, tw_fit]
output:
  dir: out/instruments
