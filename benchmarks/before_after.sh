#!/usr/bin/env bash
# Run one benchmark on an earlier revision and on the working tree, back to back in one invocation (the machines
# are shared and noisy: compare the two tables of the same run, never tables of different runs).
#
#   benchmarks/before_after.sh 907c874 bench_env_throughput.py --steps 3000 --repeats 3
#   ROUNDS=3 benchmarks/before_after.sh ca44930 bench_walking.py --ticks 4000   # before, after, before, ... 3 times
#
# ROUNDS=k alternates the two k times (default 1): on a machine whose speed drifts between runs, compare each
# round's ratios (tick / env step of the same run), not the microseconds of different rounds.
# Both runs use the working tree's benchmark script (one measurement method); the earlier revision's packages
# (humanoid_push_envs, and baselines/ and agents/ under their import names hpe_baselines and hpe_agents), from a
# temporary git worktree, are put first on PYTHONPATH for the "before" run.
set -euo pipefail
rev=$1; script=$2; shift 2
root=$(cd "$(dirname "$0")/.." && pwd)
py=${PYTHON:-$root/.venv/bin/python}
tmp=$(mktemp -d)
wt=$tmp/before
git -C "$root" worktree add -q --detach "$wt" "$rev"
trap 'git -C "$root" worktree remove --force "$wt"; rm -rf "$tmp"' EXIT
mkdir "$tmp/path"
ln -s "$wt/humanoid_push_envs" "$tmp/path/humanoid_push_envs"
ln -s "$wt/baselines" "$tmp/path/hpe_baselines"
ln -s "$wt/agents" "$tmp/path/hpe_agents"
after="$(git -C "$root" rev-parse --short HEAD)$(git -C "$root" diff --quiet || echo ' + uncommitted changes')"
for round in $(seq "${ROUNDS:-1}"); do
  echo "## before: $rev (round $round)"
  (cd "$root/benchmarks" && PYTHONPATH="$tmp/path" "$py" "$script" "$@")
  echo "## after: $after (round $round)"
  (cd "$root/benchmarks" && "$py" "$script" "$@")
done
