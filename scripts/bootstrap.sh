#!/usr/bin/env bash
# Installs what cdpr builds with (Debian 12 packages), then configures and builds it in build/.
# Safe to run again: packages already present are not reinstalled, the build is incremental.
#   BUILD_DIR   build directory (default: build)
#   CDPR_CMAKE_ARGS  extra CMake arguments
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake pkg-config libsundials-dev libyaml-dev libcmocka-dev gnuplot-nox fonts-dejavu-core
          python3-numpy # numpy: tests/cli_output.sh loads a timeseries.npy
          time # GNU time: bench/bench_memory.sh reads the peak RSS
          libopenmpi-dev openmpi-bin # optional: mpirun -n K cdpr sweep (libsundials-dev brings them anyway)
          libjs-three chromium-headless-shell # three.js: cdpr view embeds it; the browser: tests/cli_view_browser.sh
          python3-cffi python3-pytest python3-matplotlib) # the Python package (python/, docs/python.md) and its tests
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "bootstrap: installing ${missing[*]}" >&2
  if [ "$(id -u)" -ne 0 ]; then sudo=sudo; else sudo=; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

build=${BUILD_DIR:-build}
werror=OFF
[ "${CI:-}" = true ] && werror=ON
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DCDPR_WERROR=$werror ${CDPR_CMAKE_ARGS:-} >/dev/null
cmake --build "$build" -j"$(nproc)"
echo "bootstrap: built $build/cdpr" >&2
# Installs the libraries, headers, the command and the Python package under /usr/local (CMAKE_INSTALL_PREFIX), so
# that Debian's /usr/bin/python3 imports cdpr from any directory (docs/python.md). CDPR_NO_INSTALL=1 skips it.
if [ "${CDPR_NO_INSTALL:-0}" != 1 ]; then
  if [ "$(id -u)" -ne 0 ]; then sudo=sudo; else sudo=; fi
  $sudo cmake --install "$build" >/dev/null
  $sudo ldconfig
  echo "bootstrap: installed under $(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$build/CMakeCache.txt")" >&2
fi
