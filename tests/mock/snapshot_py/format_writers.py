"""Snapshot files laid out as other simulation codes write them, with h5py
and numpy, from each layout's published documentation.

Independent of twmock's readers and of its C++ test writers
(tests/mock/test_snapshot_writers.cpp): these files follow the documents
below, so that twmock's readers are tried on files nobody on the twmock team
shaped after its own code.

A galaxy is a dict of physical arrays: pos (N, 3) kpc, vel (N, 3) km/s,
mass (N,) Msun (float64), as read from a file twmock wrote
(`read_native`). Each writer converts it into the layout's code units.

Layouts followed:

- EAGLE (McAlpine et al. 2016, "The EAGLE simulations of galaxy formation:
  Public release of particle data", arXiv:1706.09899; Astronomy & Computing
  2018): Sect. 2.3 and Table 2 of the release paper, and the EAGLE team's
  particle-data documentation. One HDF5 file per chunk with groups Header,
  Units, Constants, RuntimePars, PartType0/1/4/5. Header attributes BoxSize
  (cMpc/h), ExpansionFactor, Time (= a), Redshift, HubbleParam, Omega0,
  OmegaLambda, OmegaBaryon, MassTable (dark matter: one mass, 1e10 Msun/h),
  NumPart_ThisFile, NumPart_Total, NumPart_Total_HighWord,
  NumFilesPerSnapshot. Star datasets are named Coordinates, Velocity, Mass
  (not Velocities/Masses), plus ParticleIDs, StellarFormationTime (a),
  SmoothedMetallicity; every dataset carries CGSConversionFactor,
  h-scale-exponent, aexp-scale-exponent and VarDescription, and a physical
  value is raw * CGSConversionFactor * h^h-scale-exponent *
  a^aexp-scale-exponent. Coordinates in cMpc/h (h -1, a 1, 3.085678e24 cm),
  Velocity in km/s with a^(1/2) (h 0, a 0.5, 1e5 cm/s), Mass in 1e10 Msun/h
  (h -1, a 0, 1.989e43 g). RuntimePars/ComovingIntegrationOn = 1.
- IllustrisTNG / Illustris / Auriga (AREPO; Nelson et al. 2019, ComAC 6, 2,
  "The IllustrisTNG simulations: public data release", Sect. 3 and Table 3;
  the TNG data specifications page, "Snapshots": PartType4): Header
  attributes BoxSize (ckpc/h), HubbleParam, Time (= a), Redshift, Omega0,
  OmegaLambda, MassTable, NumPart_ThisFile, NumPart_Total,
  NumPart_Total_HighWord, NumFilesPerSnapshot, Flag_*; PartType4
  Coordinates (float64, ckpc/h), Velocities (float32, km sqrt(a)/s: the
  peculiar velocity is v sqrt(a)), Masses (float32, 1e10 Msun/h),
  GFM_StellarFormationTime (float32; "The only differentiation between a
  real star (>0) and a wind phase gas cell (<=0) is the sign of this
  quantity"), ParticleIDs. Full snapshots carry on each dataset the
  attributes a_scaling, h_scaling, length_scaling, mass_scaling,
  velocity_scaling, to_cgs, and a Parameters group (ComovingIntegrationOn);
  cutouts from the web API keep the Header only (`cutout=True`). Auriga
  (Grand et al. 2017) writes the same AREPO layout.
"""

import os

import h5py
import numpy as np

# A galaxy's physical kpc and Msun are the IAU 2015 values (docs/SNAPSHOTS.md
# "Units"); a file's code unit is whatever value its own metadata state, and
# a writer converts cgs -> code units with that value.
KPC_CM = 3.0856775814913673e21
MSUN_G = 1.988409870698051e33
CM_PER_KPC = 3.085678e21  # the value EAGLE and TNG write (UnitLength_in_cm)
G_PER_1E10MSUN = 1.989e43  # UnitMass_in_g of EAGLE and TNG
CM_PER_S_PER_KMS = 1.0e5


def read_native(path):
    """The galaxy of a file `twmock make-galaxy` wrote (internal units,
    to_cgs with h_scaling = a_scaling = 0 on every dataset), in physical
    kpc, km/s, Msun; all its types concatenated in type order, as twmock's
    readers return them."""
    pos, vel, mass = [], [], []
    with h5py.File(path, "r") as f:
        for t in range(6):
            g = "PartType%d" % t
            if g not in f:
                continue
            d = f[g]
            pos.append(d["Coordinates"][...].astype(np.float64) * d["Coordinates"].attrs["to_cgs"] / KPC_CM)
            vel.append(d["Velocities"][...].astype(np.float64) * d["Velocities"].attrs["to_cgs"] / CM_PER_S_PER_KMS)
            mass.append(d["Masses"][...].astype(np.float64) * d["Masses"].attrs["to_cgs"] / MSUN_G)
    return {"pos": np.concatenate(pos), "vel": np.concatenate(vel), "mass": np.concatenate(mass)}


def _attrs(obj, **kw):
    for k, v in kw.items():
        obj.attrs[k] = v


def _counts(npart):
    n = np.asarray(npart, dtype=np.uint64)
    return {"NumPart_ThisFile": n.astype(np.int32), "NumPart_Total": n.astype(np.uint32),
            "NumPart_Total_HighWord": np.zeros(6, dtype=np.uint32), "NumFilesPerSnapshot": np.int32(1)}


def _dark_halo(n, rng, radius_kpc=30.0):
    """A few dark-matter particles (PartType1, one mass in the MassTable),
    so that a reader has to leave them out."""
    return rng.normal(0.0, radius_kpc, size=(n, 3)), rng.normal(0.0, 150.0, size=(n, 3))


