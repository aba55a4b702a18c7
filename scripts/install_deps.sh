#!/usr/bin/env bash
# System packages the build and the tests need beyond gcc, make and Python (Debian/Ubuntu):
#   gcc-mingw-w64-x86-64  the win64 binaries inside every FMU (cross-compiled; docs/platforms.md)
#   wine64                runs them in the tests (fmu_test/test_win64.py, make cross-check)
#   valgrind              make valgrind (.ci/run)
# None of them is needed by `make` or `make run`: without mingw-w64 the FMUs carry linux64
# binaries only, and the tests that need Wine are skipped (`make test` says so at the end).
# Idempotent: installs only what is missing, says nothing when all is there. `make test` and
# `make cross-check` call it (the Makefile's `deps`); it installs (apt-get) only as root,
# as CI runs; as any other user it names what is missing and how to install it, and goes on.
#   scripts/install_deps.sh --check   exit 1 (and list them) if packages are missing
#   sudo scripts/install_deps.sh      install them as a user with sudo
#   T4WS_NO_INSTALL=1                 never install, not even as root: only name what is missing
set -euo pipefail

PACKAGES=(gcc-mingw-w64-x86-64 wine64 valgrind)

installed() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }

if ! command -v dpkg-query >/dev/null || ! command -v apt-get >/dev/null; then
  echo "install_deps.sh: not a Debian-like system: install by hand a mingw-w64 x86_64 cross" \
       "gcc (for win64 binaries), Wine and valgrind; the build goes on without them" >&2
  exit 0
fi

missing=()
for p in "${PACKAGES[@]}"; do installed "$p" || missing+=("$p"); done
[ ${#missing[@]} -eq 0 ] && exit 0

if [ "${1:-}" = "--check" ]; then
  echo "missing: ${missing[*]}"
  exit 1
fi
how="as root: scripts/install_deps.sh, or apt-get install ${missing[*]}"
if [ -n "${T4WS_NO_INSTALL:-}" ]; then
  echo "install_deps.sh: T4WS_NO_INSTALL is set, not installing ${missing[*]} ($how)" >&2
  exit 0
fi
if [ "$(id -u)" != 0 ]; then
  echo "install_deps.sh: not root, not installing ${missing[*]}; going on without them ($how)" >&2
  exit 0
fi

echo "install_deps.sh: installing ${missing[*]}"
apt-get update -qq
env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
  "${missing[@]}" >/dev/null
for p in "${missing[@]}"; do
  installed "$p" || { echo "install_deps.sh: $p did not install" >&2; exit 1; }
done
