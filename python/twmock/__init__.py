"""twmock from Python: mock IFS observations of N-body barred galaxies and
their Tremaine-Weinberg pattern speeds, numpy arrays in and out
(docs/PYTHON.md).

    import twmock
    gal = twmock.make_galaxy(n_particles=200_000)
    maps = twmock.observe(gal, phi_bar=45, incl=45, psf={"fwhm_arcsec": 1.5})
    res = twmock.measure(maps, methods=["tw_average", "tw_fit"])
    res["tw_fit"]["omega_p"], res.slits["omega_p"]

Keyword arguments are the keys of a twmock config (docs/CONFIG.md) in the
section a function works on: observe() takes the `view:` and `observation:`
keys, measure() the `tw:` keys, make_galaxy() the `model:` keys,
read_snapshot() the `snapshot:` keys; a subsection is a dict
(psf={"fwhm_arcsec": 1.5}). They are resolved by the same loader and checked
by the same validate() as `twmock run`, so every default, bound and error
message is the command line's. Errors: ValueError (a bad argument or config
value), OSError (a file), ArithmeticError (an undefined measurement).
"""

from __future__ import annotations

import csv
import io
import json
import os
import warnings
from collections.abc import Mapping

import numpy as np

from . import _twmock as _c
from . import _args, _display, _progress, _units
from ._twmock import Maps, Snapshot
from ._yt import from_yt

__version__ = _c.__version__
__all__ = [
    "Maps",
    "Measurement",
    "RunResult",
    "Snapshot",
    "config_keys",
    "from_yt",
    "intrinsic",
    "make_galaxy",
    "measure",
    "observe",
    "read_maps",
    "read_snapshot",
    "run",
]

# --- keyword arguments -> config overrides ---------------------------------

_SCHEMA = _c._schema()
_FIELDS = {f["path"]: f for f in _SCHEMA}
_SECTIONS = {p.rsplit(".", k)[0] for p in _FIELDS for k in range(1, p.count(".") + 1)}


def config_keys(section=None):
    """The config keys as the command line knows them (docs/CONFIG.md).

    Parameters
    ----------
    section : str, optional
        Only the keys under this section ("observation.psf"); all by default.

    Returns
    -------
    list of dict
        One dict per key: path, type, unit, help.
    """
    if section is None:
        return list(_SCHEMA)
    return [f for f in _SCHEMA if f["path"].startswith(section + ".")]


def _children(section):
    n = len(section) + 1
    names = {p[n:].split(".")[0] for p in list(_FIELDS) + list(_SECTIONS) if p.startswith(section + ".")}
    return sorted(names)


def _yaml(value):
    """A Python value as the YAML text `--set key=value` takes."""
    if value is None:
        return "null"
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        return repr(float(value))  # shortest text that round-trips: the same double in C++
    if isinstance(value, (str, os.PathLike)):
        return json.dumps(os.fspath(value))  # a double-quoted YAML string
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{k}: {_yaml(v)}" for k, v in value.items()) + "}"
    if isinstance(value, (list, tuple, np.ndarray)):
        return "[" + ", ".join(_yaml(v) for v in value) + "]"
    raise ValueError(f"cannot give a value of type {type(value).__name__} to a config key")


def _in_key_unit(path, value):
    """A value of config key `path` in the key's unit (the schema's): a
    quantity is converted, a plain number is taken in that unit."""
    if isinstance(value, (list, tuple)):
        return [_in_key_unit(path, v) for v in value]
    if path not in _FIELDS:
        return value  # an unknown key: the loader names it, with its "did you mean"
    return _units.to_unit(value, _FIELDS[path]["unit"], path)


def _flatten(path, value, out):
    if path in _SECTIONS and isinstance(value, Mapping):
        for k, v in value.items():
            _flatten(f"{path}.{k}", v, out)
    elif path in _SECTIONS:
        example = _children(path)[0]
        raise ValueError(
            f"{path}: a section: give a dict of its keys, e.g. {path.rsplit('.', 1)[-1]}={{'{example}': ...}}"
        )
    else:
        # Unknown keys (a typo inside a dict) are named by the loader, with its "did you mean".
        out.append(f"{path}={_yaml(_in_key_unit(path, value))}")


