"""Arrays made in Python: any float dtype, non-contiguous views and NaN
holes give the numbers the same values give from the library's own arrays.
Equalities are exact: each conversion here is exact (float32 -> float64,
a strided read), so any difference is a bug, not rounding."""

import numpy as np
import pytest

import twmock

METHODS = ["tw_average", "tw_fit"]
# Maps from arrays carry no particles: compare with observed maps measured
# without the particle resamplings (tw.uncertainty.particle_groups = 0).
NO_PARTICLES = {"particle_groups": 0, "thin_disk_check": False}  # no re-observation of the particles


def particle_arrays(g, dtype=np.float64):
    pos = np.stack([g.x, g.y, g.z], axis=1).astype(dtype)
    vel = np.stack([g.vx, g.vy, g.vz], axis=1).astype(dtype)
    return pos, vel, np.asarray(g.mass, dtype=dtype)


def same_maps(a, b):
    assert a.shape == b.shape
    np.testing.assert_array_equal(a.flux, b.flux)
    np.testing.assert_array_equal(a.vel, b.vel)


@pytest.fixture(scope="module")
def view(galaxy):
    return twmock.observe(galaxy, phi_bar=40, incl=50, psf={"fwhm_arcsec": 1.0}, noise={"enabled": False})


def test_particle_columns_are_views(galaxy):
    x = galaxy.x
    assert x.dtype == np.float32 and len(x) == len(galaxy)
    assert not x.flags.owndata  # a view of the C++ set, no copy


@pytest.mark.parametrize("dtype", [np.float32, np.float64, np.longdouble])
def test_snapshot_from_arrays_any_float_dtype(galaxy, view, dtype):
    # The galaxy's own float32 values, in any wider dtype, are the same particles.
    pos, vel, mass = particle_arrays(galaxy, dtype)
    s = twmock.Snapshot.from_arrays(pos, vel, mass)
    s.omega_true = galaxy.omega_true
    same_maps(twmock.observe(s, phi_bar=40, incl=50, psf={"fwhm_arcsec": 1.0}, noise={"enabled": False}), view)


def test_snapshot_from_arrays_non_contiguous(galaxy, view):
    pos, vel, mass = particle_arrays(galaxy)
    wide = np.zeros((len(galaxy), 7))
    wide[:, [0, 2, 4]] = pos  # columns 0, 2, 4 of a wider table: strided
    pos_view = wide[:, 0:6:2]
    vel_f = np.asfortranarray(vel)  # column-major
    assert not pos_view.flags.c_contiguous and not vel_f.flags.c_contiguous
    s = twmock.Snapshot.from_arrays(pos_view, vel_f, mass[::1])
    same_maps(twmock.observe(s, phi_bar=40, incl=50, psf={"fwhm_arcsec": 1.0}, noise={"enabled": False}), view)


def test_snapshot_from_arrays_rejects_bad_input():
    pos = np.zeros((3, 3))
    with pytest.raises(ValueError, match=r"pos has shape \(3, 2\): expected \(N, 3\)"):
        twmock.Snapshot.from_arrays(pos[:, :2], pos, 1.0)
    bad = pos.copy()
    bad[1, 2] = np.nan
    with pytest.raises(ValueError, match=r"pos\[:, 2\]: non-finite value nan \(particle 1\)"):
        twmock.Snapshot.from_arrays(bad, pos, 1.0)
    with pytest.raises(ValueError, match=r"negative mass"):
        twmock.Snapshot.from_arrays(pos, pos, np.array([1.0, -1.0, 1.0]))


def from_view(m, **arrays):
    flux = arrays.pop("flux", m.flux)
    vel = arrays.pop("vel", m.vel)
    return twmock.Maps.from_arrays(
        flux, vel, spaxel_arcsec=m.spaxel_arcsec, distance_mpc=m.distance_mpc, incl=50, **arrays
    )


