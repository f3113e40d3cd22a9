#!/usr/bin/env bash
# Run one benchmark on an earlier revision and on the working tree, back to back in one invocation (the machines
# are shared and noisy: compare the two tables of the same run, never tables of different runs).
#
#   benchmarks/before_after.sh 907c874 bench_env_throughput.py --steps 3000 --repeats 3
#
# Both runs use the working tree's benchmark script (one measurement method); the earlier revision's
# humanoid_push_envs, from a temporary git worktree, is put first on PYTHONPATH for the "before" run (the
# controllers and agents, installed from the working tree, are the current ones).
set -euo pipefail
rev=$1; script=$2; shift 2
root=$(cd "$(dirname "$0")/.." && pwd)
py=${PYTHON:-$root/.venv/bin/python}
wt=$(mktemp -d)/before
git -C "$root" worktree add -q --detach "$wt" "$rev"
trap 'git -C "$root" worktree remove --force "$wt"' EXIT
echo "## before: $rev"
(cd "$root/benchmarks" && PYTHONPATH="$wt" "$py" "$script" "$@")
echo "## after: $(git -C "$root" rev-parse --short HEAD)$(git -C "$root" diff --quiet || echo ' + uncommitted changes')"
(cd "$root/benchmarks" && "$py" "$script" "$@")
