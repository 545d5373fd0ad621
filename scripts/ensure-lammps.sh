#!/usr/bin/env bash
# Installs the LAMMPS reference (issue 15) into the project-local folder .reference/lammps:
#   - the PyPI wheel `lammps` (2025 release, GRANULAR package, ships liblammps.so) in a venv;
#   - Debian's MPICH runtime (libmpich12), which liblammps.so links against;
#   - a symlink libmpi.so.12 -> libmpich.so.12 in .reference/lammps/lib (the wheel asks for libmpi.so.12).
# Prints the folder to put on LD_LIBRARY_PATH and the library path (CAPDEM_LAMMPS_LIB) on stdout.
# Idempotent: a second run only checks. Fails with a message naming the step that failed.
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$(pwd)/.reference/lammps"
VENV="$ROOT/venv"
LIBDIR="$ROOT/lib"
# The release the cross-check was measured with (paper/crosscheck/README.md).
LAMMPS_WHEEL="${CAPDEM_LAMMPS_WHEEL:-lammps==2025.7.22}"
fail() { echo "capdem: ensure-lammps: $*" >&2; exit 1; }
mkdir -p "$LIBDIR"

# 1. MPICH runtime.
find_mpich() { ldconfig -p 2>/dev/null | awk '/libmpich\.so\.12 /{print $NF; exit}'; }
MPICH="$(find_mpich || true)"
if [ -z "$MPICH" ]; then
  echo "capdem: ensure-lammps: libmpich12 not found; installing it with apt-get" >&2
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null 2>&1 && SUDO="sudo" || fail "cannot install libmpich12: not root and no sudo; install libmpich12 by hand"
  fi
  command -v apt-get >/dev/null 2>&1 || fail "cannot install libmpich12: apt-get not available; install an MPICH runtime providing libmpich.so.12 by hand"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq || fail "apt-get update failed"
  $SUDO apt-get install -y -qq libmpich12 >/dev/null || fail "apt-get install libmpich12 failed"
  MPICH="$(find_mpich || true)"
  [ -n "$MPICH" ] || fail "libmpich12 installed but ldconfig does not list libmpich.so.12"
fi
ln -sf "$MPICH" "$LIBDIR/libmpi.so.12"
# The wheel's liblammps.so asks for libmpi.so.12 by name, and the dynamic loader reads
# LD_LIBRARY_PATH only at process start: as root, also put the link in /usr/local/lib (on the
# loader's default path) so that capdem loads LAMMPS without any environment variable.
if [ "$(id -u)" -eq 0 ] && [ -d /usr/local/lib ]; then
  ln -sf "$MPICH" /usr/local/lib/libmpi.so.12 && ldconfig 2>/dev/null || true
fi

# 2. The wheel in a venv.
PY="${PYTHON:-python3}"
command -v "$PY" >/dev/null 2>&1 || fail "python3 not found (needed for the lammps wheel); set PYTHON"
if [ ! -x "$VENV/bin/python" ]; then
  "$PY" -m venv "$VENV" || fail "python3 -m venv $VENV failed (Debian: apt-get install python3-venv)"
fi
if ! "$VENV/bin/python" -c 'import lammps' >/dev/null 2>&1; then
  echo "capdem: ensure-lammps: installing $LAMMPS_WHEEL into $VENV" >&2
  "$VENV/bin/python" -m pip install -q --disable-pip-version-check "$LAMMPS_WHEEL" \
    || fail "pip install $LAMMPS_WHEEL failed"
fi
SO="$(find "$VENV" -name 'liblammps*.so*' -type f | head -n 1)"
[ -n "$SO" ] || fail "the wheel installed but no liblammps*.so was found under $VENV"
ln -sf "$SO" "$LIBDIR/liblammps.so"

# 3. Check that it loads and has GRANULAR.
LD_LIBRARY_PATH="$LIBDIR${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" "$VENV/bin/python" - <<'PY' || fail "liblammps.so does not load or lacks the GRANULAR package (see the message above)"
import lammps
lmp = lammps.lammps(cmdargs=["-log", "none", "-screen", "none", "-nocite"])
assert lmp.has_style("pair", "granular"), "pair_style granular missing"
assert lmp.has_style("fix", "wall/gran"), "fix wall/gran missing"
lmp.close()
PY
# stdout: where the library is (the lines are valid shell assignments).
echo "LD_LIBRARY_PATH=$LIBDIR"
echo "CAPDEM_LAMMPS_LIB=$LIBDIR/liblammps.so"
