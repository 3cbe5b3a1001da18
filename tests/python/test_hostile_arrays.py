"""Hostile arrays and numbers given to Snapshot.from_arrays and
Maps.from_arrays (issue 31, part 3): each is refused with a TypeError (not
real numbers) or a ValueError (a shape, a size, a value) whose message names
the argument; never a crash, a hang, a silent NaN or a wrong answer. The
valid variants of an array (read-only, strided, big-endian, memory-mapped,
integer, masked) give exactly the numbers of the plain array: every
conversion involved is exact, so equality is exact. Generated inputs:
tests/python/property_arrays.py."""

import threading
import time

import numpy as np
import pytest

import twmock

VIEW = dict(phi_bar=40, incl=50, psf={"fwhm_arcsec": 1.0}, noise={"enabled": False})
METHODS = ["tw_average", "tw_fit"]


@pytest.fixture(scope="module")
def particles(galaxy):
    pos = np.stack([galaxy.x, galaxy.y, galaxy.z], axis=1).astype(np.float64)
    vel = np.stack([galaxy.vx, galaxy.vy, galaxy.vz], axis=1).astype(np.float64)
    return pos, vel, np.asarray(galaxy.mass, dtype=np.float64)


@pytest.fixture(scope="module")
def reference(galaxy):
    return twmock.observe(galaxy, **VIEW)


def observed(pos, vel, mass, **kw):
    return twmock.observe(twmock.Snapshot.from_arrays(pos, vel, mass, **kw), **VIEW)


def same(a, b):
    np.testing.assert_array_equal(a.flux, b.flux)
    np.testing.assert_array_equal(a.vel, b.vel)


# --- Snapshot.from_arrays: refused ---------------------------------------------

P3 = np.zeros((3, 3))


@pytest.mark.parametrize(
    "bad, what",
    [
        (np.array([[1, 2, 3]] * 3, dtype=object), "dtype object"),
        (P3.astype(complex), "dtype complex128"),
        (P3.astype(bool), "dtype bool"),
        (P3.astype(str), "dtype <U"),
        (P3.astype("S4"), r"dtype \|S4"),
        (P3.astype("datetime64[s]"), "dtype datetime64"),
        (np.zeros((3, 3), dtype=[("a", "f8")]), "structured"),
    ],
)
def test_snapshot_refuses_non_real_dtypes(bad, what):
    for arg in ("pos", "vel"):
        args = {"pos": P3, "vel": P3, "mass": 1.0, arg: bad}
        with pytest.raises(TypeError, match=rf"Snapshot.from_arrays: {arg}: .*{what}"):
            twmock.Snapshot.from_arrays(**args)


@pytest.mark.parametrize("mass", [1 + 2j, "1.0", None, True, np.ones(3, dtype=complex), np.ones(3, dtype=bool)])
def test_snapshot_refuses_bad_mass(mass):
    with pytest.raises(TypeError, match=r"Snapshot.from_arrays: mass: "):
        twmock.Snapshot.from_arrays(P3, P3, mass)


@pytest.mark.parametrize(
    "type_, error, what",
    [
        (np.array([4.0, 4.0, 4.0]), TypeError, r"type: dtype float64 .*expected integers"),
        (4.5, TypeError, r"type: dtype float64"),
        (np.array([True, False, True]), TypeError, r"type: dtype bool"),
        ("4", TypeError, r"type: dtype <U1"),
        (9, ValueError, r"type = 9: expected a Gadget type 0 to 5"),
        (np.array([4, -1, 4]), ValueError, r"type = -1 \(particle 1\)"),
        (np.array([4, 4, 2**63 + 1], dtype=np.uint64), ValueError, r"type = 9223372036854775809 \(particle 2\)"),
        (np.array([4, 4]), ValueError, r"type has shape \(2,\): expected \(3,\)"),
        (np.full((3, 1), 4), ValueError, r"type has shape \(3, 1\)"),
    ],
)
def test_snapshot_refuses_bad_types(type_, error, what):
    with pytest.raises(error, match=rf"Snapshot.from_arrays: {what}"):
        twmock.Snapshot.from_arrays(P3, P3, 1.0, type=type_)


