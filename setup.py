"""Build of the C extension wheelset._core (metadata lives in pyproject.toml)."""
import glob
import os

import numpy
from setuptools import Extension, setup

# The core's own test and benchmark programs are not part of the extension.
core_sources = sorted(
    f for f in glob.glob(os.path.join("csrc", "*.c"))
    if not os.path.basename(f).startswith(("t_", "bench_"))
)

ext = Extension(
    "wheelset._core",
    sources=["wheelset/_core.c"] + core_sources,
    include_dirs=["csrc", numpy.get_include()],
    # Build against NumPy 2 headers but run on every NumPy that
    # pyproject's dependencies admit (>= 1.25).
    define_macros=[("NPY_TARGET_VERSION", "NPY_1_25_API_VERSION")],
    # Fast-math flags would delete the isfinite/isnan checks the core relies on.
    extra_compile_args=["-std=c99", "-O2", "-fno-fast-math"] if os.name != "nt" else [],
)

setup(ext_modules=[ext])