def test_maps_from_arrays_equal_the_observed_maps(view):
    direct = twmock.measure(view, methods=METHODS, uncertainty=NO_PARTICLES)
    # The same arrays (centre: the middle of the odd grid, as a mock's).
    assert from_view(view).centre_pix == view.centre_pix
    # Observed maps give a campaign task's rows; maps from arrays `twmock measure`'s, which add tw_fit_odr.
    text = twmock.measure(from_view(view), methods=METHODS).results_csv
    assert "".join(x for x in text.splitlines(True) if not x.startswith("tw_fit_odr,")) == direct.results_csv
    # float32 values: the same as their exact float64 widening.
    f32, v32 = view.flux.astype(np.float32), view.vel.astype(np.float32)
    a = twmock.measure(from_view(view, flux=f32, vel=v32), methods=METHODS)
    b = twmock.measure(from_view(view, flux=f32.astype(np.float64), vel=v32.astype(np.float64)), methods=METHODS)
    assert a.results_csv == b.results_csv
    # Non-contiguous views: a column-strided slice and a transposed (F-order) copy.
    ny, nx = view.shape
    wide = np.zeros((ny, 2 * nx))
    wide[:, ::2] = view.flux
    c = twmock.measure(from_view(view, flux=wide[:, ::2], vel=np.asfortranarray(view.vel)), methods=METHODS)
    assert c.results_csv == text  # the contiguous arrays' table


def test_maps_with_nans_are_masked(view):
    flux = view.flux.copy()
    vel = view.vel.copy()
    ny, nx = view.shape
    # A hole on the major axis (slits cross it) and NaN beyond a radius, as survey maps have.
    yy, xx = np.mgrid[0:ny, 0:nx]
    outside = (xx - (nx - 1) / 2) ** 2 + (yy - (ny - 1) / 2) ** 2 > (0.45 * nx) ** 2
    hole = (abs(yy - (ny - 1) / 2) < 2) & (abs(xx - (nx - 1) / 2 - 10) < 2)
    flux[outside] = np.nan
    vel[hole] = np.nan
    with_nan = from_view(view, flux=flux, vel=vel)
    np.testing.assert_array_equal(with_nan.valid, ~(outside | hole))
    m = twmock.measure(with_nan, methods=METHODS)
    # The same as masking those spaxels explicitly (the NaNs never reach a sum).
    masked = from_view(view, flux=np.where(outside, 0.0, view.flux), mask=outside | hole)
    assert m.results_csv == twmock.measure(masked, methods=METHODS).results_csv
    for method in METHODS:
        assert np.isfinite(m[method]["omega_p"]), m[method]
    # The slits crossing the hole or the NaN edge stop there, and say so.
    assert set(m.slits["length_limit"]) - {"requested"}


def test_maps_views_share_memory(view):
    assert not view.flux.flags.owndata and view.flux.shape == view.shape


def test_to_disk_frame_is_read_snapshots_frame(galaxy, tmp_path):
    # read_snapshot centres and aligns as the campaign does; from_arrays + to_disk_frame() is the same step.
    path = tmp_path / "g.hdf5"
    galaxy.write_hdf5(path)
    # read_snapshot then keeps the campaign's particle order (Morton, mock/particle_order.hpp): compare as sets.
    read = twmock.read_snapshot(path)
    s = twmock.Snapshot.from_arrays(*particle_arrays(galaxy))
    report = s.to_disk_frame()
    assert set(report) >= {"centre_kpc", "velocity_kms", "flipped", "rotation_deg"}
    cols = ("x", "y", "z", "vx", "vy", "vz", "mass")
    order = lambda snap: np.lexsort([getattr(snap, c) for c in cols])  # noqa: E731
    a, b = order(s), order(read)
    for c in cols:
        np.testing.assert_array_equal(getattr(s, c)[a], getattr(read, c)[b])