def _overrides(sections, kwargs, context):
    """kwargs named like the keys of `sections` -> ["section.key=value", ...]."""
    sets = []
    for name, value in kwargs.items():
        for s in sections:
            path = f"{s}.{name}"
            if path in _FIELDS or path in _SECTIONS:
                _flatten(path, value, sets)
                break
        else:
            known = [c for s in sections for c in _children(s)]
            where = " or ".join(f"'{s}:'" for s in sections)
            raise ValueError(
                f"{context}: unknown keyword '{name}': not a key of {where}" + _c._did_you_mean(name, known)
            )
    return sets


def _renamed(kwargs, renames, context):
    """Old keyword spellings -> the config keys' names (incl, pa_disk, ...),
    in place, each with a DeprecationWarning."""
    for old, new in renames.items():
        if old in kwargs:
            if new in kwargs:
                raise ValueError(f"{context}: both {new} and its old spelling {old} given")
            warnings.warn(
                f"{context}: {old} is now {new} (the config key's name); {old} will be removed",
                DeprecationWarning,
                stacklevel=3,
            )
            kwargs[new] = kwargs.pop(old)
    return kwargs


def _unit_property(cls, name, unit):
    """The binding's property `name`, whose setter also takes a quantity."""
    cxx = getattr(cls, name)

    def fset(self, value):
        cxx.fset(self, None if value is None else _units.to_unit(value, unit, f"{cls.__name__}.{name}"))

    setattr(cls, name, property(cxx.fget, fset, doc=cxx.__doc__))


def _deprecated_alias(cls, old, new):
    """cls.old: the old spelling of cls.new, with a DeprecationWarning."""

    def warn():
        warnings.warn(
            f"{cls.__name__}.{old} is now {cls.__name__}.{new} (the config key's name); {old} will be removed",
            DeprecationWarning,
            stacklevel=3,
        )

    def fget(self):
        warn()
        return getattr(self, new)

    def fset(self, value):
        warn()
        setattr(self, new, value)

    setattr(cls, old, property(fget, fset, doc=f"Deprecated: {new}."))


def _check_threads(threads):
    if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)):
        raise ValueError(f"threads = {threads!r}: expected an integer >= 0 (0: OpenMP's default)")
    return int(threads)


# --- tables ----------------------------------------------------------------


# Columns that hold text even when every cell of a table is empty.
_TEXT_COLUMNS = {"method", "status", "reason", "notes", "reason_codes", "note_codes", "length_limit", "layout", "omega_true_source", "source"}


def _column(name, cells):
    """One CSV column -> a numpy array: int64, float64 (an empty cell -> NaN;
    the row's status and reason say why) or str."""
    if name in _TEXT_COLUMNS:
        return np.array(cells, dtype=str)
    filled = [c for c in cells if c != ""]
    try:
        if filled and len(filled) == len(cells) and all(str(int(c)) == c for c in filled):
            return np.array([int(c) for c in cells], dtype=np.int64)
    except ValueError:
        pass
    try:
        return np.array([float(c) if c != "" else np.nan for c in cells], dtype=np.float64)
    except ValueError:
        return np.array(cells, dtype=str)


def table_from_csv(text):
    """A twmock CSV table (results.csv, slits.csv, ...) as a numpy structured
    array; numbers are the exact doubles written (shortest round-trip text).

    Parameters
    ----------
    text : str
        The CSV text, header first.

    Returns
    -------
    numpy.ndarray
        Structured array: int64, float64 (an empty cell: NaN) or str columns.
    """
    rows = list(csv.reader(io.StringIO(text)))
    if not rows:
        return np.zeros(0)
    header, body = rows[0], rows[1:]
    cols = [_column(h, [r[k] if k < len(r) else "" for r in body]) for k, h in enumerate(header)]
    return _structured(header, cols)


def _structured(names, cols):
    dtype = [(h, c.dtype) for h, c in zip(names, cols)]
    out = np.zeros(len(cols[0]) if cols else 0, dtype=dtype)
    for h, c in zip(names, cols):
        out[h] = c
    return out


