"""Property-based tests (Hypothesis, Debian's python3-hypothesis) of what
Python hands the compiled module (issue 31 part 3): any generated input to
Snapshot.from_arrays, Maps.from_arrays and any generated `view:`,
`observation:` and `tw:` keywords to observe() and measure() gives either a
result or a ValueError/TypeError, never a crash (a crash ends this process:
ctest reports it), a hang (ctest's timeout) or a result holding NaN; and the
valid variants of an array (dtype width, byte order, strides, read-only,
memory-mapped) give identical numbers.

Not collected by the test_python run (the name does not start with test_):
ctest runs it as test_python_property. Deterministic (derandomize: the same
examples every run); TWMOCK_HYPOTHESIS_EXAMPLES sets the number of examples
of each test (default 40, about a minute on 2 loaded cores). Under
AddressSanitizer: docs/RELIABILITY.md, "Python under ASan"."""

import os

import numpy as np
import pytest
from hypothesis import HealthCheck, event, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

import twmock

EXAMPLES = int(os.environ.get("TWMOCK_HYPOTHESIS_EXAMPLES", "40"))
SETTINGS = settings(
    max_examples=EXAMPLES,
    deadline=None,
    derandomize=True,
    database=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large, HealthCheck.filter_too_much],
)
REFUSED = (ValueError, TypeError)


def refused(e):
    """Counted in --hypothesis-show-statistics: how many inputs each way."""
    event(f"refused: {type(e).__name__}")

# --- anything -------------------------------------------------------------------

dtypes = st.one_of(
    hnp.scalar_dtypes(),  # bool, integers, floats, complex, datetimes, both byte orders
    hnp.byte_string_dtypes(max_len=4),
    hnp.unicode_string_dtypes(max_len=4),
    st.just(np.dtype(object)),
    st.just(np.dtype([("a", "<f8"), ("b", ">i4")])),
)


@st.composite
def any_array(draw, max_dims=3, max_side=6):
    dtype = draw(dtypes)
    shape = draw(hnp.array_shapes(min_dims=0, max_dims=max_dims, min_side=0, max_side=max_side))
    if dtype == np.dtype(object):
        return np.array(draw(st.lists(st.one_of(st.floats(), st.none(), st.text(max_size=2)), min_size=1, max_size=6)), dtype=object)
    a = draw(hnp.arrays(dtype, shape))
    return draw(views(a))


@st.composite
def views(draw, a):
    """`a`, or a view or copy of it with other strides, byte order or flags."""
    kind = draw(st.sampled_from(["as is", "reversed", "fortran", "read-only", "swapped", "strided"]))
    if kind == "reversed" and a.ndim:
        return a[::-1]
    if kind == "fortran":
        return np.asfortranarray(a)
    if kind == "read-only":
        b = a.copy()
        b.flags.writeable = False
        return b
    if kind == "swapped" and a.dtype.kind in "biufcmM" and a.dtype.itemsize > 1:
        return a.astype(a.dtype.newbyteorder())
    if kind == "strided" and a.ndim:
        return np.repeat(a, 2, axis=0)[::2]
    return a


anything = st.one_of(
    any_array(),
    st.none(),
    st.booleans(),
    st.integers(),
    st.floats(),
    st.complex_numbers(),
    st.text(max_size=4),
    st.lists(st.floats(), max_size=4),
    st.lists(st.lists(st.integers(-3, 3), max_size=4), max_size=4),  # ragged too
)


real_dtypes = st.sampled_from(["<f8", ">f8", "<f4", ">f4", "<f2", "g", "<i4", ">i8", "<u2", "|u1", "|i1"])


@st.composite
def real_array(draw, shape):
    """Real numbers of any dtype and byte order (any values: NaN, inf,
    beyond float32), in any layout."""
    return draw(views(draw(hnp.arrays(draw(real_dtypes), shape))))


@st.composite
def particle_args(draw):
    """pos, vel, mass, type: each of the right shape for N particles and a
    real dtype, or anything."""
    n = draw(st.integers(0, 6))
    near = lambda shape: real_array(shape)  # noqa: E731
    pos = draw(st.one_of(near((n, 3)), anything))
    vel = draw(st.one_of(near((n, 3)), near((n, 3)), anything))
    mass = draw(st.one_of(near((n,)), st.floats(0, 1e12), anything))
    types = hnp.arrays(draw(st.sampled_from(["<i8", ">i4", "|u1", "<u8"])), (n,), elements=st.integers(0, 6))
    type_ = draw(st.one_of(st.none(), st.none(), types, st.integers(-1, 6), anything))
    return pos, vel, mass, type_


def finite(snap):
    for c in ("x", "y", "z", "vx", "vy", "vz", "mass"):
        assert np.all(np.isfinite(getattr(snap, c))), c


