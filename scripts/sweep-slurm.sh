#!/usr/bin/env bash
# The full-model uncertainty study (src/paper/monte_carlo/) on a Slurm cluster: one
# shard per array task, then the merge as a dependent job.
#
#   scripts/sweep-slurm.sh Epimetheus 2000 32 sweeps/epimetheus
#
# submits a job array of 32 tasks (#SBATCH --array=0-31), task i running
#   report sweep --body Epimetheus --samples 2000 --shard i/32 --out sweeps/epimetheus
# and, once all tasks have ended successfully, `report sweep --merge sweeps/epimetheus`, which
# checks that every sample 0..1999 is there exactly once (naming the missing ones) and writes
# Epimetheus-statistics.json. A task that was killed (time limit, pre-emption) is simply
# resubmitted: it keeps the samples already on disk and computes the rest.
#
# Build first (cargo build --release) on a node that shares the file system. This
# script first computes the ephemeris and the orbital summary into the cache (CACHE below), so
# that every task only reads them. Set SBATCH options (account, partition, time) with the
# usual environment variables or edit the header lines written below.
set -euo pipefail
body=${1:?usage: sweep-slurm.sh BODY SAMPLES SHARDS OUT_DIR}
samples=${2:?usage: sweep-slurm.sh BODY SAMPLES SHARDS OUT_DIR}
shards=${3:?usage: sweep-slurm.sh BODY SAMPLES SHARDS OUT_DIR}
out=${4:?usage: sweep-slurm.sh BODY SAMPLES SHARDS OUT_DIR}
root=$(cd "$(dirname "$0")/.." && pwd)
report="$root/target/release/report"
cache=${CACHE:-$root/.cache}
test -x "$report" || { echo "build first: cargo build --release (no $report)" >&2; exit 2; }
mkdir -p "$out/logs"
# Compute the shared inputs once, before the array starts: the report's orbital-motion stages
# (the ephemeris and the orbital summary) into the cache; its pages in $out/.warm are not used.
"$report" --cache "$cache" --only orbital-motion --no-pdf --out "$out/.warm" >/dev/null

array_job=$(sbatch --parsable <<SLURM
#!/usr/bin/env bash
#SBATCH --job-name=je-sweep-$body
#SBATCH --array=0-$((shards - 1))
#SBATCH --cpus-per-task=${CPUS_PER_TASK:-4}
#SBATCH --output=$out/logs/shard-%a.log
cd "$root"
exec "$report" --cache "$cache" sweep --body "$body" --samples "$samples" \
    --shard "\$SLURM_ARRAY_TASK_ID/$shards" --out "$out" --threads "\${SLURM_CPUS_PER_TASK:-1}" --quiet
SLURM
)
sbatch --dependency="afterok:$array_job" --job-name="je-merge-$body" --output="$out/logs/merge.log" \
    --wrap="cd '$root' && '$report' sweep --merge '$out'"
echo "submitted array $array_job ($shards shards of $samples samples of $body) and its merge"
