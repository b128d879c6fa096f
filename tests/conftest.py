"""Shared test configuration.

Tests marked ``opencl`` need pyopencl and at least one OpenCL device (PoCL,
``apt-get install pocl-opencl-icd``, gives one on the CPU). Where there is
none they are skipped with the reason (pyopencl missing, no platform, no
device). CI installs PoCL and sets ``SPHREAER_REQUIRE_OPENCL=1``: there a
missing device is an error, so the OpenCL tests cannot silently skip.
"""
import functools
import os

# Compile the generated code at -O1 -g0 in the tests (and in the processes
# they start, which inherit the variable): a third of PySPH's compile time,
# the same bits. Importing sphreaer_pysph applies it
# (sphreaer_pysph/compile_level.py). SPHREAER_COMPILE=full tests PySPH's
# own flags.
os.environ.setdefault('SPHREAER_COMPILE', 'fast')

import pytest  # noqa: E402

REQUIRE_OPENCL = os.environ.get('SPHREAER_REQUIRE_OPENCL', '') not in (
    '', '0')


@functools.lru_cache(maxsize=None)
def opencl_unavailable():
    """None when an OpenCL device can be used, else why not (a string)."""
    try:
        import pyopencl as cl
    except Exception as exc:  # ImportError, or a broken ICD loader
        return 'pyopencl cannot be imported (%s: %s)' % (
            type(exc).__name__, exc)
    try:
        platforms = cl.get_platforms()
    except Exception as exc:  # e.g. PLATFORM_NOT_FOUND_KHR: no ICD installed
        return 'no OpenCL platform (%s: %s); install pocl-opencl-icd' % (
            type(exc).__name__, exc)
    devices = []
    for platform in platforms:
        try:
            devices.extend(platform.get_devices())
        except Exception:
            pass
    if not devices:
        return 'OpenCL platform(s) %s have no device' % (
            ', '.join(p.name for p in platforms))
    return None


#: Test files that take longest, run first (measured with --durations, 2
#: workers on 2 cores, stop 31: docs/performance.md). `make test` runs the
#: MPI tests (test_mpi.py) alone first, then the rest in one pytest-xdist
#: worker per core, each taking whole files (--dist loadfile) in collection
#: order (--no-loadscope-reorder); a long file started last would leave one
#: worker running it alone at the end. xdist has no option for this.
LONGEST_FIRST = ('test_hydrostatic.py', 'test_scenes.py',
                 'test_stability.py', 'test_inflow.py')


def pytest_collection_modifyitems(session, config, items):
    """Move the files of ``LONGEST_FIRST`` to the front (a stable sort: the
    order within a file and of the other files is kept)."""
    def rank(item):
        name = item.path.name
        return (LONGEST_FIRST.index(name) if name in LONGEST_FIRST
                else len(LONGEST_FIRST))
    items.sort(key=rank)


def require_opencl():
    """Skip (or, with SPHREAER_REQUIRE_OPENCL=1, fail) the calling test when
    no OpenCL device is usable."""
    reason = opencl_unavailable()
    if reason is None:
        return
    if REQUIRE_OPENCL:
        pytest.fail('SPHREAER_REQUIRE_OPENCL=1 but ' + reason, pytrace=False)
    pytest.skip('OpenCL unavailable: ' + reason)


def pytest_runtest_setup(item):
    if item.get_closest_marker('opencl') is not None:
        require_opencl()


@pytest.fixture
def opencl():
    """Request this fixture (or mark the test ``opencl``) to need OpenCL."""
    require_opencl()


def pytest_report_header(config):
    reason = opencl_unavailable()
    if reason is None:
        import pyopencl as cl
        names = ['%s: %s' % (p.name, d.name) for p in cl.get_platforms()
                 for d in p.get_devices()]
        return 'OpenCL devices: ' + '; '.join(names)
    return 'OpenCL: unavailable (%s)%s' % (
        reason, ' -- REQUIRED, opencl tests will fail' if REQUIRE_OPENCL
        else ', opencl tests will be skipped')
