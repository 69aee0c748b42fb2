"""Build of the C extension wheelset._core (metadata lives in pyproject.toml)."""
import glob
import os

import numpy
from setuptools import Extension, setup
from setuptools.command.build_ext import build_ext


class build_ext_also_in_source(build_ext):
    """Build the extension, and also put a copy next to the Python sources.

    The README's commands run from the repository root, where the source
    folder wheelset/ comes first on sys.path and would shadow the installed
    package without its compiled _core.  With the copy, the checkout imports
    the same build that was installed.
    """

    def run(self):
        super().run()
        if not self.inplace:
            self.copy_extensions_to_source()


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

setup(ext_modules=[ext], cmdclass={"build_ext": build_ext_also_in_source})
