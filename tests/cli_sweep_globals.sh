#!/bin/bash
# cli_sweep_globals.sh CDPR SRC — the library holds no mutable static data (what running studies on threads
# relies on, beside test_reentrant under ThreadSanitizer): no object file of libcdpr-core, libcdpr-sim or
# libcdpr-io has a non-empty writable data section (.data, .bss, COMMON) or thread-local storage; tables the
# library keeps are const (.rodata, .data.rel.ro). The check fails on a single `static int counter;`: it is
# shown failing on such an object below.
set -u
CDPR=$1
BUILD=$(dirname "$CDPR")
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
command -v objdump >/dev/null || { echo "FAIL: objdump (binutils) is missing"; exit 1; }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

# writable() FILE: prints "member section size" for every non-empty writable or thread-local section
writable() {
    objdump -h "$1" | awk '
        /file format/ { member = $1; sub(/:$/, "", member) }
        $2 ~ /^\.(data|bss|tdata|tbss)(\.|$)/ && $2 !~ /\.rel\.ro/ && $3 !~ /^0+$/ { print member, $2, $3 }'
    nm -A "$1" 2>/dev/null | awk '$2 == "C" || $3 == "C" { print $1, "COMMON" }'
}

for lib in libcdpr-core.a libcdpr-sim.a libcdpr-io.a; do
    [ -f "$BUILD/$lib" ] || { fail "$BUILD/$lib not found"; continue; }
    out=$(writable "$BUILD/$lib")
    [ -z "$out" ] || fail "$lib has mutable static data: $out"
done

# the check can fail: an object with one mutable static counter is caught
printf 'static int counter;\nint bump(void);\nint bump(void) { return ++counter; }\n' >"$T/g.c"
cc -c -O2 -fPIC "$T/g.c" -o "$T/g.o" && ar rcs "$T/libg.a" "$T/g.o"
[ -n "$(writable "$T/libg.a")" ] || fail "the check does not see a static counter"

[ $fails -eq 0 ] && echo "cli_sweep_globals: no mutable static data in the library"
exit $((fails > 0))