def _typed_table(columns):
    """The binding's typed columns [(name, column)] as a structured array: a
    list of str (text), int64 or float64 (NaN: an undefined number)."""
    names = [n for n, _ in columns]
    cols = [
        np.array(c, dtype=str) if isinstance(c, list) or (n in _TEXT_COLUMNS and len(c) == 0) else c
        for n, c in columns
    ]
    return _structured(names, cols)


def _pandas(table, which):
    """A structured array as a DataFrame; df.attrs["units"]: column -> unit
    (astropy's text, as the ECSV tables and to_table() carry it) for every
    column with one."""
    try:
        import pandas
    except ImportError as e:
        raise ImportError("to_pandas() needs pandas (Debian: python3-pandas)") from e
    df = pandas.DataFrame.from_records(table)
    units = {n: _display.column_unit(n, which) for n in table.dtype.names}
    df.attrs["units"] = {n: u for n, u in units.items() if u}
    return df


class Measurement:
    """The TW measurement of one map set: `results` (one row per method:
    method, omega_p, omega_err, n_slits, xc, vsys, status, reason, ...) and
    `slits` (one row per pseudo-slit), numpy structured arrays with the
    columns of `twmock measure`'s results.csv and slits.csv
    (docs/TW_METHOD.md); m["tw_fit"] is one method's row as a dict.
    `radial_tw` (methods with "twr"): one row per radial bin, the columns of
    radial_tw.csv (docs/OUTPUTS.md), else None. `truth`: the simulation's
    own truth where a key asked for it (omega_true="intrinsic" in
    read_snapshot, bar_half_length_kpc="intrinsic" here), as results.csv's
    omega_true, omega_true_source, bar_half_length_kpc columns (a dict)."""

    def __init__(self, raw):
        self.results_csv = raw["results_csv"]
        self.slits_csv = raw["slits_csv"]
        self.results = _typed_table(raw["results"])
        self.slits = _typed_table(raw["slits"])
        self.pa_scan = _typed_table(raw["pa_scan"]) if raw["pa_scan"] is not None else None
        # methods including "twr": Omega_p(R), one row per radial bin (radial_tw.csv's columns)
        self.radial_tw = _typed_table(raw["radial_tw"]) if raw["radial_tw"] is not None else None
        # The slits' convergence profiles: profiles.csv's columns (pair, side, offset_arcsec,
        # profile_half_length_kpc, num, den, profile_omega_p), one row per slit and half-length.
        self.profiles = _typed_table(raw["profiles"])
        # The angles named as the config keys (incl, pa_disk, phi_bar), in deg.
        self.incl, self.pa_disk, self.phi_bar = raw["incl_deg"], raw["pa_disk_deg"], raw["phi_bar_deg"]
        for k in (
            "xc_vsys",
            "footprint",
            "slit_width_arcsec",
            "phi_bar_source",
            "inner_extent_kpc",
            "inner_rule",
            "two_pattern",
            "truth",
        ):
            setattr(self, k, raw[k])

    @property
    def methods(self):
        return [str(m) for m in self.results["method"]]

    def __getitem__(self, method):
        for row in self.results:
            if row["method"] == method:
                return {k: (row[k].item() if hasattr(row[k], "item") else row[k]) for k in row.dtype.names}
        raise KeyError(f"{method!r}: measured methods are {', '.join(self.methods)}")

    def to_pandas(self):
        """(results, slits) as pandas DataFrames, each column's unit in
        df.attrs["units"] (a dict column -> astropy unit text)."""
        return _pandas(self.results, "results"), _pandas(self.slits, "slits")

    def to_table(self, which="results"):
        """One table as an astropy QTable, with units on every dimensional
        column (docs/OUTPUTS.md lists them).

        Parameters
        ----------
        which : {"results", "slits", "pa_scan", "radial_tw", "profiles"}
            The table: one row per method, per pseudo-slit, per trial PA,
            per radial bin or per point of a slit's convergence profile.

        Returns
        -------
        astropy.table.QTable
            Columns in km/s/kpc, kpc, km/s, deg, arcsec, Mpc as their
            names say; text and counts without a unit.
        """
        tables = {
            "results": self.results,
            "slits": self.slits,
            "pa_scan": self.pa_scan,
            "radial_tw": self.radial_tw,
            "profiles": self.profiles,
        }
        if which not in tables:
            raise ValueError(f"Measurement.to_table: which = {which!r}: expected one of {', '.join(tables)}")
        if tables[which] is None:
            raise ValueError(f"Measurement.to_table: no {which} table in this measurement")
        return _display.qtable(tables[which], which, meta={"incl": self.incl, "pa_disk": self.pa_disk})

    def plot(self, axes=None):
        """Omega_p per pseudo-slit with each method's value, the slits' <V>
        against <X> with the TW fit and the convergence profiles, Omega_p
        against slit half-length (matplotlib: three axes, or two without
        the profiles); returns the axes."""
        return _display.measurement_plot(self, axes)

    def __repr__(self):
        return _display.measurement_repr(self)

    def _repr_html_(self):
        return _display.measurement_html(self)


