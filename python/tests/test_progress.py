"""Progress callbacks on the long Python calls (issue 33): Mesh.smooth calls
`progress(fraction)` with rising fractions up to 1 while the library works
with the GIL released; a true result cancels, an exception in the callable
is raised; the result does not depend on the callback."""

import numpy as np
import pytest

import isosurf
from helpers import releases_the_gil, sphere


@pytest.fixture(scope="module")
def mesh():
    return isosurf.extract(sphere(40), 0.0, spacing=(2 / 39,) * 3, origin=(-1, -1, -1))


def test_smooth_reports_rising_fractions_and_the_same_mesh(mesh):
    seen = []
    a = mesh.smooth("taubin", 20, progress=lambda f: seen.append(f))
    b = mesh.smooth("taubin", 20)
    assert np.array_equal(a.vertices, b.vertices) and np.array_equal(a.faces, b.faces)
    assert len(seen) >= 20 and seen == sorted(seen)
    assert seen[0] == 0.0 and seen[-1] == 1.0


def test_smooth_progress_true_cancels(mesh):
    calls = []

    def stop(f):
        calls.append(f)
        return f >= 0.5

    with pytest.raises(Exception, match="cancelled"):
        mesh.smooth("laplacian", 10, progress=stop)
    assert calls[-1] >= 0.5 and len(calls) < 12


def test_smooth_progress_exception_is_raised(mesh):
    def boom(f):
        raise KeyError("from the callback")

    with pytest.raises(KeyError, match="from the callback"):
        mesh.smooth(progress=boom)


def test_smooth_progress_must_be_callable(mesh):
    with pytest.raises(TypeError, match="progress must be a callable"):
        mesh.smooth(progress=3)


def test_smooth_with_progress_releases_the_gil(mesh):
    big = isosurf.extract(sphere(96), 0.0)
    assert releases_the_gil(lambda: big.smooth("taubin", 30, progress=lambda f: None))
