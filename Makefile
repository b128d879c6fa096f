# sphreaer_pysph: `make test` and `make demo` build the virtualenv first.
#   make venv    .venv with PySPH 1.0b2 (built from source; ~5 min, once),
#                after the Debian packages it needs (make system)
#   make parallel  PySPH's MPI engine in .venv: Debian's Zoltan, pyzoltan
#                1.1.1, PySPH rebuilt with Zoltan (~5 min, once; a no-op
#                when pysph.parallel imports; scripts/install_parallel.sh)
#   make test    the default test selection (not slow, not validation)
#   make demo    the demonstration scene
#   make cheng   the main job: Cheng's spillway, coarse (docs/scenes.md)
#   make clean   remove outputs and test caches (keeps .venv)
# PYTHON picks the interpreter the virtualenv is made from.

PYTHON ?= python3

# No debug information in what is compiled here (PySPH from source, twice
# with `make parallel`; the generated code of each equation set): the
# interpreter's CFLAGS carry -g, a third of gcc's time on PySPH's code, and
# -g0 after it changes no instruction.
export CFLAGS += -g0
VENV   := .venv
PY     := $(VENV)/bin/python
PIP    := $(PY) -m pip
STAMP  := $(VENV)/.installed

PACKAGES := "numpy>=2,<2.4" cython pysph==1.0b2 cyarray compyle h5py \
            matplotlib pytest pytest-xdist mpi4py automan pyopencl
# Debian packages: a C++ compiler, MPI (for mpi4py) and PoCL (OpenCL on the
# CPU, for the OpenCL tests).
SYSTEM_PACKAGES := build-essential libopenmpi-dev openmpi-bin \
                   pocl-opencl-icd ocl-icd-opencl-dev clinfo

.PHONY: venv system parallel test demo cheng clean

# Installs the Debian packages when one is missing and we are root (as on a
# fresh machine of this kind); otherwise says what to install.
system:
	@if command -v mpicc >/dev/null && command -v g++ >/dev/null && \
	    [ -e /etc/OpenCL/vendors/pocl.icd ]; then :; \
	elif [ "$$(id -u)" = 0 ] && command -v apt-get >/dev/null; then \
	    DEBIAN_FRONTEND=noninteractive apt-get update && \
	    DEBIAN_FRONTEND=noninteractive apt-get install -y $(SYSTEM_PACKAGES); \
	else \
	    echo "missing system packages; install: $(SYSTEM_PACKAGES)"; exit 1; \
	fi

venv: $(STAMP)

# Remade only when setup.py or this file change (then pip finds nearly
# everything installed already).
$(STAMP): setup.py Makefile | system
	test -x $(PY) || $(PYTHON) -m venv $(VENV)
	$(PIP) install --upgrade pip "setuptools>=77" wheel
	$(PIP) install $(PACKAGES)
	$(PIP) install --no-deps --no-build-isolation -e .
	$(PY) -c "import pysph, numpy, sphreaer_pysph; print('pysph', pysph.__version__, 'numpy', numpy.__version__)"
	touch $@

# MPI: apt-installs libtrilinos-zoltan-dev (as root) when missing, then
# builds pyzoltan and rebuilds PySPH in .venv; checks the import first.
parallel: $(STAMP)
	scripts/install_parallel.sh $(VENV)

# Two pytest runs. First the MPI tests (marker mpi), alone in one process:
# beside another busy process the 2-rank dam break took 256 s for the
# 1,000 steps that take 8 s serial (stop 32, docs/performance.md). Then the
# rest, in xdist workers (one per core; TEST_WORKERS=1 for one), each
# running whole test files (a file's module fixtures run once), the longest
# first (tests/conftest.py).
# Both always run; the target fails if either does. Each prints its
# slowest tests (--durations), so that a CI log shows where the time went.
# TEST_MARKS repeats pytest.ini's selection: a -m on the command line
# replaces the one in its addopts.
TEST_WORKERS ?= auto
TEST_MARKS   := not slow and not validation

test: $(STAMP)
	export OMP_WAIT_POLICY=$${OMP_WAIT_POLICY:-passive}; \
	$(PY) -m pytest -q --durations=10 -m "mpi and $(TEST_MARKS)" tests; \
	mpi=$$?; \
	$(PY) -m pytest -q --durations=25 -n $(TEST_WORKERS) --dist loadfile \
	    --no-loadscope-reorder -m "not mpi and $(TEST_MARKS)" tests; \
	rest=$$?; echo "make test: MPI tests exit $$mpi, the others exit $$rest"; \
	test $$mpi = 0 && test $$rest = 0

# Passive OpenMP waiting: with spinning threads a 2-core machine that is also
# running anything else is 10-25x slower than serial (README).
DEMO_ARGS ?=
demo: $(STAMP)
	OMP_WAIT_POLICY=$${OMP_WAIT_POLICY:-passive} \
	$(PY) examples/hydrostatic_tank.py --openmp -d outputs/hydrostatic_tank $(DEMO_ARGS)

# The main job: Cheng's spillway at a coarse resolution (docs/scenes.md);
# prints DO at the points beside Table 4 and names the plots.
CHENG_ARGS ?= --dp 0.008 --tf 0.15
cheng: $(STAMP)
	OMP_WAIT_POLICY=$${OMP_WAIT_POLICY:-passive} \
	$(VENV)/bin/sphreaer run cheng_spillway --openmp -d outputs/cheng_spillway $(CHENG_ARGS)

clean:
	rm -rf outputs .pytest_cache
