#!/usr/bin/env bash
# SPDX-License-Identifier: MIT
# tilth against LIGGGHTS, LAMMPS (and, with --yade, Yade) on the same settle scene, in one
# invocation, alternating engines, several repeats. Installs the peers from Debian when missing
# (sudo only when not root). Not run by CI: a full run takes about an hour.
#
#   examples/benchmark/run_peers.sh [--build DIR] [--repeats R] [--steps N] [--nz NZ]
#                                   [--threads "1 2"] [--models "hm jkr"] [--engine tilth] [--yade]
#
# Prints one RESULT line per run and a table with tilth's ratio to each peer (median over
# repeats of particle-steps per second). The scene: a 36 x 36 x NZ lattice of 1.5 mm spheres
# (NZ = 18: 23,328) falling into a 0.12 m box; see README.md beside this script.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
build="$root/build"; repeats=3; steps=20000; nz=18; thread_list="1 2"; models="hm jkr"; only=""; with_yade=0
while [ $# -gt 0 ]; do
  case "$1" in
    --build) build=$2; shift 2 ;;
    --repeats) repeats=$2; shift 2 ;;
    --steps) steps=$2; shift 2 ;;
    --nz) nz=$2; shift 2 ;;
    --threads) thread_list=$2; shift 2 ;;
    --models) models=$2; shift 2 ;;
    --engine) only=$2; shift 2 ;;
    --yade) with_yade=1; shift ;;
    *) echo "unknown option $1" >&2; exit 2 ;;
  esac
done
# Absolute: each run changes into its own folder.
[ -d "$build" ] && build=$(cd "$build" && pwd)
bench="$build/examples/benchmark/settle_benchmark"
[ -x "$bench" ] || { echo "build tilth first (missing $bench)" >&2; exit 1; }

need=(python3 time)
if [ "$only" != tilth ]; then need+=(liggghts lammps openmpi-bin); [ $with_yade = 1 ] && need+=(yade); fi
missing=()
for p in "${need[@]}"; do dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  as_root=(); [ "$(id -u)" -eq 0 ] || as_root=(sudo)
  "${as_root[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

work=$(mktemp -d /tmp/tilth-bench.XXXXXX)
trap 'rm -rf "$work"' EXIT
python3 "$here/gen_lattice.py" "$work/init.data" 36 36 "$nz" 2>/dev/null
n=$(awk '/ atoms$/{print $1; exit}' "$work/init.data")
results="$work/results.txt"
: > "$results"

# run ENGINE MODEL THREADS: prints a RESULT line and appends it to $results
run() {
  local engine=$1 model=$2 threads=$3 dir="$work/run" loop wall rss coord
  rm -rf "$dir"; mkdir -p "$dir"; cp "$work/init.data" "$dir/"
  cd "$dir"
  local mpi=()
  [ "$threads" -gt 1 ] && mpi=(mpirun -np "$threads" --allow-run-as-root --oversubscribe --bind-to none)
  case "$engine" in
    tilth)
      /usr/bin/time -f "%e %M" -o time.txt "$bench" --data init.data --model "$model" --steps "$steps" --threads "$threads" --final final.txt > log.txt 2>&1
      loop=$(sed -n 's/.* wall_s=\([0-9.e+-]*\).*/\1/p' log.txt) ;;
    liggghts|lammps)
      local deck="$model" exe=lmp
      [ "$engine" = liggghts ] && exe=liggghts && [ "$model" = jkr ] && deck=sjkr
      cp "$here/peers/$engine"/in.* .
      /usr/bin/time -f "%e %M" -o time.txt "${mpi[@]}" "$exe" -in "in.$deck" -var datafile init.data -var steps "$steps" \
        -var final final.txt -log log.txt > screen.txt 2>&1 || { tail -5 screen.txt >&2; return 0; }
      loop=$(awk '/^Loop time/{print $4; exit}' log.txt) ;;
    yade)
      [ "$model" = hm ] || return 0
      PEER_DATA=init.data PEER_STEPS=$steps PEER_FINAL=final.txt \
        /usr/bin/time -f "%e %M" -o time.txt yade -n -x -j"$threads" "$here/peers/yade/bench.py" > log.txt 2>&1 || return 0
      loop=$(awk '/^YADE_LOOP_S/{print $2; exit}' log.txt) ;;
  esac
  read -r wall rss < <(tail -1 time.txt)
  coord=$(python3 "$here/coord.py" final.txt | sed -n 's/.*Z=\([0-9.]*\).*/\1/p')
  local label=$model
  [ "$engine" = liggghts ] && [ "$model" = jkr ] && label=sjkr
  local line
  line=$(awk -v e="$engine" -v m="$label" -v n="$n" -v s="$steps" -v t="$threads" -v l="$loop" -v c="$coord" -v r="$rss" \
    'BEGIN{printf "RESULT engine=%s model=%s particles=%d steps=%d threads=%d wall_s=%.3f particle_steps_per_s=%.4g coordination=%s peak_rss_mb=%.1f", e, m, n, s, t, l, n*s/l, c, r/1024}')
  echo "$line" | tee -a "$results"
  cd "$work"
}

engines="tilth liggghts lammps"; [ $with_yade = 1 ] && engines="$engines yade"
[ -n "$only" ] && engines=$only
for repeat in $(seq 1 "$repeats"); do
  for threads in $thread_list; do
    for model in $models; do
      for engine in $engines; do run "$engine" "$model" "$threads"; done
    done
  done
done

echo
python3 - "$results" <<'PY'
import sys, statistics, collections
runs = collections.defaultdict(list)
info = {}
for line in open(sys.argv[1]):
    kv = dict(item.split("=", 1) for item in line.split()[1:])
    key = (kv["engine"], kv["model"], int(kv["threads"]))
    runs[key].append(float(kv["particle_steps_per_s"]))
    info[key] = kv
print(f"{'engine':9} {'model':6} {'particles':>9} {'steps':>6} {'threads':>7} {'wall_s':>8} {'p-steps/s':>10} {'tilth/this':>10} {'coord':>6} {'rss_mb':>7} runs")
for key in sorted(runs):
    engine, model, threads = key
    median = statistics.median(runs[key])
    ours = [v for (e, m, t), v in runs.items() if e == "tilth" and t == threads and (m == model or (model == "sjkr" and m == "jkr"))]
    ratio = statistics.median(ours[0]) / median if ours and ours[0] else float("nan")
    kv = info[key]
    print(f"{engine:9} {model:6} {kv['particles']:>9} {kv['steps']:>6} {threads:>7} {float(kv['wall_s']):8.1f} {median:10.3g} {ratio:10.2f} {kv['coordination']:>6} {kv['peak_rss_mb']:>7} {len(runs[key])}")
print("\nmodels: hm = Hertz-Mindlin + constant-torque rolling (LAMMPS: sds rolling, its only choice);")
print("jkr = tilth JKR / LAMMPS granular jkr (DMT walls); sjkr = LIGGGHTS' simpler cohesion sjkr, a different model.")
PY
