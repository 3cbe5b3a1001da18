"""Units at the edge: an argument with a dimension may be an astropy
Quantity, a unyt array or a pynbody SimArray, converted here to the unit the
function documents; a plain number or array is taken in that unit. Duck
typed, so none of the three packages is needed:

- astropy: ``Quantity.unit`` and ``Quantity.to_value(unit)``
  (docs.astropy.org, units/quantity);
- unyt: ``unyt_array.units`` and ``unyt_array.to_value(units)``
  (unyt.readthedocs.io, usage: "Converting units");
- pynbody: ``SimArray.units`` and ``SimArray.in_units(unit)``, a copy
  converted in the array's cosmological context (a, h), ``units`` being
  ``no_unit`` (which has ``_no_unit``) when the array has none
  (pynbody/array.py, "Getting the array in specified units").
"""

from __future__ import annotations

import numpy as np

# Every unit an argument of twmock takes, with its spelling in astropy, unyt
# and pynbody (None: pynbody has no such unit).
SPELLINGS = {
    "kpc": ("kpc", "kpc", "kpc"),
    "pc": ("pc", "pc", "pc"),
    "Mpc": ("Mpc", "Mpc", "Mpc"),
    "km/s": ("km / s", "km/s", "km s**-1"),
    "Msun": ("Msun", "Msun", "Msol"),
    "deg": ("deg", "degree", None),
    "arcsec": ("arcsec", "arcsec", None),
    "Gyr": ("Gyr", "Gyr", "Gyr"),
    "s": ("s", "s", "s"),
    "km/s/kpc": ("km / (kpc s)", "km/(s*kpc)", "km s**-1 kpc**-1"),
}

# Argument names that carry their unit as a suffix (read_maps, intrinsic).
SUFFIXES = {
    "_kms_kpc": "km/s/kpc",
    "_kpc": "kpc",
    "_pc": "pc",
    "_mpc": "Mpc",
    "_kms": "km/s",
    "_msun": "Msun",
    "_deg": "deg",
    "_arcsec": "arcsec",
    "_gyr": "Gyr",
}


def _kind(value):
    if hasattr(value, "unit") and hasattr(value, "to_value"):
        return "astropy"
    if hasattr(value, "units") and hasattr(value, "to_value"):
        return "unyt"
    if hasattr(value, "units") and hasattr(value, "in_units"):
        return "pynbody"
    return None


def to_unit(value, unit, name):
    """`value` in `unit` (a key of SPELLINGS) as a float or a numpy array;
    a value without a unit is returned as it is. ValueError naming `name`
    and both units when the value's unit is not convertible to `unit`."""
    kind = _kind(value)
    if kind is None:
        return value
    if unit not in SPELLINGS:
        raise ValueError(f"{name}: takes a plain number ({unit or 'dimensionless'}), not a quantity in {_unit_text(value)}")
    astropy_unit, unyt_unit, pynbody_unit = SPELLINGS[unit]
    if kind == "pynbody" and hasattr(value.units, "_no_unit"):
        raise ValueError(f"{name}: a pynbody array without units: give it its units, or plain numbers in {unit}")
    if kind == "pynbody" and pynbody_unit is None:
        raise ValueError(f"{name}: pynbody has no unit {unit}: give plain numbers in {unit}")
    try:
        if kind == "astropy":
            out = value.to_value(astropy_unit)
        elif kind == "unyt":
            out = value.to_value(unyt_unit)
        else:
            out = value.in_units(pynbody_unit)
    except Exception:  # each package's own conversion error (astropy's is a ValueError, unyt's and pynbody's not)
        raise ValueError(f"{name}: a quantity in {_unit_text(value)} is not convertible to {unit}") from None
    out = np.asarray(out, dtype=float)
    return float(out) if out.ndim == 0 else out


def _unit_text(value):
    u = value.unit if hasattr(value, "unit") else value.units
    text = u.to_string() if hasattr(u, "to_string") else str(u)
    return f"'{text}'"


def by_suffix(name, value, context):
    """A keyword named with its unit suffix (distance_mpc, incl_deg) in that unit."""
    for suffix, unit in SUFFIXES.items():
        if name.endswith(suffix):
            return to_unit(value, unit, f"{context}: {name}")
    if _kind(value) is not None:
        raise ValueError(f"{context}: {name}: takes a plain value, not a quantity in {_unit_text(value)}")
    return value


def strip_same_unit(values, names, context):
    """Arrays of one arbitrary unit (flux and flux_err: TW divides it out):
    their numbers, if every one with a unit has the same unit."""
    units = {n: _unit_text(v) for n, v in zip(names, values) if v is not None and _kind(v) is not None}
    if len(set(units.values())) > 1:
        raise ValueError(
            f"{context}: " + " and ".join(f"{n} in {u}" for n, u in units.items()) + ": give them in one unit"
        )
    out = []
    for v in values:
        if v is None or _kind(v) is None:
            out.append(v)
        else:  # astropy's and unyt's .value; a pynbody array is its numbers
            out.append(np.asarray(v.value if hasattr(v, "value") else v))
    return out