@SETTINGS
@given(args=particle_args())
def test_snapshot_from_anything(args):
    pos, vel, mass, type_ = args
    try:
        s = twmock.Snapshot.from_arrays(pos, vel, mass, type=type_)
    except REFUSED as e:
        return refused(e)
    event("accepted")
    # Accepted: the values given, as float32, all finite (never a silent NaN).
    finite(s)
    p = np.asarray(pos, dtype=np.float64)
    assert p.ndim == 2 and p.shape == (len(s), 3)
    np.testing.assert_array_equal(s.x, p[:, 0].astype(np.float32))
    np.testing.assert_array_equal(s.vz, np.asarray(vel, dtype=np.float64)[:, 2].astype(np.float32))


@st.composite
def maps_args(draw):
    """Maps.from_arrays' arguments: planes of one shape and real dtypes
    (any values), masks and bin ids, plausible and implausible numbers; or
    anything."""
    shape = (draw(st.integers(0, 5)), draw(st.integers(0, 5)))
    plane = st.one_of(real_array(shape), real_array(shape), anything)
    optional = st.one_of(st.none(), st.none(), real_array(shape), anything)
    return dict(
        flux=draw(plane), vel=draw(plane),
        mask=draw(st.one_of(optional, hnp.arrays(bool, shape))),
        binid=draw(st.one_of(optional, hnp.arrays("<i4", shape, elements=st.integers(-2, 4)))),
        spaxel_arcsec=draw(st.one_of(st.floats(0.1, 2), st.floats(), st.integers(), st.text(max_size=2))),
        distance_mpc=draw(st.one_of(st.floats(1, 100), st.floats(), anything)),
        incl=draw(st.one_of(st.none(), st.floats(0, 90), st.floats(), anything)),
        pa_disk=draw(st.one_of(st.floats(0, 180), st.floats(), anything)),
        centre_pix=draw(st.one_of(st.none(), st.tuples(st.floats(0, 5), st.floats(0, 5)), st.tuples(st.floats(), st.floats()), anything)),
    )


@SETTINGS
@given(kw=maps_args())
def test_maps_from_anything(kw):
    flux = kw["flux"]
    try:
        m = twmock.Maps.from_arrays(**kw)
    except REFUSED as e:
        return refused(e)
    event("accepted")
    f = np.asarray(flux, dtype=np.float64)
    assert m.shape == f.shape
    # A non-finite value masks its spaxel; no used spaxel holds one.
    assert not np.any(m.valid & ~np.isfinite(f))
    assert np.all(np.isfinite(m.flux[m.valid])) and np.all(np.isfinite(m.vel[m.valid]))
    # ... and holds the value given, as numpy's float64 of it.
    np.testing.assert_array_equal(m.flux[m.valid], f[m.valid])


# --- valid variants: the same numbers --------------------------------------------------

float32s = st.floats(-50.0, 50.0, width=32, allow_subnormal=False)


def variants(a, path):
    """Every layout of the same values: each must give the same numbers."""
    out = {"float64": a.astype(np.float64), "float32": a.astype(np.float32), ">f8": a.astype(">f8"),
           ">f4": a.astype(">f4"), "longdouble": a.astype(np.longdouble), "fortran": np.asfortranarray(a),
           "strided": np.repeat(a, 2, axis=0)[::2], "reversed twice": a[::-1][::-1]}
    ro = a.copy()
    ro.flags.writeable = False
    out["read-only"] = ro
    mm = np.memmap(path, dtype=">f8", mode="w+", shape=a.shape)
    mm[:] = a
    mm.flush()
    out["memmap"] = np.memmap(path, dtype=">f8", mode="r", shape=a.shape)
    return out


@SETTINGS
@given(pos=hnp.arrays(np.float32, st.tuples(st.integers(1, 40), st.just(3)), elements=float32s),
       mass=st.floats(0.0, 1e10, width=32))
def test_snapshot_variants_same_numbers(pos, mass, tmp_path_factory):
    tmp = str(tmp_path_factory.mktemp("v"))
    ref = twmock.Snapshot.from_arrays(pos, pos[::-1], mass)
    for name, p in variants(pos, os.path.join(tmp, "pos.bin")).items():
        s = twmock.Snapshot.from_arrays(p, np.ascontiguousarray(pos[::-1]), np.asarray(mass, dtype=">f8"))
        for c in ("x", "y", "z", "vx", "vy", "vz", "mass"):
            np.testing.assert_array_equal(getattr(s, c), getattr(ref, c), err_msg=f"{name}: {c}")


N = 21
YY, XX = np.mgrid[0:N, 0:N] - (N - 1) / 2
DISK = np.exp(-np.hypot(XX, YY) / 4.0)


@SETTINGS
@given(vel=hnp.arrays(np.float32, (N, N), elements=st.floats(-300, 300, width=32)),
       holes=hnp.arrays(bool, (N, N)))