for _old, _new in (("incl_deg", "incl"), ("pa_disk_deg", "pa_disk"), ("phi_bar_deg", "phi_bar")):
    _deprecated_alias(Measurement, _old, _new)


class RunResult:
    """A campaign run's directory and its tables (docs/OUTPUTS.md)."""

    def __init__(self, summary):
        self.out = summary["out"]
        self.summary = summary

    def _read(self, stem):
        # stem.csv, or stem.ecsv (output.table_format: ecsv): its rows are the
        # same CSV lines under a '#' header.
        path = os.path.join(self.out, stem + ".csv")
        if not os.path.exists(path) and os.path.exists(os.path.join(self.out, stem + ".ecsv")):
            path = os.path.join(self.out, stem + ".ecsv")
        with open(path, encoding="utf-8") as f:
            lines = f.readlines()
        header = next((k for k, line in enumerate(lines) if not line.startswith("#")), len(lines))
        return table_from_csv("".join(lines[header:]))

    @property
    def results(self):
        return self._read("results")

    @property
    def slits(self):
        return self._read("slits")

    def to_pandas(self):
        """(results, slits) as pandas DataFrames, units in df.attrs["units"]."""
        return _pandas(self.results, "results"), _pandas(self.slits, "slits")

    def __repr__(self):
        return f"<twmock.RunResult {self.summary['n_tasks']} tasks in {self.out}>"


# --- the pipeline's stages -------------------------------------------------


def read_snapshot(path, *, threads=0, **snapshot):
    """Read an N-body snapshot and put it in the disk frame, as a campaign does.

    Parameters
    ----------
    path : str or os.PathLike
        HDF5 (Gadget-4, AREPO, GIZMO, SWIFT, EAGLE, TNG), Gadget-2 binary,
        tipsy, NEMO, RAMSES or ASCII (docs/SNAPSHOTS.md).
    threads : int, default 0
        OpenMP threads (0: OpenMP's default).
    **snapshot
        The `snapshot:` config keys: types, format,
        units={length_kpc, velocity_kms, mass_msun, divide_by_h}, centre,
        align_bar, omega_true [km/s/kpc], centre_kpc, aperture_kpc [kpc], ...
        Quantities are converted to the keys' units.

    Returns
    -------
    Snapshot
    """
    sets = [f"snapshot.path={_yaml(path)}"] + _overrides(["snapshot"], snapshot, "twmock.read_snapshot")
    return _c._read_snapshot(sets, _check_threads(threads))


def make_galaxy(*, threads=0, **model):
    """Sample the built-in barred galaxy (docs/MODEL.md), in the disk frame.

    Parameters
    ----------
    threads : int, default 0
        OpenMP threads (0: OpenMP's default).
    **model
        The `model:` config keys: n_particles, seed, omega_bar_kms_kpc
        [km/s/kpc], scale_length_kpc [kpc], spiral={...}, ... Quantities are
        converted to the keys' units.

    Returns
    -------
    Snapshot
        Its omega_true is the model's pattern speed.
    """
    return _c._make_galaxy(_overrides(["model"], model, "twmock.make_galaxy"), _check_threads(threads))


