#!/usr/bin/env bash
# The inversion of the observed librations (src/inversion/, src/paper/inversion.rs) on a Slurm cluster: one shard of
# the body's grid of forward runs per array task, then the merge as a dependent job.
#
#   scripts/invert-slurm.sh Epimetheus 5000 5000 1 32 inversions/epi    # 10,000 runs
#
# arguments: BODY, nodes over the broad prior, nodes over the shape-model prior, nuisance draws
# per node (Janus; Epimetheus draws nothing), SHARDS, OUT_DIR. Task i runs
#   report invert --body BODY --nodes B S --draws M --shard i/SHARDS --out OUT_DIR
# and, once all tasks have ended, `report invert --merge OUT_DIR` checks that every unit is
# there exactly once and prints the posteriors. Each unit depends on (seed, body, unit) only, so
# a task's time is its share of the units: the wall time falls as 1/SHARDS. A killed task is
# resubmitted as it is: it keeps its units on disk and computes the rest.
set -euo pipefail
usage="usage: invert-slurm.sh BODY BROAD_NODES SHAPE_NODES DRAWS SHARDS OUT_DIR"
body=${1:?$usage}; broad=${2:?$usage}; shape=${3:?$usage}; draws=${4:?$usage}; shards=${5:?$usage}; out=${6:?$usage}
root=$(cd "$(dirname "$0")/.." && pwd)
report="$root/target/release/report"
cache=${CACHE:-$root/.cache}
test -x "$report" || { echo "build first: cargo build --release (no $report)" >&2; exit 2; }
mkdir -p "$out/logs"
# The ephemeris and the orbital summary into the cache once, before the array starts (the report's
# orbital-motion stages; its pages in $out/.warm are not used).
"$report" --cache "$cache" --only orbital-motion --no-pdf --out "$out/.warm" >/dev/null

array_job=$(sbatch --parsable <<SLURM
#!/usr/bin/env bash
#SBATCH --job-name=je-invert-$body
#SBATCH --array=0-$((shards - 1))
#SBATCH --cpus-per-task=${CPUS_PER_TASK:-4}
#SBATCH --output=$out/logs/shard-%a.log
cd "$root"
exec "$report" --cache "$cache" invert --body "$body" --nodes "$broad" "$shape" --draws "$draws" \
    --shard "\$SLURM_ARRAY_TASK_ID/$shards" --out "$out" --threads "\${SLURM_CPUS_PER_TASK:-1}"
SLURM
)
sbatch --dependency="afterok:$array_job" --job-name="je-invert-merge-$body" --output="$out/logs/merge.log" \
    --wrap="cd '$root' && '$report' --cache '$cache' invert --merge '$out'"
echo "submitted array $array_job ($shards shards of the $body grid) and its merge"
