#!/usr/bin/env bash
# Installing puts the libraries (cdpr-core, cdpr-sim, cdpr-io), headers, pkg-config files and a CMake
# package in place, and programs outside the tree build against each and compute a tension by eq. 3-4
# (1470 N for 1 mm of stretch on a 10 m cable with E S = 1.47e7 N: 1.47e7 * 1e-3 / 10, activation 1 to
# double precision). The core library must need nothing but libm: its pkg-config module names no
# SUNDIALS or libyaml, and its shared object has no such dependency.
# Usage: cli_install.sh CDPR_BINARY SOURCE_DIR
set -u
bin=$1
build=$(cd "$(dirname "$bin")" && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
check() { if ! eval "$2"; then echo "FAIL: $1"; fail=1; fi; }
cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log" 2>&1 || { echo "FAIL: cmake --install"; cat "$tmp/install.log"; exit 1; }
p=$tmp/prefix
for l in core sim io; do
  check "library cdpr-$l installed" "ls $p/lib*/libcdpr-$l.so >/dev/null 2>&1"
  check "pkg-config module cdpr-$l" "ls $p/lib*/pkgconfig/cdpr-$l.pc >/dev/null 2>&1"
done
check "cdpr-core links neither SUNDIALS nor libyaml" "! ldd $p/lib*/libcdpr-core.so | grep -Eq 'sundials|yaml'"
check "cdpr-sim links SUNDIALS" "ldd $p/lib*/libcdpr-sim.so | grep -q sundials"
check "headers installed" "[ -f $p/include/cdpr/sim.h ] && [ -f $p/include/cdpr/estimator.h ]"
check "pkg-config file" "ls $p/lib*/pkgconfig/cdpr.pc >/dev/null 2>&1"
check "CMake package" "ls $p/lib*/cmake/cdpr/cdprConfig.cmake >/dev/null 2>&1"
check "the command" "[ -x $p/bin/cdpr ] && $p/bin/cdpr --version | grep -q '^cdpr '"
cat > "$tmp/use.c" <<'C'
#include <stdio.h>
#include "cdpr/cable.h"
int main(void)
{
    cdpr_cable_law law = {1.47e7, 0.0, 5.0, 2e5};
    printf("%.6f\n", cdpr_cable_force(&law, 10.0, 1e-3, 0.0));
    return 0;
}
C
pc=$(ls -d "$p"/lib*/pkgconfig | head -1)
# a sanitizer build installs instrumented libraries: their users link the runtime too
san=
grep -q '^CDPR_SANITIZE:BOOL=ON' "$build/CMakeCache.txt" 2>/dev/null && san="-fsanitize=address,undefined"
check "cdpr-core's pkg-config names no SUNDIALS or libyaml" \
  "! PKG_CONFIG_PATH=$pc pkg-config --libs --static cdpr-core | grep -Eq 'sundials|yaml'"
for mod in cdpr cdpr-core; do
  if cc $san "$tmp/use.c" $(PKG_CONFIG_PATH=$pc pkg-config --cflags --libs $mod) -Wl,-rpath,"$(dirname "$pc")" \
      -o "$tmp/use_$mod" 2>"$tmp/pc.log"; then
    check "pkg-config $mod program computes eq. 3-4" "[ \"\$($tmp/use_$mod)\" = 1470.000000 ]"
  else
    echo "FAIL: building with pkg-config $mod"; cat "$tmp/pc.log"; fail=1
  fi
done
check "the cdpr-core program needs no SUNDIALS or libyaml" "! ldd $tmp/use_cdpr-core | grep -Eq 'sundials|yaml'"
mkdir -p "$tmp/cm"
cat > "$tmp/cm/CMakeLists.txt" <<C
cmake_minimum_required(VERSION 3.20)
project(use C)
find_package(cdpr REQUIRED)
add_executable(use_cm $tmp/use.c)
target_link_libraries(use_cm PRIVATE cdpr::cdpr)
add_executable(use_core $tmp/use.c)
target_link_libraries(use_core PRIVATE cdpr::core)
C
if cmake -S "$tmp/cm" -B "$tmp/cm/b" -DCMAKE_PREFIX_PATH="$p" -DCMAKE_C_FLAGS="$san" -DCMAKE_EXE_LINKER_FLAGS="$san" >"$tmp/cm.log" 2>&1 && cmake --build "$tmp/cm/b" >>"$tmp/cm.log" 2>&1; then
  check "CMake program computes eq. 3-4" "[ \"\$($tmp/cm/b/use_cm)\" = 1470.000000 ]"
  check "CMake cdpr::core program computes eq. 3-4" "[ \"\$($tmp/cm/b/use_core)\" = 1470.000000 ]"
else
  echo "FAIL: building with find_package(cdpr)"; tail -20 "$tmp/cm.log"; fail=1
fi
[ $fail = 0 ] && echo "cli_install: all checks passed"
exit $fail