def _snapshot_from_arrays(pos, vel, mass, type=None):
    """A Snapshot from arrays, used as given (no centring, no alignment).

    Parameters
    ----------
    pos : array_like or quantity, shape (N, 3)
        Positions [kpc]; any real dtype, any strides (read in place and
        stored once as float32, as a file reader stores them).
    vel : array_like or quantity, shape (N, 3)
        Velocities [km/s].
    mass : array_like or quantity, shape (N,), or one number
        Masses [Msun].
    type : array_like of int, shape (N,), or int, optional
        Gadget particle types 0-5 (default 4, stars).

    Returns
    -------
    Snapshot
        Call to_disk_frame() (or centre(), align_bar()) to centre it and put
        the bar along +x.

    Raises
    ------
    ValueError
        A shape, a length that differs from pos's, no particles, a
        non-finite value or a negative mass (naming the array and the
        particle), more particles than memory holds, or a quantity not
        convertible to the argument's unit.
    TypeError
        An array that does not hold real numbers (object, complex, bool,
        str), or a type array that does not hold integers.

    Notes
    -----
    The arrays are copied (into float32 columns) before the call returns;
    read-only, strided, big-endian and memory-mapped arrays give the
    numbers their values are.
    """
    ctx = "Snapshot.from_arrays"
    pos = _args.array(_units.to_unit(pos, "kpc", ctx + ": pos"), "pos", ctx)
    vel = _args.array(_units.to_unit(vel, "km/s", ctx + ": vel"), "vel", ctx)
    mass = _args.array(_units.to_unit(mass, "Msun", ctx + ": mass"), "mass", ctx)
    return Snapshot._from_arrays(pos, vel, mass, _args.optional_array(type, "type", ctx))


Snapshot.from_arrays = staticmethod(_snapshot_from_arrays)


def observe(snapshot, *, threads=0, **keys):
    """One mock IFS view of `snapshot`, as a task of `twmock run` makes it.

    Parameters
    ----------
    snapshot : Snapshot
    threads : int, default 0
        OpenMP threads of the projection (0: OpenMP's default). The GIL is
        released for the whole view.
    **keys
        The `view:` keys (phi_bar, incl, pa_disk, dpa [deg]) and the
        `observation:` keys (psf={"fwhm_arcsec": ...}, noise={...},
        binning={...}, recast, cube={...}, spaxel_arcsec [arcsec],
        distance_mpc [Mpc], ...). Quantities are converted to the keys' units.

    Returns
    -------
    Maps

    Raises
    ------
    ValueError
        An unknown key, a value out of its bounds (the command line's
        message) or a sweep (a list for a scalar key).
    """
    if not isinstance(snapshot, Snapshot):
        raise ValueError("twmock.observe: expected a twmock.Snapshot (read_snapshot, make_galaxy, Snapshot.from_arrays)")
    sets = _overrides(["view", "observation"], keys, "twmock.observe")
    return _c._observe(snapshot, sets, _check_threads(threads))


# read_maps' keywords with a dimension, and their units.
_READ_MAPS_UNITS = {
    "incl": "deg",
    "sky_pa": "deg",
    "pa_disk": "deg",
    "spaxel_arcsec": "arcsec",
    "distance_mpc": "Mpc",
    "vsys_kms": "km/s",
    "vsys_tolerance_kms": "km/s",
}


