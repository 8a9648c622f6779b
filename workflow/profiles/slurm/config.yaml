# Cluster profile (snakemake-executor-plugin-slurm, `pip install -c constraints.txt -e ".[slurm]"`).
# Use: snakemake --workflow-profile workflow/profiles/slurm
# Local runs need no profile: snakemake --cores 2.
executor: slurm
jobs: 100
latency-wait: 60
retries: 1
printshellcmds: true
default-resources:
  slurm_partition: "compute"   # set to your cluster's partition
  mem_mb: 1000
  runtime: 10                  # minutes
  cpus_per_task: 1
set-resources:
  convergence:
    mem_mb: 4000
    runtime: 60
  robustness:
    mem_mb: 4000
    runtime: 60
