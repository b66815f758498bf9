#!/usr/bin/env bash
# Compile sphablate's numba kernels into the shared cache once per version of the sources
# (sphablate puts them in CACHE_DIR/numba-<digest of its sources>).
#
#   numba_warmup.sh CACHE_DIR
#
# Called by rule simulate before each run. The first job to find no stamp for the current
# sources takes an exclusive lock and runs a tiny scene (~2 min of compilation on 2 cores); the others wait
# for it and then load the compiled kernels. Several processes compiling into one numba cache
# at once can fail ("underlying object has vanished"), which this prevents. Cheap when warm:
# no Python import, one stat. Without flock (some network file systems) it just runs unlocked.
set -euo pipefail
cache="$1"
mkdir -p "$cache"
# sphablate keys its compiled kernels by this digest of its sources (sphablate/_cache.py); the
# Snakefile computes it once and exports it (a Python start per job costs ~0.5 s)
hash="${SPHABLATE_SOURCE_DIGEST:-$(python -c 'from sphablate._cache import source_digest; print(source_digest())')}"
stamp="$cache/sphablate-warm-$hash"
[ -e "$stamp" ] && exit 0

warm() {
    [ -e "$stamp" ] && return 0
    local tmp
    tmp="$(mktemp -d)"
    # deep enough for the removal front to stay clear of the sink (no box-bottom warning in the first job's log)
    echo 'domain: {dimension: 1, size_um: [4.0], spacing_um: 0.2}' > "$tmp/scene.yaml"
    SPHABLATE_CACHE_DIR="$cache" sphablate run "$tmp/scene.yaml" -o "$tmp/warm.nc" --quiet --threads 1 \
        --set laser.pulse_duration_ns=0.5 --set laser.fluence_J_cm2=5
    rm -rf "$tmp"
    date -u +%FT%TZ > "$stamp"
    echo "numba_warmup: compiled sphablate ($hash) into $cache"
}

if command -v flock > /dev/null; then
    exec 9> "$cache/.warmup.lock"
    flock 9
fi
warm