def write_eagle(path, gal, h=0.6777, a=0.9091, box_cmpc_h=67.77, n_dark=2000, seed=1):
    """EAGLE layout (McAlpine et al. 2016, Table 2), units cMpc/h, km/s
    a^(1/2), 1e10 Msun/h, stars in PartType4."""
    rng = np.random.default_rng(seed)
    n = len(gal["mass"])
    npart = [0, n_dark, 0, 0, n, 0]
    dm_mass_code = 9.7e6 * MSUN_G * h / G_PER_1E10MSUN  # 9.7e6 Msun (Ref-L0100N1504)
    with h5py.File(path, "w") as f:
        hd = f.create_group("Header")
        _attrs(hd, BoxSize=np.float64(box_cmpc_h), ExpansionFactor=np.float64(a), Time=np.float64(a),
               Redshift=np.float64(1.0 / a - 1.0), HubbleParam=np.float64(h), Omega0=np.float64(0.307),
               OmegaLambda=np.float64(0.693), OmegaBaryon=np.float64(0.0482519),
               MassTable=np.array([0.0, dm_mass_code, 0.0, 0.0, 0.0, 0.0]), RunLabel=np.bytes_("RefL0100N1504"),
               **_counts(npart))
        u = f.create_group("Units")
        _attrs(u, UnitLength_in_cm=np.float64(3.085678e24), UnitMass_in_g=np.float64(G_PER_1E10MSUN),
               UnitVelocity_in_cm_per_s=np.float64(1e5), UnitTime_in_s=np.float64(3.085678e19))
        c = f.create_group("Constants")
        _attrs(c, CM_PER_MPC=np.float64(3.085678e24), SOLAR_MASS=np.float64(1.989e33))
        rp = f.create_group("RuntimePars")
        _attrs(rp, ComovingIntegrationOn=np.int32(1), PeriodicBoundariesOn=np.int32(1))

        def dset(g, name, data, cgs, hexp, aexp, desc):
            d = g.create_dataset(name, data=data)
            _attrs(d, CGSConversionFactor=np.float64(cgs), **{"h-scale-exponent": np.float64(hexp),
                                                              "aexp-scale-exponent": np.float64(aexp)},
                   VarDescription=np.bytes_(desc))

        mpc_h_per_kpc = KPC_CM / 3.085678e24 * h / a  # physical kpc -> cMpc/h
        p4 = f.create_group("PartType4")
        dset(p4, "Coordinates", gal["pos"] * mpc_h_per_kpc, 3.085678e24, -1.0, 1.0, "Co-moving coordinates. ")
        dset(p4, "Velocity", (gal["vel"] / np.sqrt(a)).astype(np.float32), 1e5, 0.0, 0.5,
             "Co-moving velocities. Physical v_p = a dx/dt  = Velocities a^1/2")
        dset(p4, "Mass", (gal["mass"] * MSUN_G / G_PER_1E10MSUN * h).astype(np.float32), G_PER_1E10MSUN, -1.0, 0.0,
             "Particle mass")
        dset(p4, "ParticleIDs", np.arange(n, dtype=np.int64), 1.0, 0.0, 0.0, "Unique particle identifier")
        dset(p4, "StellarFormationTime", rng.uniform(0.1, a, n).astype(np.float32), 1.0, 0.0, 0.0,
             "Expansion factor when star particle was born")
        dset(p4, "SmoothedMetallicity", rng.uniform(0.0, 0.04, n).astype(np.float32), 1.0, 0.0, 0.0,
             "Mass fraction of elements heavier than Helium")
        pd, vd = _dark_halo(n_dark, rng)
        p1 = f.create_group("PartType1")
        dset(p1, "Coordinates", pd * mpc_h_per_kpc, 3.085678e24, -1.0, 1.0, "Co-moving coordinates. ")
        dset(p1, "Velocity", (vd / np.sqrt(a)).astype(np.float32), 1e5, 0.0, 0.5, "Co-moving velocities.")
        dset(p1, "ParticleIDs", np.arange(n, n + n_dark, dtype=np.int64), 1.0, 0.0, 0.0, "")