def read_maps(path, *, layout="auto", **options):
    """Read a map set as `twmock measure` reads it (docs/REAL_DATA.md).

    Parameters
    ----------
    path : str or os.PathLike
        A twmock mock, MaNGA DAP MAPS, GIST/nGIST, PHANGS-MUSE or a layout
        `user` file.
    layout : str, default "auto"
        auto, twmock, manga-dap, gist, phangs or user.
    **options
        The geometry: incl [deg], sky_pa [deg] (the receding half, N through
        E, as --pa) or pa_disk [deg] (on the grid, as --pa-grid),
        centre_sky=(ra, dec) [deg], centre_pix=(x, y) [pixels, 0-based],
        spaxel_arcsec [arcsec], distance_mpc [Mpc], vsys_kms [km/s]; line,
        mask_bits; for layout user flux_ext, velocity_ext, dispersion_ext,
        flux_err_ext, velocity_err_ext, mask_ext, binid_ext, cube_ext,
        flux_plane, velocity_plane, errors_are_ivar. Quantities are
        converted to those units; incl_deg, sky_pa_deg and pa_disk_deg are
        the old spellings (DeprecationWarning).

    Returns
    -------
    Maps
        maps.survey says what was resolved and from where.

    Raises
    ------
    OSError
        A missing or damaged file, or not the layout it claims.
    ValueError
        An unknown or bad option.
    """
    ctx = "twmock.read_maps"
    _renamed(options, {"incl_deg": "incl", "sky_pa_deg": "sky_pa", "pa_disk_deg": "pa_disk"}, ctx)
    for k, v in options.items():
        if k in _READ_MAPS_UNITS:
            options[k] = _units.to_unit(v, _READ_MAPS_UNITS[k], f"{ctx}: {k}")
        elif k == "centre_sky" and v is not None:
            options[k] = tuple(_units.to_unit(c, "deg", f"{ctx}: centre_sky") for c in v)
    return _c._read_maps(os.fspath(path), layout=layout, **options)


def _maps_from_arrays(
    flux,
    vel,
    *,
    spaxel_arcsec,
    distance_mpc,
    incl=None,
    pa_disk=None,
    centre_pix=None,
    sigma=None,
    flux_err=None,
    vel_err=None,
    mask=None,
    binid=None,
    **old_names,
):
    """Maps from arrays of shape (ny, nx): row = Y_grid, as astropy shows a
    FITS image; any real dtype and strides.

    Parameters
    ----------
    flux : array_like or quantity
        Surface brightness, any one unit (TW divides it out); non-finite
        masks the spaxel.
    vel : array_like or quantity
        Line-of-sight velocity [km/s]; non-finite masks the spaxel.
    spaxel_arcsec : float or quantity
        Spaxel side [arcsec].
    distance_mpc : float or quantity
        Distance [Mpc].
    incl : float or quantity, optional
        Inclination [deg]; measure() needs one.
    pa_disk : float or quantity, optional
        Disk PA on the grid [deg], from +Y_grid towards +X_grid; 90 (the
        default) puts the major axis along the rows.
    centre_pix : (float, float), optional
        Galaxy centre (x, y) in 0-based pixels; the middle of the grid by
        default.
    sigma, vel_err : array_like or quantity, optional
        Dispersion and velocity error [km/s].
    flux_err : array_like or quantity, optional
        Flux error, in the flux's unit.
    mask : array_like, optional
        Non-zero masks the spaxel.
    binid : array_like of int, optional
        Voronoi bin of each spaxel.

    Returns
    -------
    Maps

    Raises
    ------
    ValueError
        A shape that is not flux's, an empty or oversized map, a
        non-finite or out-of-range number (incl, spaxel_arcsec, ...), a
        non-integer binid, a masked array with masked values as mask or
        binid; each naming the argument.
    TypeError
        An array that does not hold real numbers (object, complex, str;
        bool except for mask), or a number that is not a real number.

    Notes
    -----
    incl_deg and pa_disk_deg are the old spellings of incl and pa_disk
    (DeprecationWarning). The arrays are copied before the call returns;
    read-only, strided, big-endian and memory-mapped arrays give the
    numbers their values are; a masked array's masked values mask their
    spaxels.
    """
    ctx = "Maps.from_arrays"
    given = {k: v for k, v in (("incl", incl), ("pa_disk", pa_disk)) if v is not None}
    given = _renamed({**given, **old_names}, {"incl_deg": "incl", "pa_disk_deg": "pa_disk"}, ctx)
    unknown = sorted(set(given) - {"incl", "pa_disk"})
    if unknown:
        raise TypeError(f"{ctx}() got an unexpected keyword argument '{unknown[0]}'")
    incl = given.get("incl")
    pa_disk = given.get("pa_disk", 90.0)
    flux, flux_err = _units.strip_same_unit([flux, flux_err], ["flux", "flux_err"], ctx)
    kms = {k: _units.to_unit(v, "km/s", f"{ctx}: {k}") for k, v in (("vel", vel), ("sigma", sigma), ("vel_err", vel_err))}
    planes = {"flux": flux, "vel": kms["vel"], "sigma": kms["sigma"], "flux_err": flux_err, "vel_err": kms["vel_err"]}
    # A masked array's masked values are NaN: the spaxel is masked, as a NaN in the plane masks it.
    a = {k: _args.optional_array(v, k, ctx, masked_as_nan=True) for k, v in planes.items()}
    number = lambda name, value, unit: _args.real(_units.to_unit(value, unit, f"{ctx}: {name}"), name, ctx)  # noqa: E731
    return Maps._from_arrays(
        a["flux"],
        a["vel"],
        number("spaxel_arcsec", spaxel_arcsec, "arcsec"),
        number("distance_mpc", distance_mpc, "Mpc"),
        None if incl is None else number("incl", incl, "deg"),
        number("pa_disk", pa_disk, "deg"),
        None if centre_pix is None else _args.pair(centre_pix, "centre_pix", ctx),
        a["sigma"],
        a["flux_err"],
        a["vel_err"],
        _args.optional_array(mask, "mask", ctx),
        _args.optional_array(binid, "binid", ctx),
    )


