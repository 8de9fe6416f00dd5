#!/usr/bin/env bash
# Peer benchmark: trustcov's power diagram + neighbor edges + mass and
# centroid of every cell, against CGAL's 2-D regular triangulation (insertion
# only), Qhull's convex hull of the lifted points (scipy) and voro++'s radical
# tessellation (where it can be installed), on the same site files, in the
# same run. A benchmark, not a test: CI does not run it.
#
#   bench/peers/run.sh            # n = 1e3 .. 1e6, uniform and clustered, + `trustcov diagram` memory at 1e6
#   bench/peers/run.sh --quick    # n = 1e3 .. 1e5 only
#   PEER_ROUNDS=1 bench/peers/run.sh   # one process per peer (default 3 for trustcov and CGAL)
#
# Writes bench/peers/results.md (and the raw JSON lines to
# bench/peers/data/results.jsonl). Peers go into bench/peers/.venv (PyPI:
# cgal, numpy, scipy); voro++ from Debian's voro++-dev when apt-get can install it.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
cd "$here"

sizes=(1000 10000 100000 1000000)
if [[ "${1:-}" == "--quick" ]]; then sizes=(1000 10000 100000); fi
# Best of K runs, K large enough that every run is timed in its steady
# state, with the threads awake and the pages mapped (as criterion would):
# on this VM a process's first runs are slow while its memory is mapped
# (trustcov, 1e5 sites, one thread: 0.55, 0.27, then 0.17 s; at 1e6 the
# first run takes 3 s), and five runs at 1e5 were not enough to reach it.
# The peers that are not in the targets (Qhull, voro++) take at most 3 runs
# from 1e5 sites on, where each of their runs takes seconds.
rounds="${PEER_ROUNDS:-3}"   # processes per peer for trustcov and CGAL
repeats_for() { if (( $1 >= 1000000 )); then echo 6; elif (( $1 >= 100000 )); then echo 20; elif (( $1 >= 10000 )); then echo 30; else echo 200; fi; }
slow_repeats_for() { if (( $1 >= 100000 )); then echo 3; else repeats_for "$1"; fi; }

# --- peers -------------------------------------------------------------
if ! .venv/bin/python -c "import CGAL.CGAL_Triangulation_2, scipy.spatial, numpy" 2>/dev/null; then
  echo "== installing the Python peers into bench/peers/.venv"
  python3 -m venv .venv
  .venv/bin/pip install -q cgal numpy scipy matplotlib
fi
mkdir -p data
voro=""
if [[ ! -f /usr/include/voro++/voro++.hh ]] && command -v apt-get >/dev/null && [[ $(id -u) == 0 ]]; then
  echo "== installing voro++-dev (Debian)"
  DEBIAN_FRONTEND=noninteractive apt-get install -y -q voro++-dev >/dev/null 2>&1 || true
fi
if [[ -f /usr/include/voro++/voro++.hh ]] && g++ -O2 -o data/voro_peer voro_peer.cc -lvoro++; then
  voro=data/voro_peer
else
  echo "NOTE: voro++ is not available here (no voro++-dev); its rows are skipped."
fi

echo "== building trustcov-peer (release)"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$root/target}"
cargo build --release -q --manifest-path trustcov-peer/Cargo.toml
peer="$CARGO_TARGET_DIR/release/trustcov-peer"

# --- the runs ----------------------------------------------------------
out=data/results.jsonl
: > "$out"
for dist in uniform clustered; do
  for n in "${sizes[@]}"; do
    k=$(repeats_for "$n")
    "$peer" sites data "$n" "$dist"
    bin="data/${dist}_${n}.bin"
    echo "== $dist n=$n (best of $k)"
    # One process per peer, run one after the other on the same file.
    run() { local label=$1; shift; "$@" | python3 -c "import json,sys; r=json.loads(sys.stdin.read()); r['dist']='$dist'; r['label']='$label'; print(json.dumps(r))" >> "$out"; tail -1 "$out" | cut -c1-160; }
    # trustcov and CGAL, whose ratio the targets are: $rounds processes each,
    # interleaved (a process's speed on this VM varies by up to 20% from one
    # process to the next; table.py keeps the best of each).
    for _ in $(seq "$rounds"); do
      run trustcov "$peer" time "$bin" "$k"
      RAYON_NUM_THREADS=1 run trustcov-1t "$peer" time "$bin" "$k"
      run cgal .venv/bin/python peers.py cgal "$bin" "$k"
    done
    ks=$(slow_repeats_for "$n")
    run qhull .venv/bin/python peers.py qhull "$bin" "$ks"
    if [[ -n "$voro" ]]; then run voro++ "$voro" "$bin" "$ks"; fi
  done
done

# --- `trustcov diagram` of 1e6 sites: wall time and peak memory ----------
cli_note=""
if [[ " ${sizes[*]} " == *" 1000000 "* ]]; then
  echo "== trustcov diagram, 1e6 uniform sites"
  cargo build --release -q --manifest-path "$root/Cargo.toml" -p trustcov-cli
  /usr/bin/time -v "$CARGO_TARGET_DIR/release/trustcov" diagram data/uniform_1000000.csv \
    --box 0,0,1,1 --out data/diagram_1e6.json 2> data/cli_time.txt
  cli_note=$(python3 - <<'PY'
import re
t = open("data/cli_time.txt").read()
rss = int(re.search(r"Maximum resident set size \(kbytes\): (\d+)", t).group(1)) / 1024 ** 2
wall = re.search(r"Elapsed \(wall clock\) time \(h:mm:ss or m:ss\): (\S+)", t).group(1)
print(f"`trustcov diagram data/uniform_1000000.csv --box 0,0,1,1 --out FILE` (1e6 sites, CSV in, JSON out): peak memory {rss:.2f} GiB, wall {wall}.")
PY
)
  rm -f data/diagram_1e6.json
fi

python3 table.py "$out" "$cli_note" > results.md
cat results.md
