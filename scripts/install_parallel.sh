#!/usr/bin/env bash
# Install PySPH's distributed (MPI) engine into a virtualenv: Debian's Zoltan
# (libtrilinos-zoltan-dev), pyzoltan 1.1.1, and PySPH 1.0b2 rebuilt so that
# pysph.parallel.parallel_manager is compiled (PySPH builds it only when it
# finds Zoltan and pyzoltan at its own build time).
#
#   scripts/install_parallel.sh [VENV]        (default .venv; `make parallel`)
#
# Idempotent: when the venv already imports pysph.parallel.parallel_manager
# and pyzoltan it does nothing (about a second). Otherwise, as root on
# Debian/Ubuntu it apt-installs the system packages that are missing (as a
# normal user it names them and stops), then builds (about 5 min on 2 cores).
# The recipe is PySPH's own MPI CI's (ZOLTAN_INCLUDE/ZOLTAN_LIBRARY/
# USE_TRILINOS) and shared/notes/platform.md, section MPI.
set -euo pipefail

VENV=${1:-.venv}
PY="$VENV/bin/python"
PYZOLTAN_VERSION=1.1.1
PYSPH_VERSION=1.0b2
SYSTEM_PACKAGES="libopenmpi-dev openmpi-bin libtrilinos-zoltan-dev"
ZOLTAN_INCLUDE=${ZOLTAN_INCLUDE:-/usr/include/trilinos}
ZOLTAN_LIBRARY=${ZOLTAN_LIBRARY:-/usr/lib/$(gcc -dumpmachine 2>/dev/null || echo x86_64-linux-gnu)}

say() { echo "install_parallel: $*"; }

check() {
    "$PY" -c 'import pyzoltan, pysph, pysph.parallel.parallel_manager
assert pysph.in_parallel(), "pysph.in_parallel() is false"' 2>/dev/null
}

if [ ! -x "$PY" ]; then
    say "no virtualenv at $VENV (run make venv first)" >&2
    exit 1
fi

if check; then
    say "already done: $VENV imports pysph.parallel.parallel_manager"
    exit 0
fi

# 1. System packages: Open MPI and Debian's Zoltan (headers in
#    /usr/include/trilinos, library libtrilinos_zoltan.so).
if [ ! -e "$ZOLTAN_INCLUDE/zoltan.h" ] || \
   [ ! -e "$ZOLTAN_LIBRARY/libtrilinos_zoltan.so" ] || \
   ! command -v mpicc >/dev/null || ! command -v mpirun >/dev/null; then
    if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
        say "apt-get install $SYSTEM_PACKAGES"
        export DEBIAN_FRONTEND=noninteractive
        apt-get update
        apt-get install -y $SYSTEM_PACKAGES
    else
        say "missing system packages; as root install: $SYSTEM_PACKAGES" >&2
        exit 1
    fi
fi
for f in "$ZOLTAN_INCLUDE/zoltan.h" "$ZOLTAN_LIBRARY/libtrilinos_zoltan.so"; do
    if [ ! -e "$f" ]; then
        say "$f not found (set ZOLTAN_INCLUDE / ZOLTAN_LIBRARY)" >&2
        exit 1
    fi
done

# 2. Build requirements, in the venv (the builds below use no isolation so
#    that they see this mpi4py, cyarray and numpy; pyzoltan 1.1.1's
#    pyproject needs setuptools >= 77 then). numpy stays below 2.4 as in
#    `make venv` (numpy 2.4 breaks PySPH's OpenCL neighbour search).
"$PY" -m pip install "setuptools>=77" wheel cython "numpy>=2,<2.4" mako \
    beaker pytools cyarray compyle mpi4py

export ZOLTAN_INCLUDE ZOLTAN_LIBRARY USE_TRILINOS=1

# 3. pyzoltan, then PySPH rebuilt from source against it (no cached wheel:
#    a cached one is the serial build).
say "building pyzoltan $PYZOLTAN_VERSION"
"$PY" -m pip install --no-build-isolation --no-cache-dir --no-deps \
    "pyzoltan==$PYZOLTAN_VERSION"
say "rebuilding PySPH $PYSPH_VERSION with Zoltan"
"$PY" -m pip install --no-build-isolation --no-cache-dir --no-deps \
    --force-reinstall --no-binary pysph "pysph==$PYSPH_VERSION"

if ! check; then
    say "the build finished but $VENV still cannot import pysph.parallel.parallel_manager:" >&2
    "$PY" -c 'import pyzoltan, pysph.parallel.parallel_manager' >&2 || true
    exit 1
fi
"$PY" -c 'import pysph, pyzoltan, mpi4py; print("install_parallel: ok: pysph", pysph.__version__, "in_parallel", bool(pysph.in_parallel()), "pyzoltan", getattr(pyzoltan, "__version__", "?"), "mpi4py", mpi4py.__version__)'