@pytest.mark.parametrize(
    "pos, vel, mass, what",
    [
        (np.zeros((3, 2)), P3, 1.0, r"pos has shape \(3, 2\): expected \(N, 3\)"),
        (np.zeros(9), P3, 1.0, r"pos has shape \(9,\)"),
        (np.zeros((3, 3, 1)), P3, 1.0, r"pos has shape \(3, 3, 1\)"),
        (P3, np.zeros((2, 3)), 1.0, r"vel has 2 rows but pos has 3"),
        (P3, P3, np.ones(2), r"mass has shape \(2,\): expected \(3,\)"),
        (P3, P3, np.ones((3, 1)), r"mass has shape \(3, 1\)"),
        (np.zeros((0, 3)), np.zeros((0, 3)), 1.0, r"no particles"),
        ([[0, 0, 0], [1, 2]], P3, 1.0, r"pos: not an array of numbers"),
        (np.ma.masked_array(P3, mask=np.eye(3)), P3, 1.0, r"pos: a masked array with masked values"),
    ],
)
def test_snapshot_refuses_bad_shapes(pos, vel, mass, what):
    with pytest.raises(ValueError, match=rf"Snapshot.from_arrays: {what}"):
        twmock.Snapshot.from_arrays(pos, vel, mass)


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
@pytest.mark.parametrize("where", ["pos", "vel", "mass"])
def test_snapshot_refuses_non_finite(value, where):
    arrays = {"pos": P3.copy(), "vel": P3.copy(), "mass": np.ones(3)}
    if where == "mass":
        arrays["mass"][2] = value
        what = r"mass: non-finite value"
    else:
        arrays[where][2, 1] = value
        what = rf"{where}\[:, 1\]: non-finite value"
    with pytest.raises(ValueError, match=rf"Snapshot.from_arrays: {what} .*\(particle 2\)"):
        twmock.Snapshot.from_arrays(**arrays)


def test_snapshot_refuses_values_beyond_float32():
    # float64 1e300 would be stored as inf: refused with the value given, not "inf".
    pos = P3.copy()
    pos[1, 0] = 1e300
    with pytest.raises(ValueError, match=r"pos\[:, 0\]: value 1e\+300 \(particle 1\) is beyond float32's range"):
        twmock.Snapshot.from_arrays(pos, P3, 1.0)


def test_snapshot_refuses_huge_claimed_sizes():
    # A broadcast view claims 10^12 particles in 24 bytes: refused before any allocation.
    huge = np.broadcast_to(np.zeros(3), (10**12, 3))
    with pytest.raises(ValueError, match=r"Snapshot.from_arrays: pos: 1000000000000 particles take 2.9e\+04 GB, more than"):
        twmock.Snapshot.from_arrays(huge, huge, 1.0)


# --- Snapshot.from_arrays: valid variants, the same numbers ---------------------


def memmap_of(a, path):
    m = np.memmap(path, dtype=a.dtype, mode="w+", shape=a.shape)
    m[:] = a
    m.flush()
    return np.memmap(path, dtype=a.dtype, mode="r", shape=a.shape)  # read-only, file-backed