def write_tng(path, gal, h=0.6774, a=2.0 / 3.0, box_ckpc_h=35000.0, offset_kpc=(0.0, 0.0, 0.0), wind_fraction=0.0,
              cutout=False, n_dark=2000, seed=2):
    """IllustrisTNG layout (Nelson et al. 2019; TNG data specifications,
    PartType4), units ckpc/h, km sqrt(a)/s, 1e10 Msun/h. offset_kpc moves
    the galaxy (physical kpc) and positions are wrapped into [0, BoxSize)
    as the periodic box stores them; wind_fraction adds that fraction of
    wind-phase cells (GFM_StellarFormationTime <= 0) at random places
    among the stars, with positions and velocities drawn from the galaxy's
    range (they must not be read as stars)."""
    rng = np.random.default_rng(seed)
    n_star = len(gal["mass"])
    pos = gal["pos"] + np.asarray(offset_kpc)
    vel, mass = gal["vel"], gal["mass"]
    sft = rng.uniform(0.05, a, n_star)
    if wind_fraction > 0.0:
        n_wind = int(round(wind_fraction * n_star))
        where = np.sort(rng.integers(0, n_star + 1, n_wind))
        wpos = pos[rng.integers(0, n_star, n_wind)] + rng.normal(0.0, 1.0, (n_wind, 3))
        wvel = rng.normal(0.0, 300.0, (n_wind, 3))  # winds are fast: far from the stars' field
        wmass = np.full(n_wind, np.median(mass))
        wsft = -rng.uniform(0.05, a, n_wind)  # wind cells: <= 0 (the sign is the flag)
        wsft[::7] = 0.0
        pos, vel = np.insert(pos, where, wpos, axis=0), np.insert(vel, where, wvel, axis=0)
        mass, sft = np.insert(mass, where, wmass), np.insert(sft, where, wsft)
    n = len(mass)
    # physical kpc -> ckpc/h and Msun -> 1e10 Msun/h: with the file's stated
    # units (to_cgs, UnitLength_in_cm), or the documented kpc and 1e10 Msun
    # of a cutout that states none.
    ckpc_h = (1.0 if cutout else KPC_CM / CM_PER_KPC) * h / a
    mass_code = (1e-10 if cutout else MSUN_G / G_PER_1E10MSUN) * h
    coords = np.mod(pos * ckpc_h, box_ckpc_h)
    npart = [0, n_dark, 0, 0, n, 0]
    with h5py.File(path, "w") as f:
        hd = f.create_group("Header")
        _attrs(hd, BoxSize=np.float64(box_ckpc_h), HubbleParam=np.float64(h), Time=np.float64(a),
               Redshift=np.float64(1.0 / a - 1.0), Omega0=np.float64(0.3089), OmegaLambda=np.float64(0.6911),
               MassTable=np.array([0.0, 4.0e6 * mass_code, 0.0, 0.0, 0.0, 0.0]), Flag_Cooling=np.int32(1),
               Flag_Sfr=np.int32(1), Flag_StellarAge=np.int32(1), Flag_Metals=np.int32(1),
               Flag_Feedback=np.int32(1), Flag_DoublePrecision=np.int32(1), **_counts(npart))
        if not cutout:
            _attrs(hd, UnitLength_in_cm=np.float64(CM_PER_KPC), UnitMass_in_g=np.float64(G_PER_1E10MSUN),
                   UnitVelocity_in_cm_per_s=np.float64(1e5))
            pr = f.create_group("Parameters")
            _attrs(pr, ComovingIntegrationOn=np.int32(1), PeriodicBoundariesOn=np.int32(1),
                   HubbleParam=np.float64(h))
            f.create_group("Config")

        def dset(g, name, data, a_s, h_s, l_s, m_s, v_s, cgs):
            d = g.create_dataset(name, data=data)
            if not cutout:
                _attrs(d, a_scaling=np.float64(a_s), h_scaling=np.float64(h_s), length_scaling=np.float64(l_s),
                       mass_scaling=np.float64(m_s), velocity_scaling=np.float64(v_s), to_cgs=np.float64(cgs))

        p4 = f.create_group("PartType4")
        dset(p4, "Coordinates", coords, 1.0, -1.0, 1.0, 0.0, 0.0, CM_PER_KPC)
        dset(p4, "Velocities", (vel / np.sqrt(a)).astype(np.float32), 0.5, 0.0, 0.0, 0.0, 1.0, 1e5)
        dset(p4, "Masses", (mass * mass_code).astype(np.float32), 0.0, -1.0, 0.0, 1.0, 0.0, G_PER_1E10MSUN)
        dset(p4, "GFM_StellarFormationTime", sft.astype(np.float32), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        dset(p4, "ParticleIDs", np.arange(n, dtype=np.uint64), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
        pd, vd = _dark_halo(n_dark, rng)
        p1 = f.create_group("PartType1")
        dset(p1, "Coordinates", np.mod((pd + np.asarray(offset_kpc)) * ckpc_h, box_ckpc_h), 1.0, -1.0, 1.0, 0.0,
             0.0, CM_PER_KPC)
        dset(p1, "Velocities", (vd / np.sqrt(a)).astype(np.float32), 0.5, 0.0, 0.0, 0.0, 1.0, 1e5)
        dset(p1, "ParticleIDs", np.arange(n, n + n_dark, dtype=np.uint64), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


# --- GIZMO / FIRE ----------------------------------------------------------
#
# GIZMO (Hopkins 2015, MNRAS 450, 53; the GIZMO user guide, "Snapshot &
# Initial Condition Files" and "Snapshot fields") as the FIRE-2 public data
# release documents it (Wetzel et al. 2023, ApJS 265, 44, Sect. 4 and the
# snapshot-field table): one HDF5 file with a Header (NumPart_ThisFile,
# NumPart_Total, NumPart_Total_HighWord, MassTable, Time = a in a
# cosmological run, Redshift, BoxSize in ckpc/h, HubbleParam, Omega0,
# OmegaLambda, NumFilesPerSnapshot, Flag_*), no unit attributes (GIZMO's
# default code units: kpc/h, 1e10 Msun/h, km/s), PartType4 Coordinates
# (comoving kpc/h), Velocities (km/s, peculiar v / sqrt(a)), Masses
# (1e10 Msun/h), StellarFormationTime (the scale factor at formation in a
# cosmological run, else a code time) and Metallicity (N, 11): mass
# fractions total, He, C, N, O, Ne, Mg, Si, S, Ca, Fe.

FIRE_ELEMENTS = 11


def write_fire(path, gal, h=0.702, a=0.8, omega_m=0.272, omega_l=0.728, cosmological=True, time=1.2,
               disk_without_ages=False, n_dark=2000, seed=6):
    """The galaxy as GIZMO star particles. Cosmological (FIRE-2): units
    ckpc/h, km s^-1 / sqrt(a), 1e10 Msun/h, formation scale factors in
    (0.05, a). Isolated: Time = `time` code units (kpc, km/s, 1e10 Msun,
    HubbleParam 1), formation times in (-0.5, time). disk_without_ages
    puts the first third of the galaxy in PartType2 without formation
    times or metallicities (an isolated run's old disk). Returns the
    formation times and metallicities written (float32 values) of the
    PartType4 particles, and which particles they are."""
    rng = np.random.default_rng(seed)
    n = len(gal["mass"])
    if not cosmological:
        h, a = 1.0, 1.0
    # physical kpc -> (c)kpc/h and Msun -> 1e10 Msun/h: GIZMO's default
    # units, which the file does not state (as a TNG cutout's).
    lf = h / a
    vf = 1.0 / np.sqrt(a) if cosmological else 1.0
    mf = 1e-10 * h
    star = np.arange(n) >= (n // 3 if disk_without_ages else 0)
    n4 = int(star.sum())
    tform = (rng.uniform(0.05, a, n4) if cosmological else rng.uniform(-0.5, time, n4)).astype(np.float32)
    metals = np.zeros((n4, FIRE_ELEMENTS), dtype=np.float32)
    metals[:, 0] = rng.uniform(1e-4, 0.04, n4)
    metals[:, 1] = 0.25 + 0.1 * metals[:, 0]
    box = 60000.0
    npart = [0, n_dark, n - n4, 0, n4, 0]
    with h5py.File(path, "w") as f:
        hd = f.create_group("Header")
        _attrs(hd, Time=np.float64(a if cosmological else time),
               Redshift=np.float64(1.0 / a - 1.0 if cosmological else 0.0),
               BoxSize=np.float64(box if cosmological else 0.0), HubbleParam=np.float64(h),
               Omega0=np.float64(omega_m if cosmological else 0.0),
               OmegaLambda=np.float64(omega_l if cosmological else 0.0),
               MassTable=np.array([0.0, 1e7 * mf, 0.0, 0.0, 0.0, 0.0]),
               Flag_Sfr=np.int32(1), Flag_StellarAge=np.int32(1), Flag_Metals=np.int32(FIRE_ELEMENTS),
               **_counts(npart))
        # A cosmological box stores positions in [0, BoxSize): the galaxy at
        # the origin straddles the corner, as in write_tng.
        wrap = (lambda x: np.mod(x, box)) if cosmological else (lambda x: x)
        for t, sel in ((2, ~star), (4, star)):
            if not sel.any():
                continue
            g = f.create_group("PartType%d" % t)
            g.create_dataset("Coordinates", data=wrap(gal["pos"][sel] * lf))
            g.create_dataset("Velocities", data=(gal["vel"][sel] * vf).astype(np.float32))
            g.create_dataset("Masses", data=(gal["mass"][sel] * mf).astype(np.float32))
            g.create_dataset("ParticleIDs", data=np.flatnonzero(sel).astype(np.uint32))
            if t == 4:
                g.create_dataset("StellarFormationTime", data=tform)
                g.create_dataset("Metallicity", data=metals)
        pd, vd = _dark_halo(n_dark, rng)
        p1 = f.create_group("PartType1")
        p1.create_dataset("Coordinates", data=wrap(pd * lf))
        p1.create_dataset("Velocities", data=(vd * vf).astype(np.float32))
        p1.create_dataset("ParticleIDs", data=np.arange(n, n + n_dark, dtype=np.uint32))
    return {"tform": tform.astype(np.float64), "metallicity": metals[:, 0].astype(np.float64), "star": star}


# --- tipsy -----------------------------------------------------------------
#
# The tipsy standard binary format (the N-body shop, University of
# Washington: tipsy's tipsydefs.h, "struct dump" and the gas/dark/star
# particle structs; the same layout in pynbody's documentation of its tipsy
# reader and ChaNGa's wiki "Tipsy file format"): a 32-byte header, double
# time, int nbodies, ndim, nsph, ndark, nstar, pad; then nsph gas records
# (float mass, pos[3], vel[3], rho, temp, hsmooth, metals, phi), ndark dark
# records (mass, pos[3], vel[3], eps, phi) and nstar star records (mass,
# pos[3], vel[3], metals, tform, eps, phi). "Standard" files are XDR, i.e.
# big-endian; "native" files are the machine's order (little-endian here).
# Units: G = 1, with dKpcUnit and dMsolUnit in the run's .param file; the
# velocity unit is then sqrt(G dMsolUnit Msun / (dKpcUnit kpc)), computed as
# ChaNGa does (ChaNGa wiki "Units", its units.h: GCGS 6.67e-8, MSOLG 1.99e33,
# KPCCM 3.085678e21).

CHANGA_G, CHANGA_MSOL_G, CHANGA_KPC_CM = 6.67e-8, 1.99e33, 3.085678e21


def changa_velocity_unit_kms(kpc_unit, msol_unit):
    return np.sqrt(CHANGA_G * msol_unit * CHANGA_MSOL_G / (kpc_unit * CHANGA_KPC_CM)) / 1e5


def write_changa_param(path, kpc_unit, msol_unit, achOutName="galaxy"):
    """A ChaNGa/Gasoline .param file (ChaNGa wiki, "Parameter file")."""
    with open(path, "w") as f:
        f.write("# ChaNGa parameters\n")
        f.write("achInFile     = %s.00000\nachOutName    = %s\n" % (achOutName, achOutName))
        f.write("bComove       = 0\n")
        f.write("dKpcUnit      = %.17g\n" % kpc_unit)
        f.write("dMsolUnit     = %.17g   # G = 1\n" % msol_unit)
        f.write("dDelta        = 0.001\nnSteps        = 1000\ndTheta        = 0.7\n")


def write_tipsy(path, gal, kpc_unit=1.0, msol_unit=2.325e5, big_endian=True, n_dark=2000, n_gas=500,
                double_pos=False, time=1.25, seed=3):
    """The galaxy as tipsy star particles (with some gas and dark particles
    that must be left out), in code units of (kpc_unit, msol_unit, G = 1)."""
    rng = np.random.default_rng(seed)
    e = ">" if big_endian else "<"
    pt = "f8" if double_pos else "f4"
    n_star = len(gal["mass"])
    vu = changa_velocity_unit_kms(kpc_unit, msol_unit)
    # Code units: dKpcUnit kpc, dMsolUnit Msun, and (G = 1) ChaNGa's velocity unit.
    lf = 1.0 / kpc_unit
    mf = 1.0 / msol_unit
    header = np.zeros(1, dtype=np.dtype([("time", e + "f8"), ("nbodies", e + "i4"), ("ndim", e + "i4"),
                                         ("nsph", e + "i4"), ("ndark", e + "i4"), ("nstar", e + "i4"),
                                         ("pad", e + "i4")]))
    header[0] = (time, n_gas + n_dark + n_star, 3, n_gas, n_dark, n_star, 0)
    gas_t = np.dtype([("mass", e + "f4"), ("pos", e + pt, 3), ("vel", e + "f4", 3), ("rho", e + "f4"),
                      ("temp", e + "f4"), ("hsmooth", e + "f4"), ("metals", e + "f4"), ("phi", e + "f4")])
    dark_t = np.dtype([("mass", e + "f4"), ("pos", e + pt, 3), ("vel", e + "f4", 3), ("eps", e + "f4"),
                       ("phi", e + "f4")])
    star_t = np.dtype([("mass", e + "f4"), ("pos", e + pt, 3), ("vel", e + "f4", 3), ("metals", e + "f4"),
                       ("tform", e + "f4"), ("eps", e + "f4"), ("phi", e + "f4")])
    gas = np.zeros(n_gas, dtype=gas_t)
    gas["mass"] = 1e5 * mf
    gas["pos"] = rng.normal(0.0, 10.0, (n_gas, 3)) * lf
    gas["vel"] = rng.normal(0.0, 100.0, (n_gas, 3)) / vu
    gas["temp"], gas["rho"], gas["hsmooth"] = 1e4, 1.0, 0.1
    dark = np.zeros(n_dark, dtype=dark_t)
    pd, vd = _dark_halo(n_dark, rng)
    dark["mass"], dark["pos"], dark["vel"], dark["eps"] = 1e7 * mf, pd * lf, vd / vu, 0.1
    star = np.zeros(n_star, dtype=star_t)
    star["mass"] = gal["mass"] * mf
    star["pos"] = gal["pos"] * lf
    star["vel"] = gal["vel"] / vu
    star["metals"], star["tform"], star["eps"] = rng.uniform(0.0, 0.04, n_star), rng.uniform(0.0, time, n_star), 0.05
    with open(path, "wb") as f:
        for a in (header, gas, dark, star):
            f.write(a.tobytes())
    # The star records' tform and metals as written (float32), and the units of time.
    return {"tform": star["tform"].astype(np.float64), "metallicity": star["metals"].astype(np.float64),
            "time": time, "time_unit_kpc_per_kms": kpc_unit / vu}


# --- Gadget-4 multi-file HDF5 ---------------------------------------------
#
# Gadget-4 (Springel et al. 2021, MNRAS 506, 2871; the Gadget-4
# documentation, "Snapshot file format", HDF5): with NumFilesPerSnapshot > 1
# a snapshot is the files <base>.<k>.hdf5, k = 0 ... NumFilesPerSnapshot - 1
# (in a directory snapdir_NNN/), each with a Header (NumPart_ThisFile for
# that file, int32; NumPart_Total over all files, 64-bit, so no HighWord;
# MassTable, Time, Redshift, BoxSize, NumFilesPerSnapshot), the run's
# Parameters and Config groups (the unit system UnitLength_in_cm,
# UnitMass_in_g, UnitVelocity_in_cm_per_s, HubbleParam, ComovingIntegrationOn
# in Parameters) and PartTypeN groups holding that file's particles, every
# dataset with a_scaling, h_scaling, length_scaling, mass_scaling,
# velocity_scaling and to_cgs. A file holding no particles of a type has no
# group for it.

def write_gadget4_multifile(base, gal, disk_type=2, n_dark=3000, time=1.5, seed=4):
    """An isolated Gadget-4 run (ComovingIntegrationOn = 0, units kpc,
    1e10 Msun, km/s, HubbleParam 1) split over 4 files: the galaxy as
    PartType<disk_type> in uneven contiguous runs (file 1 holds none of
    them), a dark halo as PartType1 spread over every file."""
    rng = np.random.default_rng(seed)
    n, n_files = len(gal["mass"]), 4
    cuts_star = [0, n // 3, n // 3, (3 * n) // 4, n]
    cuts_dark = [round(k * n_dark / n_files) for k in range(n_files + 1)]
    pd, vd = _dark_halo(n_dark, rng)
    lf, mf = KPC_CM / CM_PER_KPC, MSUN_G / G_PER_1E10MSUN  # physical -> code units (as stated below)
    total = [0, n_dark, 0, 0, 0, 0]
    total[disk_type] = n
    paths = []
    for k in range(n_files):
        s0, s1 = cuts_star[k], cuts_star[k + 1]
        d0, d1 = cuts_dark[k], cuts_dark[k + 1]
        this = [0, d1 - d0, 0, 0, 0, 0]
        this[disk_type] = s1 - s0
        path = "%s.%d.hdf5" % (base, k)
        paths.append(path)
        with h5py.File(path, "w") as f:
            hd = f.create_group("Header")
            _attrs(hd, NumPart_ThisFile=np.array(this, dtype=np.int32),
                   NumPart_Total=np.array(total, dtype=np.uint64), MassTable=np.zeros(6),
                   Time=np.float64(time), Redshift=np.float64(0.0), BoxSize=np.float64(0.0),
                   NumFilesPerSnapshot=np.int32(n_files))
            pr = f.create_group("Parameters")
            _attrs(pr, UnitLength_in_cm=np.float64(CM_PER_KPC), UnitMass_in_g=np.float64(G_PER_1E10MSUN),
                   UnitVelocity_in_cm_per_s=np.float64(1e5), HubbleParam=np.float64(1.0),
                   ComovingIntegrationOn=np.int32(0), NumFilesPerSnapshot=np.int32(n_files))
            f.create_group("Config")

            def dset(g, name, data, a_s, h_s, l_s, m_s, v_s, cgs):
                d = g.create_dataset(name, data=data)
                _attrs(d, a_scaling=np.float64(a_s), h_scaling=np.float64(h_s), length_scaling=np.float64(l_s),
                       mass_scaling=np.float64(m_s), velocity_scaling=np.float64(v_s), to_cgs=np.float64(cgs))

            for t, (pos, vel, mass, a, b) in {
                    1: (pd, vd, np.full(n_dark, 1e7), d0, d1),
                    disk_type: (gal["pos"], gal["vel"], gal["mass"], s0, s1)}.items():
                if b == a:
                    continue
                g = f.create_group("PartType%d" % t)
                dset(g, "Coordinates", (pos[a:b] * lf).astype(np.float32), 1.0, -1.0, 1.0, 0.0, 0.0, CM_PER_KPC)
                dset(g, "Velocities", vel[a:b].astype(np.float32), 0.5, 0.0, 0.0, 0.0, 1.0, 1e5)
                dset(g, "Masses", (mass[a:b] * mf).astype(np.float32), 0.0, -1.0, 0.0, 1.0, 0.0, G_PER_1E10MSUN)
                dset(g, "ParticleIDs", np.arange(a, b, dtype=np.uint64), 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    return paths


# --- NEMO ------------------------------------------------------------------
#
# NEMO's binary structured files (Teuben 1995, ASP Conf. Ser. 77, 398; NEMO's
# filestruct(3NEMO) and snapshot(5NEMO) manual pages): a sequence of items,
# each a 2-byte magic number ((011 << 8) + 0222 = 0x0992 singular,
# (013 << 8) + 0222 = 0x0b92 plural, octal, in the writer's byte order), a NUL-terminated type ("c"
# char, "i" int, "f" float, "d" double, "(" begins a set, ")" ends it), a
# NUL-terminated tag (none for ")"), for plural items the dimensions as
# 4-byte ints ending with 0, then the data. A snapshot is the set SnapShot
# holding Parameters (Nobj, Time) and Particles (CoordSystem = 0201402 for
# Cartesian 3-D, Mass[N], Position[N][3] and Velocity[N][3] as gyrfalcON
# writes them, or PhaseSpace[N][2][3]); a file may hold several, often after
# a History item. NEMO stores no units (gyrfalcON: G = 1).

G_KPC_KMS2_PER_MSUN = 6.67430e-8 * MSUN_G / KPC_CM / 1e10  # CODATA 2018 G, IAU 2015 Msun and kpc


def _nemo_item(e, typ, tag, data=None, dims=None):
    magic = (0o13 << 8) + 0o222 if dims is not None else (0o11 << 8) + 0o222
    out = np.array([magic], dtype=e + "u2").tobytes() + typ.encode() + b"\0"
    if typ != ")":
        out += tag.encode() + b"\0"
    if dims is not None:
        out += np.array(list(dims) + [0], dtype=e + "i4").tobytes()
    if data is not None:
        out += data
    return out


def _nemo_snapshot(e, gal, time, kpc_unit, msol_unit, vel_unit, real, phase_space):
    n = len(gal["mass"])
    r = e + real
    out = _nemo_item(e, "(", "SnapShot")
    out += _nemo_item(e, "(", "Parameters")
    out += _nemo_item(e, "i", "Nobj", np.array([n], dtype=e + "i4").tobytes())
    out += _nemo_item(e, "d", "Time", np.array([time], dtype=e + "f8").tobytes())
    out += _nemo_item(e, ")", "")
    out += _nemo_item(e, "(", "Particles")
    out += _nemo_item(e, "i", "CoordSystem", np.array([0o201402], dtype=e + "i4").tobytes())
    out += _nemo_item(e, real, "Mass", (gal["mass"] / msol_unit).astype(r).tobytes(), [n])
    pos, vel = gal["pos"] / kpc_unit, gal["vel"] / vel_unit
    if phase_space:
        ps = np.stack([pos, vel], axis=1)  # [N][2][3]
        out += _nemo_item(e, real, "PhaseSpace", ps.astype(r).tobytes(), [n, 2, 3])
    else:
        out += _nemo_item(e, real, "Position", pos.astype(r).tobytes(), [n, 3])
        out += _nemo_item(e, real, "Velocity", vel.astype(r).tobytes(), [n, 3])
    out += _nemo_item(e, ")", "")
    out += _nemo_item(e, ")", "")
    return out


def write_nemo(path, gal, kpc_unit=1.0, msol_unit=2.325e5, vel_unit=None, big_endian=False, real="f",
               phase_space=False, earlier=1):
    """gyrfalcON-style NEMO file: a History item, `earlier` snapshots of a
    smaller, shifted galaxy, then the galaxy (the last snapshot)."""
    e = ">" if big_endian else "<"
    if vel_unit is None:  # G = 1
        vel_unit = np.sqrt(G_KPC_KMS2_PER_MSUN * msol_unit / kpc_unit)
    hist = b"gyrfalcON in=ic.snp out=run.snp tstop=2 step=0.5\0"
    out = _nemo_item(e, "c", "History", hist, [len(hist)])
    for k in range(earlier):
        sub = {"pos": gal["pos"][::7] + 3.0, "vel": gal["vel"][::7], "mass": gal["mass"][::7]}
        out += _nemo_snapshot(e, sub, 0.5 * k, kpc_unit, msol_unit, vel_unit, real, phase_space)
    out += _nemo_snapshot(e, gal, 0.5 * earlier, kpc_unit, msol_unit, vel_unit, real, phase_space)
    with open(path, "wb") as f:
        f.write(out)


# --- RAMSES particle outputs ------------------------------------------------
#
# RAMSES (Teyssier 2002, A&A 385, 337; the RAMSES user's guide, "Output
# files", and the writers in its source: amr/output_amr.f90 `output_info`,
# pm/output_part.f90 `backup_part`, amr/dump_utils.f90; the RAMSES wiki,
# "Particle Families"). An output is a directory output_NNNNN/ holding
# info_NNNNN.txt, written with Fortran formats '("ncpu        =",I11)' ...
# '("unit_t      =",E23.15)' (ncpu, ndim, levelmin, levelmax, ngridmax,
# nstep_coarse, a blank line, boxlen, time, aexp, H0, omega_m, omega_l,
# omega_k, omega_b, unit_l [cm], unit_d [g/cm^3], unit_t [s], a blank line,
# "ordering type=hilbert" and the domain table), and one file
# part_NNNNN.outCCCCC per CPU (C = 1 ... ncpu, 5 digits): Fortran unformatted
# sequential records (each framed by its byte length as a 4-byte integer),
# ncpu, ndim, npart, localseed(1:4), nstar_tot, mstar_tot (real*8),
# mstar_lost (real*8), nsink, then one record per field for that CPU's npart
# particles. Since stable_17_09 the fields are position_x/y/z, velocity_x/y/z,
# mass (real*8), identity (int*8 with LONGINT, else int*4), levelp (int*4),
# family, tag (int*1), [birth_time, [metallicity]] (real*8), listed in
# part_file_descriptor.txt ("# version:  1", "# ivar, variable_name,
# variable_type", then '(I2,", ", a, ", ", a)' lines with kinds d, i, q, b);
# families: 1 dark matter, 2 stars, 3 sink clouds, 0 and < 0 tracers.
# Before that, no descriptor and no family/tag records: x, v, m, id, level,
# then tp (birth epoch, 0 for dark matter) and zp when the run forms stars.
# Code units: length unit_l, mass unit_d unit_l^3, velocity unit_l/unit_t
# (amr/units.f90; for cosmo runs unit_l = aexp boxlen_ini Mpc/h etc., so the
# products are physical).

G_CGS = 6.67430e-8  # CODATA 2018


def _fortran(f, arr, e):
    b = np.ascontiguousarray(arr).tobytes()
    n = np.array([len(b)], dtype=e + "i4").tobytes()
    f.write(n + b + n)


def write_ramses_info(path, ncpu, boxlen, time, aexp, unit_l, unit_d, unit_t, h0=0.0, omega_m=0.0,
                      omega_l=0.0, omega_b=0.0):
    with open(path, "w") as f:
        for k, v in (("ncpu", ncpu), ("ndim", 3), ("levelmin", 7), ("levelmax", 14), ("ngridmax", 500000),
                     ("nstep_coarse", 1200)):
            f.write("%-12s=%11d\n" % (k, v))
        f.write("\n")
        for k, v in (("boxlen", boxlen), ("time", time), ("aexp", aexp), ("H0", h0), ("omega_m", omega_m),
                     ("omega_l", omega_l), ("omega_k", 0.0), ("omega_b", omega_b), ("unit_l", unit_l),
                     ("unit_d", unit_d), ("unit_t", unit_t)):
            f.write("%-12s=%23.15E\n" % (k, v))
        f.write("\n")
        f.write("ordering type=%80s\n" % "hilbert")
        f.write("   DOMAIN   ind_min                 ind_max\n")
        for d in range(ncpu):
            f.write("%8d %23.15E %23.15E\n" % (d + 1, d * 8.0 ** 10 / ncpu, (d + 1) * 8.0 ** 10 / ncpu))


def write_ramses(outdir, gal, number=80, ncpu=3, unit_l_kpc=1.0, unit_m_msun=1.0e10, boxlen=600.0,
                 centre_code=None, aexp=1.0, time=0.9, descriptor=True, big_endian=False, long_ids=True,
                 metals=True, n_dark=2000, seed=5, split=(0.5, 0.0, 0.5), columns=None):
    """The galaxy as RAMSES star particles (with dark matter to be left
    out), split over `ncpu` CPU files in the proportions `split` (a CPU
    may hold none), positions in [0, boxlen) about `centre_code`
    (code units; default the box centre), units with G = 1 (unit_t =
    1/sqrt(G unit_d), as an isolated RAMSES run's units_time). With
    aexp != 1 the info file is a cosmological run's: the units given are
    then the physical ones at aexp (amr/units.f90), positions wrap around
    the periodic box. Returns the directory; `columns` (a dict), if given,
    receives the stars' birth epochs and metallicities as written, time
    and unit_t [s]."""
    rng = np.random.default_rng(seed)
    e = ">" if big_endian else "<"
    os.makedirs(outdir, exist_ok=True)
    unit_l = unit_l_kpc * KPC_CM
    unit_d = unit_m_msun * MSUN_G / unit_l ** 3
    unit_t = 1.0 / np.sqrt(G_CGS * unit_d)
    unit_v_kms = unit_l / unit_t / 1e5
    centre = np.full(3, boxlen / 2.0) if centre_code is None else np.asarray(centre_code, dtype=np.float64)
    n_star = len(gal["mass"])
    pd, vd = _dark_halo(n_dark, rng)
    pos = np.concatenate([gal["pos"] / unit_l_kpc, pd / unit_l_kpc]) + centre
    pos = np.mod(pos, boxlen)  # periodic box
    vel = np.concatenate([gal["vel"], vd]) / unit_v_kms
    mass = np.concatenate([gal["mass"], np.full(n_dark, 1e7)]) / unit_m_msun
    n = n_star + n_dark
    family = np.concatenate([np.full(n_star, 2), np.full(n_dark, 1)]).astype(np.int8)
    birth = np.concatenate([-rng.uniform(0.01, time, n_star) if aexp != 1.0 else rng.uniform(0.01, time, n_star),
                            np.zeros(n_dark)])
    metal = np.concatenate([rng.uniform(0.0, 0.04, n_star), np.zeros(n_dark)])
    if columns is not None:
        columns.update(birth=birth[:n_star].copy(), metallicity=metal[:n_star].copy(), time=time, unit_t=unit_t)
    ident = np.arange(1, n + 1)
    order = rng.permutation(n)  # CPUs hold spatial domains; any split tests the reader
    cuts = np.concatenate([[0], np.round(np.cumsum(split) / np.sum(split) * n).astype(int)])
    cuts[-1] = n
    nb = "%05d" % number
    fields = [("position_x", "d"), ("position_y", "d"), ("position_z", "d"), ("velocity_x", "d"),
              ("velocity_y", "d"), ("velocity_z", "d"), ("mass", "d"), ("identity", "q" if long_ids else "i"),
              ("levelp", "i")]
    if descriptor:
        fields += [("family", "b"), ("tag", "b")]
    fields += [("birth_time", "d")] + ([("metallicity", "d")] if metals else [])
    for c in range(ncpu):
        idx = order[cuts[c]:cuts[c + 1]] if c < len(split) else order[0:0]
        m = len(idx)
        cols = {"position_x": pos[idx, 0], "position_y": pos[idx, 1], "position_z": pos[idx, 2],
                "velocity_x": vel[idx, 0], "velocity_y": vel[idx, 1], "velocity_z": vel[idx, 2],
                "mass": mass[idx], "identity": ident[idx], "levelp": np.full(m, 9), "family": family[idx],
                "tag": np.zeros(m), "birth_time": birth[idx], "metallicity": metal[idx]}
        with open(os.path.join(outdir, "part_%s.out%05d" % (nb, c + 1)), "wb") as f:
            _fortran(f, np.array([ncpu], dtype=e + "i4"), e)
            _fortran(f, np.array([3], dtype=e + "i4"), e)
            _fortran(f, np.array([m], dtype=e + "i4"), e)
            _fortran(f, np.array([11, 22, 33, 44], dtype=e + "i4"), e)  # localseed
            _fortran(f, np.array([n_star], dtype=e + "i4"), e)  # nstar_tot
            _fortran(f, np.array([mass[:n_star].sum()], dtype=e + "f8"), e)  # mstar_tot
            _fortran(f, np.array([0.0], dtype=e + "f8"), e)  # mstar_lost
            _fortran(f, np.array([0], dtype=e + "i4"), e)  # nsink
            for name, kind in fields:
                dt = {"d": "f8", "i": "i4", "q": "i8", "b": "i1"}[kind]
                _fortran(f, cols[name].astype(e + dt if kind != "b" else "i1"), e)
    if descriptor:
        with open(os.path.join(outdir, "part_file_descriptor.txt"), "w") as f:
            f.write("# version: %2d\n" % 1)
            f.write("# ivar, variable_name, variable_type\n")
            for k, (name, kind) in enumerate(fields):
                f.write("%2d, %s, %s\n" % (k + 1, name, kind))
        with open(os.path.join(outdir, "header_%s.txt" % nb), "w") as f:
            f.write("#%12s%10s\n" % ("Family", "Count"))
            for key, count in (("DM", n_dark), ("star", n_star), ("cloud", 0), ("debris", 0), ("other", 0),
                               ("undefined", 0)):
                f.write("%13s%10d\n" % (key, count))
            f.write(" Particle fields\npos vel mass iord level family tag tform metal \n")
    h0 = 70.0 if aexp != 1.0 else 0.0
    write_ramses_info(os.path.join(outdir, "info_%s.txt" % nb), ncpu, boxlen, time, aexp, unit_l, unit_d, unit_t,
                      h0=h0, omega_m=0.3 if aexp != 1.0 else 0.0, omega_l=0.7 if aexp != 1.0 else 0.0)
    return outdir


# --- SUBFIND / FoF group catalogues ----------------------------------------
#
# IllustrisTNG / Illustris (the TNG data specifications, "Group catalogs";
# Nelson et al. 2019, ComAC 6, 2, Sect. 3): groups_NNN/fof_subhalo_tab_NNN.K.hdf5
# with Header attributes Ngroups_ThisFile, Ngroups_Total, Nsubgroups_ThisFile,
# Nsubgroups_Total, NumFiles (and the run's Time, Redshift, BoxSize,
# HubbleParam, Omega0, OmegaLambda); Group/GroupLenType (int32, Ngroups x 6),
# GroupFirstSub (int32, -1 for a group without subhaloes), GroupNsubs
# (int32); Subhalo/SubhaloLenType (int32, N x 6), SubhaloPos (float32,
# ckpc/h), SubhaloMassType (float32, 1e10 Msun/h), SubhaloGrNr. The
# snapshot holds each group's particles contiguously by type, its
# subhaloes first and in order, then its fuzz; the offsets are not stored
# in the catalogue (they follow from these lengths, or from the separate
# offsets files).
# Gadget-4 (the Gadget-4 documentation, "Group catalogues", HDF5 format):
# fof_subhalo_tab_NNN[.K].hdf5 with Header Ngroups_ThisFile, Ngroups_Total,
# Nsubhalos_ThisFile, Nsubhalos_Total, NumFiles; Group/GroupLenType,
# GroupOffsetType, GroupFirstSub, GroupNsubs; Subhalo/SubhaloLenType,
# SubhaloOffsetType, SubhaloPos, SubhaloMassType, SubhaloGroupNr, in the
# snapshot's code units.

def write_subfind(path, group_len, group_nsubs, sub_len, sub_pos_code, sub_mass_code, layout="tng",
                  h=0.6774, a=2.0 / 3.0, box_code=35000.0):
    """A one-file group catalogue. group_len (Ng, 6) and sub_len (Ns, 6)
    are particle counts by type; group g's subhaloes are the next
    group_nsubs[g] of the catalogue, in order (SUBFIND's order)."""
    group_len, sub_len = np.asarray(group_len), np.asarray(sub_len)
    ng, ns = len(group_len), len(sub_len)
    first = np.cumsum(np.concatenate([[0], group_nsubs[:-1]])).astype(np.int64)
    first = np.where(np.asarray(group_nsubs) > 0, first, -1)
    grnr = np.repeat(np.arange(ng), group_nsubs)
    with h5py.File(path, "w") as f:
        hd = f.create_group("Header")
        nsub_key = "Nsubgroups" if layout == "tng" else "Nsubhalos"
        _attrs(hd, Ngroups_ThisFile=np.int32(ng), Ngroups_Total=np.int32(ng), NumFiles=np.int32(1),
               Time=np.float64(a), Redshift=np.float64(1.0 / a - 1.0), BoxSize=np.float64(box_code),
               HubbleParam=np.float64(h), Omega0=np.float64(0.3089), OmegaLambda=np.float64(0.6911),
               **{nsub_key + "_ThisFile": np.int32(ns), nsub_key + "_Total": np.int32(ns)})
        g = f.create_group("Group")
        g.create_dataset("GroupLenType", data=group_len.astype(np.int32))
        g.create_dataset("GroupFirstSub", data=first.astype(np.int32))
        g.create_dataset("GroupNsubs", data=np.asarray(group_nsubs, dtype=np.int32))
        s = f.create_group("Subhalo")
        s.create_dataset("SubhaloLenType", data=sub_len.astype(np.int32))
        s.create_dataset("SubhaloPos", data=np.asarray(sub_pos_code, dtype=np.float32))
        s.create_dataset("SubhaloMassType", data=np.asarray(sub_mass_code, dtype=np.float32))
        s.create_dataset("SubhaloGrNr" if layout == "tng" else "SubhaloGroupNr", data=grnr.astype(np.int32))
        if layout == "gadget4":
            goff = np.concatenate([np.zeros((1, 6)), np.cumsum(group_len, axis=0)[:-1]]).astype(np.int64)
            soff = np.zeros((ns, 6), dtype=np.int64)
            for k in range(ng):
                at = goff[k].copy()
                for j in range(first[k], first[k] + group_nsubs[k]) if group_nsubs[k] > 0 else ():
                    soff[j] = at
                    at += sub_len[j]
            g.create_dataset("GroupOffsetType", data=goff)
            s.create_dataset("SubhaloOffsetType", data=soff)
