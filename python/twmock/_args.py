"""Arguments from Python checked at the edge, before the compiled module
reads them: each refusal names the argument. Arrays are only made arrays
here (np.asanyarray: no copy, dtype, byte order and strides kept); their
dtype, shape and size are checked by the module (python/src/array_args.hpp),
which copies them into its own storage with the GIL held."""

from __future__ import annotations

import numbers

import numpy as np


def array(value, name, ctx, masked_as_nan=False):
    """`value` as a numpy array; ValueError naming `name` if numpy cannot
    make one (a ragged list). A masked array: its masked values as NaN where
    NaN masks a spaxel (`masked_as_nan`), else refused if any is masked (its
    hidden values would be read as data)."""
    if isinstance(value, np.ma.MaskedArray):
        if masked_as_nan and value.dtype.kind in "iuf":
            value = value.astype(np.float64).filled(np.nan)
        elif np.ma.is_masked(value):
            raise ValueError(f"{ctx}: {name}: a masked array with masked values: give plain values (no mask here)")
        else:
            value = value.data
    try:
        return np.asanyarray(value)
    except (ValueError, TypeError) as e:
        raise ValueError(f"{ctx}: {name}: not an array of numbers ({e})") from None


def optional_array(value, name, ctx, masked_as_nan=False):
    return None if value is None else array(value, name, ctx, masked_as_nan)


def real(value, name, ctx):
    """A real number as float: TypeError naming `name` for a bool, a string,
    a complex or an array of more than one value; ValueError for a number
    beyond float64."""
    if isinstance(value, np.ndarray) and value.ndim == 0:
        value = value[()]
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (numbers.Real, np.integer, np.floating)):
        raise TypeError(f"{ctx}: {name} = {value!r}: expected a real number")
    try:
        return float(value)
    except OverflowError:
        raise ValueError(f"{ctx}: {name} = {value!r}: beyond the range of a float64") from None


def pair(value, name, ctx):
    """Two real numbers, as a tuple of floats."""
    try:
        items = list(value)
    except TypeError:
        raise TypeError(f"{ctx}: {name} = {value!r}: expected two numbers (x, y)") from None
    if len(items) != 2:
        raise ValueError(f"{ctx}: {name} = {value!r}: expected two numbers (x, y), got {len(items)}")
    return (real(items[0], f"{name}[0]", ctx), real(items[1], f"{name}[1]", ctx))
