"""How hard the C++ compiler optimises PySPH's generated code.

PySPH 1.0b2 compiles every new equation set through compyle with the
interpreter's CFLAGS (``-g`` among them) and ``-O3`` appended last
(``compyle/ext_module.py``, ``ExtModule._get_extra_args``). On this
project's 2-core machines that is about 50 s per set (the largest, of a
spillway scene: 116,000 lines of C++), and the default test run builds
77 sets (its fresh-clone CI run, stop 30): before this module, compiling
was most of its time.

``SPHREAER_COMPILE=fast`` (tests/conftest.py sets it for the tests unless
it is set already; ``SPHREAER_COMPILE=full`` keeps PySPH's flags) compiles
at ``-O1 -g0`` instead: 22 s for that set against 60 s, and the same
cost per step (the time goes to PySPH's own neighbour search, compiled at
install). Neither level enables ``-ffast-math``, so both keep IEEE
arithmetic in the written order: a Cheng run gave the same bits after
1,500 steps (docs/performance.md). The modules are named
apart from the ``-O3`` ones (a marker comment changes the source's hash),
so the cache in ``~/.pysph/source`` never gives a fast-compiled module
to a run without the variable. Read once, when the package is imported,
so that every process (``sphreaer run``, MPI ranks, examples) of a test
compiles alike.
"""
import os

LEVELS = ('fast', 'full')
FAST_FLAGS = ['-O1', '-g0']
_MARKER = '\n# sphreaer_pysph: compiled with SPHREAER_COMPILE=fast (%s)\n' % (
    ' '.join(FAST_FLAGS))


def requested_level(environ=os.environ):
    """'fast' or 'full' from ``SPHREAER_COMPILE`` (unset: 'full')."""
    level = environ.get('SPHREAER_COMPILE', '') or 'full'
    if level not in LEVELS:
        raise ValueError('SPHREAER_COMPILE must be one of %s, not %r'
                         % (', '.join(LEVELS), level))
    return level


def use_fast_compile():
    """Make compyle build new modules at ``-O1 -g0`` under names of their
    own. Idempotent."""
    from compyle import ext_module
    cls = ext_module.ExtModule
    if getattr(cls, '_sphreaer_fast', False):
        return
    init, extra_args = cls.__init__, cls._get_extra_args

    def __init__(self, src, *args, **kw):
        init(self, src + _MARKER, *args, **kw)

    def _get_extra_args(self):
        # compyle appends -O3 to extra_compile_args on every call
        ec, el = extra_args(self)
        ec = [f for f in ec if not f.startswith('-O')] + FAST_FLAGS
        return ec, el

    cls._sphreaer_unpatched = (init, extra_args)
    cls.__init__ = __init__
    cls._get_extra_args = _get_extra_args
    cls._sphreaer_fast = True


def unpatched(cls):
    """compyle's own ``ExtModule.__init__`` and ``_get_extra_args`` (those
    of PySPH's flags), patched or not."""
    return getattr(cls, '_sphreaer_unpatched',
                   (cls.__init__, cls._get_extra_args))


def apply_from_environment():
    if requested_level() == 'fast':
        use_fast_compile()
