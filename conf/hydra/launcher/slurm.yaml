# Hydra's submitit Slurm launcher with what benchmr's resumable runs allow: a job cut at its time limit is
# requeued (Slurm's USR2 comes signal_delay_s before the limit; the requeued job skips the runs it recorded).
# Use: benchmr -m ... hydra/launcher=slurm hydra.launcher.partition=... (every submitit_slurm option applies).
defaults:
  - submitit_slurm

max_num_timeout: 3     # requeues of a job that reached its time limit (submitit's default 0: none)
signal_delay_s: 120    # s before the time limit at which Slurm signals the job (USR2) to requeue itself
