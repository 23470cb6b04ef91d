# A SLURM cluster through snakemake-executor-plugin-slurm (installed by `make env`):
#   .venv/bin/snakemake --profile profiles/slurm results/bigrid/summary.parquet
# Set your partition/account below or with --default-resources slurm_partition=... .
executor: slurm
jobs: 200                       # jobs queued or running at once
latency-wait: 60                # shared file systems show outputs late
rerun-incomplete: true
retries: 1
max-jobs-per-timespan: "50/1s"
config:
  - chunk_size=250000           # fewer, longer jobs: a cluster job start costs seconds
default-resources:
  mem_mb: 2000
  runtime: 30                   # minutes
  cpus_per_task: 1
set-resources:
  solve_chunk:
    mem_mb: 3000                # 250,000 cases of summaries
    runtime: 60
    cpus_per_task: 1
  merge_chunks:
    mem_mb: 4000
    runtime: 20
  solve_profiles:
    mem_mb: 2000
    runtime: 30
  figures:                      # every figure in one job
    mem_mb: 1500
    runtime: 10
  report:
    mem_mb: 2000
    runtime: 15