Maps.from_arrays = staticmethod(_maps_from_arrays)


Snapshot.__repr__ = _display.snapshot_repr
Snapshot._repr_html_ = _display.snapshot_html
Maps.__repr__ = _display.maps_repr
Maps._repr_html_ = _display.maps_html


def _maps_plot(self, ax=None, quantity="vel", slits=None):
    """Draw one map plane (matplotlib imshow, arcsec from the centre).

    Parameters
    ----------
    ax : matplotlib.axes.Axes, optional
        Where to draw; the current axes by default.
    quantity : {"vel", "flux", "sigma", "vel_err", "flux_err"}
        The plane (flux as log10).
    slits : Measurement, optional
        Draw the pseudo-slits this measurement selected.

    Returns
    -------
    matplotlib.axes.Axes
    """
    return _display.maps_plot(self, ax, quantity, slits)


Maps.plot = _maps_plot
_unit_property(Maps, "incl", "deg")
_unit_property(Maps, "pa_disk", "deg")
_unit_property(Snapshot, "omega_true", "km/s/kpc")
_deprecated_alias(Maps, "incl_deg", "incl")
_deprecated_alias(Maps, "pa_disk_deg", "pa_disk")


def measure(maps, *, threads=0, **tw):
    """The TW method on `maps`, as `twmock measure` runs it.

    Parameters
    ----------
    maps : Maps
    threads : int, default 0
        OpenMP threads (0: OpenMP's default).
    **tw
        The `tw:` keys (methods, slits, slit_width_arcsec [arcsec],
        footprint, half_length_kpc [kpc], xc_vsys={...}, uncertainty={...},
        pa_scan={...}, ...); quantities are converted to the keys' units. Not
        given: methods tw_average and tw_fit (and mk with an LOSVD cube,
        for maps not made by observe(): those are measured as a campaign
        task, with tw.methods' default and one row per method, as in
        `twmock run`'s results.csv), the slit width the whole number of
        spaxels nearest 1.2", the footprint aligned where spaxel rows tile
        the slits, else exact.

    Returns
    -------
    Measurement

    Raises
    ------
    ArithmeticError
        A measurement the method cannot define (e.g. maps without an
        inclination, a field scaled by an Re the maps do not have).
    """
    if not isinstance(maps, Maps):
        raise ValueError("twmock.measure: expected a twmock.Maps (observe, read_maps, Maps.from_arrays)")
    sets = _overrides(["tw"], tw, "twmock.measure")
    raw = _c._measure(
        maps, sets, "methods" in tw, "slit_width_arcsec" in tw, "footprint" in tw, _check_threads(threads)
    )
    return Measurement(raw)


