#!/bin/bash
# cli_headers.sh CDPR SOURCE_DIR — every public header compiles on its own (C17 and as C++ when a C++
# compiler is there), with the project's warnings as errors, and the umbrella header cdpr/cdpr.h names
# every one of them. The core headers include nothing outside cdpr-core's (no SUNDIALS, no libyaml).
set -u
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
flags="-std=c17 -Wall -Wextra -Wpedantic -Wshadow -Wstrict-prototypes -Wdouble-promotion -Werror -fsyntax-only"
core="math status random cable catenary model model_error kinematics plant statics trajectory sensors estimator control filter wind damper fk distribution workspace modes interference version export"
for h in "$src"/include/cdpr/*.h; do
  n=$(basename "$h" .h)
  printf '#include "cdpr/%s.h"\ntypedef int cdpr_header_test_unit;\n' "$n" > "$tmp/$n.c"
  cc $flags -I"$src/include" "$tmp/$n.c" 2>"$tmp/err" || { echo "FAIL: cdpr/$n.h does not compile on its own"; cat "$tmp/err"; fail=1; }
  [ "$n" = cdpr ] || grep -q "\"cdpr/$n.h\"" "$src/include/cdpr/cdpr.h" || { echo "FAIL: cdpr/cdpr.h does not include cdpr/$n.h"; fail=1; }
  case " $core " in *" $n "*)
    for inc in $(grep -o '#include "cdpr/[a-z_]*\.h"' "$h" | sed 's/.*cdpr\/\(.*\)\.h"/\1/'); do
      case " $core " in *" $inc "*) ;; *) echo "FAIL: core header cdpr/$n.h includes cdpr/$inc.h, which is not core"; fail=1;; esac
    done;;
  esac
done
if command -v c++ >/dev/null; then
  printf '#include "cdpr/cdpr.h"\nint main() { return 0; }\n' > "$tmp/all.cpp"
  c++ -std=c++17 -Wall -Wextra -Werror -fsyntax-only -I"$src/include" "$tmp/all.cpp" 2>"$tmp/err" || { echo "FAIL: cdpr/cdpr.h as C++"; cat "$tmp/err"; fail=1; }
fi
[ $fail = 0 ] && echo "cli_headers: every header compiles on its own"
exit $fail
