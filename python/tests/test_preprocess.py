"""Volume pre-processing (issue 33): isosurf.presmooth is
scipy.ndimage.gaussian_filter (reflect edges, truncate 4) to float32
rounding, the same bytes for any thread count; isosurf.fill_holes fills a
cavity and only that."""

import numpy as np
import pytest

import isosurf


def noisy(shape=(37, 41, 43), seed=5):
    rng = np.random.default_rng(seed)
    return (rng.random(shape) * 200).astype(np.uint8)


@pytest.mark.parametrize("sigma", [0.6, 1.0, 2.5])
def test_presmooth_matches_scipy(sigma):
    ndimage = pytest.importorskip("scipy.ndimage")
    a = noisy()
    ours = isosurf.presmooth(a, sigma)
    ref = ndimage.gaussian_filter(a.astype(np.float64), sigma, mode="reflect", truncate=4.0)
    assert ours.dtype == np.float32 and ours.shape == a.shape
    assert np.max(np.abs(ours - ref)) < 1e-4 * 200


def test_presmooth_same_bytes_for_any_thread_count():
    a = noisy((64, 20, 30)).astype(np.float32)
    one = isosurf.presmooth(a, 1.5, threads=1)
    for t in (2, 3, 7):
        assert np.array_equal(one, isosurf.presmooth(a, 1.5, threads=t))


def test_presmooth_strided_view_and_bad_sigma():
    a = noisy((30, 30, 30))
    view = a[::2, 1:, ::-1]
    assert np.array_equal(isosurf.presmooth(view, 1.0), isosurf.presmooth(view.copy(), 1.0))
    with pytest.raises(ValueError, match="sigma"):
        isosurf.presmooth(a, 0)


def ball_with_cavity(n=40):
    z, y, x = np.mgrid[:n, :n, :n] - (n - 1) / 2
    r = np.sqrt(x * x + y * y + z * z)
    return np.where((r < 15) & (r > 6), 100, 0).astype(np.int16)


def test_fill_holes_fills_the_cavity_only():
    v = ball_with_cavity()
    before = isosurf.extract(v, 50).check()
    assert before["components"] == 2
    filled, count = isosurf.fill_holes(v, 50)
    assert filled.dtype == v.dtype and count == int(np.sum(np.sqrt(
        np.sum((np.stack(np.mgrid[:40, :40, :40]) - 19.5) ** 2, axis=0)) <= 6))
    after = isosurf.extract(filled, 50).check()
    assert after["components"] == 1 and after["closed"]
    # Nothing to fill when the outside reaches the border everywhere.
    again, n = isosurf.fill_holes(filled, 50)
    assert n == 0 and np.array_equal(again, filled)
