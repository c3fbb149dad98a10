#!/bin/bash
# cli_noalloc_est.sh — the embeddable estimation and control code calls no allocator.
# The sensors, estimator, PID, winch and controller keep fixed-size state and take only caller
# structs, so their object files must not reference malloc/calloc/realloc/free (or the other
# heap entry points). Checked with nm on the library's object files.
# Args: $1 = path of the cdpr binary (the object files live in the build tree beside it), $2 = source dir.
set -u
bin="$1"
src="${2:-}"
build="$(cd "$(dirname "$bin")" && pwd)"
objdir="$(find "$build" -type d -path '*CMakeFiles/cdpr_core_obj.dir/src' 2>/dev/null | head -n 1)"
if [ -z "$objdir" ]; then
    echo "FAIL: no CMakeFiles/cdpr_core_obj.dir/src under $build"
    exit 1
fi
if ! command -v nm > /dev/null; then
    echo "FAIL: nm not found"
    exit 1
fi
files="estimation/sensors.c estimation/estimator.c estimation/frustum.c estimation/lsq.c core/cable.c core/random.c
       core/catenary.c plant/kinematics.c
       control/pid.c control/winch.c control/controller.c"
status=0
checked=0
for f in $files; do
    obj="$objdir/$f.o"
    if [ -n "$src" ] && [ ! -f "$src/src/$f" ]; then
        echo "FAIL: $src/src/$f is missing"
        status=1
        continue
    fi
    if [ ! -f "$obj" ]; then
        echo "FAIL: $obj not built"
        status=1
        continue
    fi
    bad="$(nm -u "$obj" | awk '{print $NF}' |
        grep -E '^(malloc|calloc|realloc|free|reallocarray|aligned_alloc|posix_memalign|memalign|valloc|pvalloc|strdup|strndup)(@.*)?$')"
    if [ -n "$bad" ]; then
        echo "FAIL: $f references: $(echo $bad)"
        status=1
    fi
    checked=$((checked + 1))
done
# the check must be able to fail: an object that does allocate is seen (model.c calls calloc)
model="$objdir/core/model.c.o"
if [ -f "$model" ] && ! nm -u "$model" | grep -qE '(^| )calloc(@.*)?$'; then
    echo "FAIL: the nm check did not see calloc in core/model.c.o"
    status=1
fi
[ $status -eq 0 ] && echo "ok: $checked object files of the estimation and control step code reference no allocator"
exit $status