def test_snapshot_variants_give_the_same_maps(particles, reference, tmp_path):
    pos, vel, mass = particles
    same(observed(pos, vel, mass), reference)
    ro = [a.copy() for a in (pos, vel, mass)]
    for a in ro:
        a.flags.writeable = False
    same(observed(*ro), reference)
    for dtype in (">f8", ">f4", "<f4", ">f16" if np.dtype(np.longdouble).itemsize == 16 else ">f8"):
        same(observed(*(a.astype(dtype) for a in (pos, vel, mass))), reference)
    same(observed(memmap_of(pos, tmp_path / "p"), memmap_of(vel, tmp_path / "v"), memmap_of(mass, tmp_path / "m")), reference)
    # Strided both ways: every other row of a doubled array, and columns of a wider one.
    doubled = np.repeat(pos, 2, axis=0)[::2]
    wide = np.zeros((len(vel), 6), dtype=">f8")
    wide[:, 1::2] = vel
    same(observed(doubled, wide[:, 1::2], mass[::-1][::-1]), reference)
    # A masked array with nothing masked is its data.
    same(observed(np.ma.masked_array(pos), vel, mass), reference)
    # Types: any integer dtype and byte order, or one int.
    t = np.full(len(mass), 4, dtype=">i8")
    same(observed(pos, vel, mass, type=t), reference)
    same(observed(pos, vel, mass, type=np.uint8(4)), reference)


def test_integer_positions_are_their_values():
    pos = np.array([[1, 2, 3], [-4, 5, -6]], dtype=">i2")
    s = twmock.Snapshot.from_arrays(pos, pos.astype(np.int64), np.array([1, 2], dtype=np.int8))
    np.testing.assert_array_equal(s.x, [1, -4])
    np.testing.assert_array_equal(s.vz, [3, -6])
    np.testing.assert_array_equal(s.mass, [1, 2])


# --- Maps.from_arrays ------------------------------------------------------------

N = 31
FLUX = np.exp(-np.hypot(*np.mgrid[0:N, 0:N] - (N - 1) / 2) / 5.0)
VEL = np.tile(np.linspace(-80.0, 80.0, N), (N, 1)) * FLUX ** 0.1


def maps(flux=FLUX, vel=VEL, **kw):
    args = dict(spaxel_arcsec=0.5, distance_mpc=50, incl=45)
    args.update(kw)
    return twmock.Maps.from_arrays(flux, vel, **args)


def tw(m):
    return twmock.measure(m, methods=METHODS).results_csv


@pytest.mark.parametrize(
    "bad, what",
    [
        (FLUX.astype(object), "dtype object"),
        (FLUX.astype(complex), "dtype complex128"),
        (FLUX > 0.5, "dtype bool"),
        (FLUX.astype(str), "dtype <U"),
        (None, "dtype object"),
    ],
)
@pytest.mark.parametrize("arg", ["flux", "vel", "sigma", "flux_err", "vel_err"])
def test_maps_refuse_non_real_dtypes(bad, what, arg):
    if bad is None and arg not in ("flux", "vel"):
        return  # None is "not given" for the optional planes
    kw = {arg: bad}
    with pytest.raises(TypeError, match=rf"Maps.from_arrays: {arg}: .*{what}"):
        maps(**kw)


@pytest.mark.parametrize(
    "kw, what",
    [
        (dict(mask=FLUX.astype(complex)), r"mask: dtype complex128"),
        (dict(mask=FLUX.astype(str)), r"mask: dtype <U"),
        (dict(binid=np.zeros((N, N), dtype="U2")), r"binid: dtype <U2"),
        (dict(spaxel_arcsec="0.5"), r"spaxel_arcsec = '0.5': expected a real number"),
        (dict(distance_mpc=50 + 0j), r"distance_mpc = \(50\+0j\): expected a real number"),
        (dict(incl=True), r"incl = True: expected a real number"),
        (dict(pa_disk=[90.0, 0.0]), r"pa_disk = \[90.0, 0.0\]: expected a real number"),
        (dict(centre_pix=("a", 1)), r"centre_pix\[0\] = 'a': expected a real number"),
        (dict(centre_pix=5.0), r"centre_pix = 5.0: expected two numbers"),
    ],
)
def test_maps_refuse_bad_types(kw, what):
    with pytest.raises(TypeError, match=rf"Maps.from_arrays: {what}"):
        maps(**kw)


