#!/bin/bash
# cli_version.sh CDPR SRC — `cdpr --version` names the version of CMakeLists.txt, the commit the
# build came from (a commit of SRC's repository, or "unknown" outside a git checkout), and the
# SUNDIALS and libyaml versions, each compared with what the installed packages say independently
# (sundials_config.h, pkg-config). The commit capture script is also run on a directory that is
# not a git checkout.
set -u
CDPR=$1
SRC=$2
fails=0
fail() { echo "FAIL: $*"; fails=$((fails + 1)); }
T=$(mktemp -d)
trap 'rm -rf "$T"' EXIT

"$CDPR" --version >"$T/v.txt" 2>"$T/err.txt" || fail "cdpr --version exited $?"
[ -s "$T/err.txt" ] && fail "cdpr --version wrote on stderr: $(cat "$T/err.txt")"
cat "$T/v.txt"
want=$(sed -n 's/^project(cdpr VERSION \([0-9.]*\).*/\1/p' "$SRC/CMakeLists.txt")
[ -n "$want" ] || fail "no version in CMakeLists.txt"
[ "$(sed -n 1p "$T/v.txt")" = "cdpr $want" ] || fail "first line is not 'cdpr $want'"
grep -q "^library:  libcdpr $want, commit " "$T/v.txt" || fail "the library's version is not $want"

commit=$(sed -n 's/^library:  libcdpr [^,]*, commit \(.*\)$/\1/p' "$T/v.txt")
if git -C "$SRC" rev-parse --show-toplevel >/dev/null 2>&1 &&
   [ "$(cd "$(git -C "$SRC" rev-parse --show-toplevel)" && pwd -P)" = "$(cd "$SRC" && pwd -P)" ]; then
    hash=${commit%-dirty}
    [[ $hash =~ ^[0-9a-f]{12}$ ]] || fail "commit '$commit' is not 12 hex digits (with an optional -dirty)"
    git -C "$SRC" cat-file -e "$hash^{commit}" 2>/dev/null || fail "commit $hash is not a commit of $SRC"
else
    [ "$commit" = unknown ] || fail "outside a git checkout the commit must be 'unknown', not '$commit'"
fi

# SUNDIALS: the run-time version and the headers' version, both from sundials_config.h here
sun=$(sed -n 's/^#define SUNDIALS_VERSION "\(.*\)"$/\1/p' /usr/include/sundials/sundials_config.h)
[ -n "$sun" ] || fail "no SUNDIALS_VERSION in /usr/include/sundials/sundials_config.h"
grep -qx "SUNDIALS: $sun (headers $sun)" "$T/v.txt" || fail "SUNDIALS line is not '$sun (headers $sun)'"
yv=$(pkg-config --modversion yaml-0.1)
grep -qx "libyaml:  $yv" "$T/v.txt" || fail "libyaml line is not '$yv'"

# the capture script: outside a git work tree "unknown", and an unchanged header is not rewritten
mkdir -p "$T/notgit"
cmake -DSRC="$T/notgit" -DOUT="$T/c.h" -P "$SRC/cmake/git_commit.cmake" || fail "git_commit.cmake failed"
grep -qx '#define CDPR_BUILD_COMMIT "unknown"' "$T/c.h" || fail "outside git: $(cat "$T/c.h")"
touch -d '2000-01-01' "$T/c.h"
cmake -DSRC="$T/notgit" -DOUT="$T/c.h" -P "$SRC/cmake/git_commit.cmake"
[ "$(stat -c %Y "$T/c.h")" = "$(date -d '2000-01-01' +%s)" ] || fail "an unchanged commit header was rewritten"
# a git repository inside which the source is only a subdirectory: still "unknown"
if command -v git >/dev/null; then
    git init -q "$T/repo" && mkdir -p "$T/repo/sub" && echo x >"$T/repo/f" &&
        git -C "$T/repo" -c user.name=t -c user.email=t@t add f && git -C "$T/repo" -c user.name=t -c user.email=t@t commit -qm x
    cmake -DSRC="$T/repo/sub" -DOUT="$T/c2.h" -P "$SRC/cmake/git_commit.cmake"
    grep -qx '#define CDPR_BUILD_COMMIT "unknown"' "$T/c2.h" || fail "a subdirectory of another repository: $(cat "$T/c2.h")"
    cmake -DSRC="$T/repo" -DOUT="$T/c3.h" -P "$SRC/cmake/git_commit.cmake"
    h=$(git -C "$T/repo" rev-parse --short=12 HEAD)
    grep -qx "#define CDPR_BUILD_COMMIT \"$h\"" "$T/c3.h" || fail "a clean repository: $(cat "$T/c3.h"), want $h"
    echo y >"$T/repo/f"
    cmake -DSRC="$T/repo" -DOUT="$T/c3.h" -P "$SRC/cmake/git_commit.cmake"
    grep -qx "#define CDPR_BUILD_COMMIT \"$h-dirty\"" "$T/c3.h" || fail "a changed tracked file: $(cat "$T/c3.h"), want $h-dirty"
fi

if [ $fails -ne 0 ]; then echo "cli_version: $fails failure(s)"; exit 1; fi
echo "cli_version: all checks passed"
