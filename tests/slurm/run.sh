#!/usr/bin/env bash
# The Slurm profile on a real Slurm (run by .ci/run; needs root, apt and the repository's .venv).
# Starts a single-node Slurm with ../shared/tools/local-slurm.sh (next to the clone; override
# with LOCAL_SLURM=path; ACCOUNTING=1 adds slurmdbd; SLURM_ARGS adds options to the Slurm run),
# runs the small grid tests/slurm/small.yaml once locally and once through
# `--workflow-profile workflow/profiles/slurm`, each in its own copy of the tracked files,
# checks that the rules ran as Slurm jobs and that the results equal the local run's
# (fit_seconds aside; tests/slurm/check_slurm_run.py), and stops Slurm again.
set -euo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
LOCAL_SLURM=${LOCAL_SLURM:-$REPO/../shared/tools/local-slurm.sh}
SLURM_TIMEOUT=${SLURM_TIMEOUT:-300}   # s; a run whose status checks never answer would hang
SLURM_ARGS=${SLURM_ARGS:-}            # extra Slurm-run options: --slurm-status-command sacct
cd "$REPO"
[ -x .venv/bin/python ] || { echo "slurm test: no .venv in $REPO (run the README's set-up first)" >&2; exit 1; }
[ -f "$LOCAL_SLURM" ] || { echo "slurm test: $LOCAL_SLURM not found" >&2; exit 1; }

work=$(mktemp -d "${TMPDIR:-/tmp}/quatspline-slurm.XXXXXX")
started=0
finish() {
  local rc=$?
  [ "$started" = 1 ] && { bash "$LOCAL_SLURM" down || rc=1; }
  if [ "$rc" = 0 ]; then rm -rf "$work"; else echo "slurm test failed; its files are in $work" >&2; fi
  exit "$rc"
}
trap finish EXIT
trap 'exit 130' INT
trap 'exit 143' TERM   # so that Slurm is stopped on these too

# The README's cluster install line, into the existing venv.
. .venv/bin/activate
pip install -q -c constraints.txt -e ".[study,slurm]"

t0=$(date +%s)
started=1
if ! bash "$LOCAL_SLURM" up > "$work/slurm-up.log" 2>&1; then
  tail -n 30 "$work/slurm-up.log" >&2
  if grep -q '^E: ' "$work/slurm-up.log" || ! command -v sbatch > /dev/null \
     || ! command -v slurmctld > /dev/null; then
    echo "slurm test: apt-get could not install the Slurm packages (slurm-wlm, munge);" \
         "the Slurm profile is untested" >&2
  else
    echo "slurm test: the single-node Slurm did not start (log above)" >&2
  fi
  exit 1
fi
t1=$(date +%s)

for d in local slurm; do
  mkdir "$work/$d"
  git ls-files -z | tar --null -T - -cf - | tar -xf - -C "$work/$d"
done
grid="$REPO/tests/slurm/small.yaml"

(cd "$work/local" && snakemake --cores 2 --configfile "$grid" > "$work/local.log" 2>&1) \
  || { tail -n 40 "$work/local.log" >&2; echo "slurm test: the local run failed" >&2; exit 1; }
t2=$(date +%s)

# The profile as shipped; the Slurm logs of successful jobs are kept for the check.
# shellcheck disable=SC2086
if ! (cd "$work/slurm" && timeout -k 10 "$SLURM_TIMEOUT" snakemake \
      --workflow-profile workflow/profiles/slurm --configfile "$grid" \
      --slurm-keep-successful-logs $SLURM_ARGS > "$work/slurm.log" 2>&1); then
  tail -n 40 "$work/slurm.log" >&2
  echo "slurm test: the run through workflow/profiles/slurm failed or did not end" \
       "within $SLURM_TIMEOUT s" >&2
  exit 1
fi
t3=$(date +%s)

python tests/slurm/check_slurm_run.py "$work/slurm.log" "$work/slurm" "$work/local"
echo "slurm test (ACCOUNTING=${ACCOUNTING:-0}${SLURM_ARGS:+, $SLURM_ARGS}): Slurm up $((t1 - t0)) s," \
     "local run $((t2 - t1)) s, Slurm run $((t3 - t2)) s"