@pytest.mark.parametrize(
    "kw, what",
    [
        (dict(vel=VEL[:-1]), rf"vel has shape \({N - 1}, {N}\) but flux has \({N}, {N}\)"),
        (dict(flux_err=FLUX.T[:, :3]), rf"flux_err has shape \({N}, 3\) but flux"),
        (dict(mask=np.zeros(N * N)), rf"mask has shape \({N * N},\): expected a 2-D array"),
        (dict(flux=FLUX.ravel()), rf"flux has shape \({N * N},\): expected a 2-D array"),
        (dict(flux=np.zeros((0, 5)), vel=np.zeros((0, 5))), r"flux has shape \(0, 5\): the map is empty"),
        (dict(flux=FLUX[None]), rf"flux has shape \(1, {N}, {N}\)"),
        (dict(vel=[[1.0, 2.0], [3.0]]), r"vel: not an array of numbers"),
        (dict(binid=np.full((N, N), 0.5)), r"binid: value at index 0 is not an integer"),
        (dict(binid=np.full((N, N), np.nan)), r"binid: value at index 0 is not an integer"),
        (dict(spaxel_arcsec=np.nan), r"spaxel size nan arcsec: must be > 0"),
        (dict(spaxel_arcsec=-0.5), r"spaxel size -0.5\d* arcsec: must be > 0"),
        (dict(distance_mpc=np.inf), r"distance inf Mpc: must be > 0"),
        (dict(incl=np.nan), r"incl = nan: must be in \[0, 90\]"),
        (dict(incl=120), r"incl = 120\.0*: must be in \[0, 90\]"),
        (dict(pa_disk=np.inf), r"pa_disk: expected a finite angle"),
        (dict(centre_pix=(np.nan, 3.0)), r"centre_pix: expected two finite numbers"),
        (dict(centre_pix=(1.0, 2.0, 3.0)), r"centre_pix = \(1.0, 2.0, 3.0\): expected two numbers \(x, y\), got 3"),
        (dict(distance_mpc=10**400), r"distance_mpc = 1000.*: beyond the range of a float64"),
        (dict(mask=np.ma.masked_array(FLUX, mask=FLUX > 0.5)), r"mask: a masked array with masked values"),
    ],
)
def test_maps_refuse_bad_values(kw, what):
    with pytest.raises(ValueError, match=rf"Maps.from_arrays: {what}"):
        maps(**kw)


def test_maps_refuse_huge_claimed_sizes():
    huge = np.broadcast_to(0.0, (10**6, 10**6))
    with pytest.raises(ValueError, match=r"Maps.from_arrays: flux: maps of shape \(1000000, 1000000\) take 1.28e\+05 GB"):
        maps(flux=huge, vel=huge)
    wide = np.broadcast_to(0.0, (1, 2**21))
    with pytest.raises(ValueError, match=r"Maps.from_arrays: flux has shape \(1, 2097152\): at most 1048576 spaxels a side"):
        maps(flux=wide, vel=wide)


@pytest.fixture(scope="module")
def observed_planes(reference):
    """A mock view's planes: a defined Omega_p, so that equal numbers mean something."""
    return reference.flux.copy(), reference.vel.copy()