def test_maps_variants_same_numbers(vel, holes, tmp_path_factory):
    tmp = str(tmp_path_factory.mktemp("m"))
    flux = DISK.astype(np.float32)
    vel = np.where(holes & (np.abs(YY) > 3), np.nan, vel)  # NaN holes off the central rows

    def tw(f, v):
        m = twmock.Maps.from_arrays(f, v, spaxel_arcsec=0.5, distance_mpc=40, incl=50)
        try:
            return twmock.measure(m, methods=["tw_average"]).results_csv
        except ArithmeticError as e:  # an undefined measurement is an answer too: the same one
            return f"undefined: {e}"

    expected = tw(flux, vel)
    fv, vv = variants(flux, os.path.join(tmp, "flux.bin")), variants(vel, os.path.join(tmp, "vel.bin"))
    for name in fv:
        assert tw(fv[name], vv[name]) == expected, name


# --- keywords of observe() and measure() -----------------------------------------------


@pytest.fixture(scope="module")
def small():
    return twmock.make_galaxy(n_particles=3000)


def key_values():
    return st.one_of(
        st.none(), st.booleans(), st.integers(), st.integers(-5, 100), st.floats(), st.floats(-10, 100),
        st.complex_numbers(), st.text(max_size=6), st.binary(max_size=3),
        st.lists(st.floats(-10, 100), max_size=3), st.dictionaries(st.text(max_size=4), st.integers(), max_size=2),
        any_array(max_dims=1, max_side=3),
    )


def typed_values(field):
    """Values near what the key takes (its schema type), and anything."""
    t = field["type"]
    near = []
    if t.startswith("one of "):
        near.append(st.sampled_from([c.strip() for c in t[len("one of "):].split("|")]))
    elif t.startswith("boolean"):
        near.append(st.booleans())
    elif t.startswith("integer"):
        near.append(st.integers(-2, 300))
    elif t.startswith("number"):
        near += [st.floats(-10, 100), st.floats(0, 5)]
    return st.one_of(*near, *near, key_values())


def keywords(sections):
    fields = {f["path"]: f for s in sections for f in twmock.config_keys(s)}
    paths = list(fields)
    names = st.one_of(st.sampled_from(paths), st.sampled_from(sections).map(lambda s: s + ".no_such_key"))

    @st.composite
    def build(draw):
        kw = {}
        for path in draw(st.lists(names, min_size=1, max_size=3)):
            value = draw(typed_values(fields[path]) if path in fields else key_values())
            parts = path.split(".")[1:]
            d = kw
            for p in parts[:-1]:
                d = d.setdefault(p, {}) if isinstance(d.get(p, {}), dict) else {}
            d[parts[-1]] = value
        return kw

    return build()


# Keys whose valid values make a call arbitrarily long or large (a grid of
# 10^6 pixels a side, 10^6 bootstrap resamples, slits 1e-3" wide, a PA
# scan in steps of 1e-3 deg: valid, and as slow as asked): their numbers are
# kept to [lo, hi] (else `fallback`); their bounds are the loader's, tested
# in tests/pipelines. Found by this test: the number of slits and of PA
# trials has no bound (docs/RELIABILITY.md).
SIZE_KEYS = {
    "fine_pixel_pc": (10, 100, 40), "spaxel_arcsec": (0.2, 2, 0.4), "fov_arcsec": (5, 60, 30),
    "n_bootstrap": (0, 50, 0), "n_monte_carlo": (0, 20, 0), "n_particle_bootstrap": (0, 4, 0),
    "particle_groups": (0, 4, 0), "n_lengths": (2, 20, 5), "nchan": (4, 64, 16), "size_re": (0.5, 5, 2),
    "half_length_kpc": (1, 20, 10), "n_slit_pairs": (0, 20, 0), "n_bins": (1, 20, 5),
    "step_deg": (0.5, 5, 1), "slit_width_arcsec": (0.3, 3, 1.2), "dpa_min_deg": (-10, 10, -5), "dpa_max_deg": (-10, 10, 5),
}


def bounded(kw):
    for k, v in list(kw.items()):
        if isinstance(v, dict):
            bounded(v)
        elif k in SIZE_KEYS and not isinstance(v, (str, bytes, dict, type(None))):
            lo, hi, fallback = SIZE_KEYS[k]
            ok = isinstance(v, (int, float)) and not isinstance(v, bool) and lo <= v <= hi
            kw[k] = v if ok else fallback
    return kw


@SETTINGS
@given(kw=keywords(["view", "observation"]))
def test_observe_keywords(small, kw):
    try:
        m = twmock.observe(small, **bounded(kw))
    except REFUSED as e:
        return refused(e)
    event("accepted")
    assert np.all(np.isfinite(m.flux[m.valid])) and np.all(np.isfinite(m.vel[m.valid]))


@SETTINGS
@given(kw=keywords(["tw"]))
def test_measure_keywords(small, kw):
    maps = twmock.observe(small, incl=50, phi_bar=30, noise={"enabled": False})
    try:
        r = twmock.measure(maps, **bounded(kw))
    except REFUSED + (ArithmeticError,) as e:
        return refused(e)
    event("accepted")
    for method in r.methods:
        row = r[method]
        # A number is finite, or the row says why it is not one (status, reason).
        if not np.isfinite(row["omega_p"]):
            assert row["status"] != "ok", row