def test_slit_footprint_checked_against_the_maps_grid():
    # 0.5" spaxels, centre on a spaxel centre: 1.5" slits (3 rows) tile, 0.75" do not (exact
    # chosen; aligned asked for is refused with twcore's message).
    n = 51
    flux = np.ones((n, n))
    vel = np.tile(np.linspace(-50.0, 50.0, n), (n, 1))
    m = twmock.Maps.from_arrays(flux, vel, spaxel_arcsec=0.5, distance_mpc=50, incl=45)
    assert twmock.measure(m, slit_width_arcsec=1.5, footprint="aligned").footprint == "aligned"
    assert twmock.measure(m, slit_width_arcsec=0.75).footprint == "exact"
    with pytest.raises(ValueError, match=r"tw.footprint = aligned: slit width 0.75 arcsec \(1.5 spaxels\)"):
        twmock.measure(m, slit_width_arcsec=0.75, footprint="aligned")


def test_frame_change_never_moves_observed_particles(galaxy):
    pos, vel, mass = particle_arrays(galaxy)
    s = twmock.Snapshot.from_arrays(pos + 1.0, vel, mass)  # off centre by 1 kpc
    x_before = s.x
    assert not x_before.flags.writeable  # read-only views: particles change only through the methods
    twmock.observe(s, incl=45)
    s.to_disk_frame()
    # The earlier view (and the maps' particles) keep the observed set; the snapshot moved.
    np.testing.assert_array_equal(x_before, (pos[:, 0] + 1.0).astype(np.float32))
    assert abs(float(np.median(s.x))) < 0.1 < abs(float(np.median(x_before)))


def test_to_pandas(view):
    import pandas  # Debian's python3-pandas (scripts/install-deps.sh)

    m = twmock.measure(view, methods=METHODS)
    results, slits = m.to_pandas()
    assert isinstance(results, pandas.DataFrame) and isinstance(slits, pandas.DataFrame)
    # The same columns, in the same order, and the same cells as the structured arrays.
    for frame, table in ((results, m.results), (slits, m.slits)):
        assert list(frame.columns) == list(table.dtype.names)
        assert len(frame) == len(table) > 0
        for name in table.dtype.names:
            if table.dtype[name].kind == "f":
                np.testing.assert_array_equal(frame[name].to_numpy(), table[name])  # NaN == NaN here
            else:
                assert [str(v) for v in frame[name]] == [str(v) for v in table[name]]
    assert list(results["method"])[:2] == METHODS  # tw_fit also gives its tw_fit_odr row (docs/TW_METHOD.md)


def test_measurement_tables_are_the_typed_cells_of_its_csv(view):
    # The binding hands typed columns (no CSV parsed back): the same numbers
    # as the CSV text it carries, exactly, with dtypes from the cells' types.
    m = twmock.measure(view, methods=METHODS)
    for typed, text in ((m.results, m.results_csv), (m.slits, m.slits_csv)):
        parsed = twmock.table_from_csv(text)
        assert typed.dtype.names == parsed.dtype.names
        for name in typed.dtype.names:
            a, b = typed[name], parsed[name]
            if a.dtype.kind == "f":
                assert np.array_equal(a, b.astype(np.float64), equal_nan=True), name
            else:
                assert list(a) == list(b), name
    assert m.slits["inner"].dtype == np.int64 and m.slits["offset_arcsec"].dtype == np.float64
    assert m.results["method"].dtype.kind == "U"


def test_radial_tw_rows(view):
    # methods with "twr": Omega_p(R) per bin, radial_tw.csv's columns (docs/OUTPUTS.md).
    m = twmock.measure(view, methods=["tw_fit", "twr"], twr={"bins_kpc": [0, 2, 4, 6]}, uncertainty=NO_PARTICLES)
    rt = m.radial_tw
    assert rt is not None
    for col in ("method", "r_in_kpc", "r_out_kpc", "omega_p", "omega_err", "omega_err_method", "status", "reason"):
        assert col in rt.dtype.names
    assert all(x == "twr" for x in rt["method"])
    assert list(rt["r_in_kpc"][:3]) == [0, 2, 4] and list(rt["r_out_kpc"][:3]) == [2, 4, 6]
    # never NaN: a bin with no number is undefined and says why
    for row in rt:
        if row["status"] == "undefined":
            assert row["reason"]
        else:
            assert np.isfinite(row["omega_p"])
    assert twmock.measure(view, methods=["tw_fit"], uncertainty=NO_PARTICLES).radial_tw is None