def test_maps_variants_give_the_same_numbers(observed_planes, reference, tmp_path):
    FLUX, VEL = observed_planes
    N = FLUX.shape[0]

    def maps(flux=FLUX, vel=VEL, **kw):
        return twmock.Maps.from_arrays(flux, vel, spaxel_arcsec=reference.spaxel_arcsec,
                                       distance_mpc=reference.distance_mpc, incl=50, **kw)

    expected = tw(maps())
    assert "\ntw_average,," not in expected and "\ntw_fit,," not in expected, expected  # defined numbers
    assert tw(maps(FLUX.astype(">f8"), VEL.astype(">f8"))) == expected
    ro_f, ro_v = FLUX.copy(), VEL.copy()
    ro_f.flags.writeable = ro_v.flags.writeable = False
    assert tw(maps(ro_f, ro_v)) == expected
    assert tw(maps(memmap_of(FLUX, tmp_path / "f"), memmap_of(VEL.astype(">f8"), tmp_path / "v"))) == expected
    assert tw(maps(np.asfortranarray(FLUX), np.repeat(VEL, 2, axis=1)[:, ::2])) == expected
    # A bool mask, an integer one and a big-endian float one mask the same spaxels.
    hole = np.zeros(FLUX.shape, dtype=bool)
    hole[N // 2 + 2, N // 2 + 5 : N // 2 + 9] = True  # on a slit
    masked = tw(maps(mask=hole))
    assert masked != expected
    assert tw(maps(mask=hole.astype(np.int16))) == masked
    assert tw(maps(mask=hole.astype(">f4"))) == masked
    # A masked array's masked values mask their spaxels, as NaN does.
    assert tw(maps(vel=np.ma.masked_array(VEL, mask=hole))) == masked
    assert tw(maps(vel=np.where(hole, np.nan, VEL))) == masked


# --- other Python threads ----------------------------------------------------------


def test_arrays_resized_by_another_thread_are_read_whole():
    # Another thread resizes the very buffer from_arrays reads (refcheck off:
    # numpy reallocates it, freeing the old memory). The copy is made with
    # the GIL held, and a resize needs the GIL, so each snapshot is the array
    # before or after a resize, never freed memory (ASan would report it:
    # test_python_property runs this file in the ASan build) or a mix.
    buf = np.zeros((1000, 3))
    buf[:] = np.arange(3.0)
    stop = threading.Event()
    resizes = []

    def resizer():
        while not stop.is_set():
            for n in (2000, 1000):
                buf.resize((n, 3), refcheck=False)
                buf[:] = np.arange(3.0)
                resizes.append(n)

    t = threading.Thread(target=resizer)
    t.start()
    try:
        lengths = set()
        calls = 0
        end = time.perf_counter() + 60  # until the other thread has resized 20 times (slow under ASan)
        while (len(resizes) < 20 or calls < 100) and time.perf_counter() < end:
            calls += 1
            s = twmock.Snapshot.from_arrays(buf, buf, 1.0)
            lengths.add(len(s))
            # Each row as given, or the zeros a resize adds before the thread fills them.
            assert np.all(((s.y == 1) & (s.vz == 2)) | ((s.y == 0) & (s.vz == 0)))
    finally:
        stop.set()
        t.join()
    assert lengths <= {1000, 2000} and len(resizes) >= 20 and calls >= 100, (lengths, len(resizes), calls)


def test_maps_changed_by_another_thread_are_measured_as_they_were(observed_planes, reference):
    # measure() copies the maps with the GIL held, then measures without it:
    # a thread setting the inclination and one velocity on the slits
    # (operations that hold the GIL) meanwhile changes none of the numbers of
    # a call: each is the measurement of one of the four states. (It passed
    # with the copy removed too: it guards against torn results, it does not
    # reliably provoke the race the copy closes. A large
    # numpy write releases the GIL, as numpy does for any copy over 500
    # values, and races a reader as it races numpy's own functions.)
    FLUX, VEL = observed_planes
    m = twmock.Maps.from_arrays(FLUX, VEL, spaxel_arcsec=reference.spaxel_arcsec,
                                distance_mpc=reference.distance_mpc, incl=50)
    iy, ix = FLUX.shape[0] // 2 + 2, FLUX.shape[1] // 2 + 6  # on a slit off the major axis
    states = {}
    for incl in (45, 60):
        for v in (VEL[iy, ix], -300.0):
            m.incl, m.vel[iy, ix] = incl, v
            states[(incl, v)] = tw(m)
    assert len(set(states.values())) == 4
    stop = threading.Event()

    def writer():
        while not stop.is_set():
            for (incl, v) in states:
                m.incl = incl
                m.vel[iy, ix] = v

    t = threading.Thread(target=writer)
    t.start()
    try:
        seen = [tw(m) for _ in range(30)]
    finally:
        stop.set()
        t.join()
    assert set(seen) <= set(states.values()), "a measurement of maps changed under it"