def run(
    config=None,
    *,
    out=None,
    overrides=None,
    snapshots=(),
    resume=False,
    quiet=True,
    threads=0,
    fft_wisdom=None,
    fft_measure=False,
    progress=None,
):
    """A campaign, exactly `twmock run` (its outputs in `out`, docs/OUTPUTS.md).

    Parameters
    ----------
    config : str, os.PathLike or dict, optional
        A YAML file, or a dict of sections ({"view": {"incl": [30, 60]}}).
    out : str or os.PathLike, optional
        The run directory.
    overrides : dict, optional
        Key paths to values ({"view.incl": 60}), as --set; quantities are
        converted to the keys' units.
    snapshots : path or list of paths
        As --snapshot.
    resume, quiet, threads, fft_wisdom, fft_measure
        As the command's --resume, --quiet, --threads, --fft-wisdom,
        --fft-measure.
    progress : bool or callable, optional
        True: a tqdm bar (if tqdm is importable, else a line on stderr);
        a callable: called as progress(done, total) in tasks, from the
        calling thread, after each completed group of tasks.

    Returns
    -------
    RunResult

    Raises
    ------
    KeyboardInterrupt
        Ctrl-C (checked every 0.1 s): the run stops after the groups in
        progress, as `twmock run` on SIGINT: its temporary files removed,
        no output written, the groups done kept for resume=True.
    """
    sets = []
    path = None
    if isinstance(config, Mapping):
        for section, value in config.items():
            if section not in _SECTIONS:
                raise ValueError(
                    f"twmock.run: unknown section '{section}'" + _c._did_you_mean(section, _children_top())
                )
            _flatten(section, value, sets)
    elif config is not None:
        path = os.fspath(config)
    for key, value in (overrides or {}).items():
        if isinstance(value, Mapping) and key in _SECTIONS:
            _flatten(key, value, sets)
        else:
            sets.append(f"{key}={_yaml(_in_key_unit(key, value))}")
    snaps = [snapshots] if isinstance(snapshots, (str, os.PathLike)) else list(snapshots)
    threads = _check_threads(threads)
    with _progress.callback(progress, "tasks", "twmock.run") as callback:
        summary = _c._run(
            path,
            sets,
            [os.fspath(s) for s in snaps],
            "" if out is None else os.fspath(out),
            bool(resume),
            bool(quiet),
            threads,
            "" if fft_wisdom is None else os.fspath(fft_wisdom),
            bool(fft_measure),
            callback,
        )
    return RunResult(summary)


def _children_top():
    return sorted({p.split(".")[0] for p in _FIELDS})


def intrinsic(snapshots, *, out=None, progress=None, **options):
    """The simulation's own truth from its particles, exactly `twmock intrinsic`
    (docs/INTRINSIC.md): pattern speed, bar angle, A2, bar length, Re,
    corotation.

    Parameters
    ----------
    snapshots : path, glob or list of paths
        One snapshot, or a series in increasing time.
    out : str or os.PathLike, optional
        Also write the command's files there.
    **options
        As the command's: method, times_gyr [Gyr], time_unit_gyr [Gyr],
        time_unit, bar_length, omega_region, annulus_width_kpc [kpc],
        r_max_kpc [kpc], min_a2, phase_tolerance_deg [deg], a2_fraction,
        asymmetric_drift (default True), all_modes; and the `snapshot:` read
        keys types, format, units. Quantities are converted to the unit
        their name ends with.
    progress : bool or callable, optional
        As run()'s, in snapshots analysed.

    Returns
    -------
    dict
        The intrinsic.json summary, with the readers' notes.

    Raises
    ------
    KeyboardInterrupt
        Ctrl-C: the analysis stops after the snapshot in progress, before
        any file is written.
    """
    snaps = [snapshots] if isinstance(snapshots, (str, os.PathLike)) else list(snapshots)
    read_keys = {k: options.pop(k) for k in list(options) if k in ("types", "format", "units")}
    options = {k: _units.by_suffix(k, v, "twmock.intrinsic") for k, v in options.items()}
    read_sets = _overrides(["snapshot"], read_keys, "twmock.intrinsic")
    with _progress.callback(progress, "snapshots", "twmock.intrinsic") as callback:
        raw = _c._intrinsic(
            [os.fspath(s) for s in snaps], read_sets, None if out is None else os.fspath(out), callback, **options
        )
    summary = json.loads(raw["json"])
    summary["notes"] = raw["notes"]
    return summary
