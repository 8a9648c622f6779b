# Cluster profile for snakemake-executor-plugin-slurm (README.md, "On a Slurm cluster").
# Install: pip install -c constraints.txt -e ".[study,slurm]"
# Use:     snakemake --workflow-profile workflow/profiles/slurm
# Local runs need no profile: snakemake --cores 2.
#
# No partition or account is set here: jobs go to the cluster's default partition with your
# default account. Set them for your cluster with slurm_partition / slurm_account under
# default-resources below, or on the command line (--default-resources replaces this whole
# block and --set-resources the set-resources block, so repeat their entries; see README.md).
# The jobs need the clone and its .venv on a filesystem shared with the compute nodes.
executor: slurm
jobs: 100
latency-wait: 60          # s to wait for outputs to appear on the shared filesystem
printshellcmds: true

# Job status by squeue: answers with and without Slurm accounting (sacct fails when
# AccountingStorageType is accounting_storage/none, and the run then never ends). squeue lists
# finished jobs for MinJobAge (Slurm's default 300 s), far longer than the check interval.
slurm-status-command: squeue
# The jobs take seconds: first check 5 s after a submission (plugin default 40 s); the interval
# grows by 10 s per check with nothing finished (at most 180 s) and drops back when one does.
slurm-init-seconds-before-status-checks: 5

default-resources:
  mem_mb: 1000
  runtime: 10                  # minutes; CPUs per job = the rule's threads
set-resources:
  convergence:
    mem_mb: 4000
    runtime: 60
  robustness:
    mem_mb: 4000
    runtime: 60
