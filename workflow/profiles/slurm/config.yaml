# Snakemake profile: run workflow/Snakefile on a Slurm cluster through the Snakemake Slurm
# executor plugin (docs/cluster.md). Needs, on the submit host:
#   pip install snakemake==9.27.1 snakemake-executor-plugin-slurm==2.8.0
# and gnathos on every node (config key `gnathos`: a path on a shared file system, or a name
# on PATH). From the repository root:
#   snakemake --workflow-profile workflow/profiles/slurm --config study=cohort/study.toml out=cohort-run
# Resume after failures or a lost submit host: run the same command again; finished part
# files are kept, jobs that were running are redone (rerun-incomplete).
executor: slurm
# Jobs queued or running at once (one core each by default: `threads` in workflow/config.yaml).
jobs: 100
# Per-job resources; the rules set mem_mb and runtime (minutes) of their own. Site settings:
# uncomment and fill in, or pass --default-resources slurm_account=... slurm_partition=...
default-resources:
  # slurm_account: "my_account"
  # slurm_partition: "compute"
  mem_mb: 2000
  runtime: 60
# A job that failed (node lost, preempted) is submitted again once before the run gives up on it.
retries: 1
# Go on with independent jobs when one fails; the merge waits for every part.
keep-going: true
# Redo jobs whose outputs a killed run left marked incomplete.
rerun-incomplete: true
# Shared file systems show a finished job's file late: wait up to this many seconds for it.
latency-wait: 60
printshellcmds: true
