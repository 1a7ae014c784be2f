#!/bin/sh
# Side-by-side loading comparison of gltfanim, cgltf and fastgltf (docs/BENCHMARKS.md, "Peers").
# Not run in CI. The peers are built from checkouts you give (never vendored), at -O3:
#
#   bench/peers/load_peers.sh --cgltf /path/cgltf --fastgltf /path/fastgltf \
#       --gltfanim after=build-release [--gltfanim before=other-build] \
#       [--rounds 3] [--runs 3] [--novalid] [--callgrind] [--out DIR] FILE...
#
# --gltfanim NAME=DIR links DIR/libgltfanim.a (a Release build of this repository; give several to
# compare builds). fastgltf is compiled against the system simdjson (Debian: libsimdjson-dev).
# Each round runs every harness once per file, in turn (interleaved), each doing 1 warm-up and
# RUNS timed loads of thread CPU time; the table gives the median over all ROUNDS x RUNS loads.
# --novalid adds rows without validation. --callgrind also prints the instructions of one load
# (valgrind --toggle-collect=peer_load_once, after the warm-up load).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
cgltf="" fastgltf="" builds="" rounds=3 runs=3 novalid=0 callgrind=0 out=/tmp/gltfanim-peers files=""
while [ $# -gt 0 ]; do
    case "$1" in
    --cgltf) cgltf=$2; shift 2 ;;
    --fastgltf) fastgltf=$2; shift 2 ;;
    --gltfanim) builds="$builds $2"; shift 2 ;;
    --rounds) rounds=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --novalid) novalid=1; shift ;;
    --callgrind) callgrind=1; shift ;;
    --out) out=$2; shift 2 ;;
    -h|--help) sed -n '2,16p' "$0"; exit 0 ;;
    *) files="$files $1"; shift ;;
    esac
done
[ -n "$files" ] || { echo "no FILE given (try --help)" >&2; exit 2; }
mkdir -p "$out"
cc=${CC:-cc} cxx=${CXX:-c++}
exes=""
for b in $builds; do
    name=${b%%=*} dir=${b#*=}
    $cc -O3 -std=c11 -D_POSIX_C_SOURCE=200809L -I"$repo/include" "$here/load_gltfanim.c" "$dir/libgltfanim.a" -lm -lmeshoptimizer \
        -o "$out/ga_$name"
    exes="$exes ga_$name"
done
if [ -n "$cgltf" ]; then
    $cc -O3 -std=c11 -D_POSIX_C_SOURCE=200809L -I"$cgltf" "$here/load_cgltf.c" -lm -o "$out/cgltf"
    exes="$exes cgltf"
fi
if [ -n "$fastgltf" ]; then
    if [ ! -f "$out/libfastgltf.a" ]; then
        for s in fastgltf base64 io; do
            $cxx -O3 -DNDEBUG -std=c++17 -I"$fastgltf/include" -c "$fastgltf/src/$s.cpp" -o "$out/fastgltf_$s.o"
        done
        ar rcs "$out/libfastgltf.a" "$out"/fastgltf_*.o
    fi
    $cxx -O3 -DNDEBUG -std=c++17 -I"$fastgltf/include" "$here/load_fastgltf.cpp" "$out/libfastgltf.a" -lsimdjson \
        -o "$out/fastgltf"
    exes="$exes fastgltf"
fi
log="$out/rounds.txt"
: >"$log"
modes=1
[ "$novalid" = 1 ] && modes="1 0"
r=0
while [ "$r" -lt "$rounds" ]; do
    for f in $files; do
        for v in $modes; do
            for e in $exes; do "$out/$e" "$f" "$runs" "$v" | sed "s|^[a-z]*|$e|" >>"$log"; done
        done
    done
    r=$((r + 1))
done
echo "# $(grep -m1 'model name' /proc/cpuinfo | sed 's/.*: //'), load average $(cut -d' ' -f1-3 /proc/loadavg)"
echo "# median thread CPU ms over $rounds interleaved rounds x $runs loads (after 1 warm-up per process)"
awk '{ key = $1 " " $2; for (i = 3; i <= NF; i++) v[key] = v[key] " " $i; if (!(key in seen)) { seen[key] = 1; order[n++] = key } }
     END { for (k = 0; k < n; k++) { key = order[k]; m = split(substr(v[key], 2), a, " ");
           for (i = 1; i <= m; i++) for (j = i + 1; j <= m; j++) if (a[j] + 0 < a[i] + 0) { t = a[i]; a[i] = a[j]; a[j] = t }
           med = m % 2 ? a[(m + 1) / 2] : (a[m / 2] + a[m / 2 + 1]) / 2;
           printf "%-22s %-50s %8.3f ms  (min %.3f, max %.3f, n %d)\n", substr(key, 1, index(key, " ") - 1), substr(key, index(key, " ") + 1), med, a[1], a[m], m } }' "$log"
if [ "$callgrind" = 1 ]; then
    echo "# instructions of one load (callgrind, after the warm-up load)"
    for f in $files; do
        for e in $exes; do
            valgrind --tool=callgrind --toggle-collect=peer_load_once --callgrind-out-file="$out/cg.out" \
                "$out/$e" "$f" 1 1 >/dev/null 2>"$out/cg.err" || { echo "$e $f: valgrind failed" >&2; continue; }
            ir=$(grep -m1 '^summary:' "$out/cg.out" | awk '{print $2}')
            # toggle-collect counts the warm-up load too: the harness does two loads, so halve it.
            printf "%-22s %-50s %12s Ir per load\n" "$e" "$f" "$((ir / 2))"
        done
    done
fi
