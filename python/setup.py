"""Builds the isosurf package from this checkout: the _isosurf extension is
compiled together with the C library's sources (../src), so no prior CMake
build is needed. Offline, against Debian's packages:

    python3 -m pip install ./python --no-build-isolation

(Debian marks its python3 as externally managed: install into a venv made
with --system-site-packages, with --user --break-system-packages, or with
--target DIR.)
"""
import glob
import os
import re

from concurrent.futures import ThreadPoolExecutor

import numpy
from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

library_sources = sorted(
    s for s in glob.glob(os.path.join(ROOT, "src", "*", "*.c"))
    + glob.glob(os.path.join(ROOT, "src", "io", "*", "*.c"))
    # The browser viewer (src/view) needs its page compiled in by a CMake
    # step (embed.cmake); the Python module does not offer it. src/mpi is
    # libisosurf_mpi (isosurf-mpi), which needs MPI.
    if os.path.basename(os.path.dirname(s)) not in ("view", "mpi"))


def header_version():
    """MAJOR.MINOR.PATCH from include/isosurf.h, the version's one source."""
    with open(os.path.join(ROOT, "include", "isosurf.h")) as f:
        text = f.read()
    parts = [re.search(r"^#define ISOSURF_VERSION_%s +([0-9]+)" % p, text, re.M)
             for p in ("MAJOR", "MINOR", "PATCH")]
    if not all(parts):
        raise SystemExit("setup.py: include/isosurf.h has no ISOSURF_VERSION_* macros")
    return ".".join(m.group(1) for m in parts)


if not library_sources:
    raise SystemExit("setup.py: the C library sources (../src) are missing; build from a "
                     "checkout of the isosurf repository")

extension = Extension(
    "isosurf._isosurf",
    # The extension's wrappers, split by subject (see _isosurf.c's header).
    sources=[os.path.join("isosurf", "_isosurf.c"), os.path.join("isosurf", "_cell_values.c"),
             os.path.join("isosurf", "_unstructured.c"), os.path.join("isosurf", "_common.c"),
             os.path.join("isosurf", "_mesh.c"), os.path.join("isosurf", "_preprocess.c")] +
    library_sources,
    include_dirs=[os.path.join(ROOT, "include"), os.path.join(ROOT, "src", "core")]
    + [os.path.join(ROOT, "src", "io", d) for d in ("common", "volume", "mesh")]
    + [numpy.get_include()],
    define_macros=[("_POSIX_C_SOURCE", "200809L")],
    extra_compile_args=["-std=c11", "-O3", "-fopenmp", "-Wno-unused-parameter"],
    extra_link_args=["-fopenmp"],
    libraries=["z", "png", "m"],
)

class ParallelBuildExt(build_ext):
    """Compiles the extension's sources (the whole C library) on every core
    this process may use; setuptools compiles one extension's files one
    after another (its -j runs whole extensions in parallel, and there is
    one)."""

    def build_extension(self, ext):
        one_by_one = self.compiler.compile
        jobs = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else 1

        def compile_all(sources, **kwargs):
            with ThreadPoolExecutor(max(1, jobs)) as pool:
                return [obj for objs in pool.map(lambda s: one_by_one([s], **kwargs), sources)
                        for obj in objs]

        self.compiler.compile = compile_all
        try:
            super().build_extension(ext)
        finally:
            self.compiler.compile = one_by_one


setup(
    name="isosurf",
    cmdclass={"build_ext": ParallelBuildExt},
    version=header_version(),
    description="Isosurface extraction (marching cubes, MC33, surface nets, marching "
                "tetrahedra) from numpy volumes; a drop-in for skimage.measure.marching_cubes",
    packages=["isosurf"],
    ext_modules=[extension],
    install_requires=["numpy"],
    python_requires=">=3.8",
)
