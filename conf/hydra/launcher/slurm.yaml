# hydra/launcher=slurm: Hydra's submitit_slurm launcher (hydra-submitit-launcher) with the
# settings to change for your cluster. One sweep job = one sbatch array task = one episode.
#   tcf-bench -m +experiment=density hydra/launcher=slurm hydra.launcher.partition=cpu
# Every other key of submitit_slurm is one override too (hydra.launcher.qos=..., .account=...,
# .additional_parameters={constraint:skylake}, .setup=["module load python/3.11"]); see
# `tcf-bench -m ... hydra/launcher=slurm --cfg hydra -p hydra.launcher`. The jobs run this
# interpreter (the same venv path on every node) and write into hydra.sweep.dir, which must be
# on a file system the nodes share; `tcf-bench bench=clearing bench.aggregate=DIR` re-aggregates
# if the submitting process was gone before the array finished.
defaults:
  - submitit_slurm
  - _self_

partition: null          # the SLURM partition (null: the cluster's default partition)
timeout_min: 30          # per job: one episode (loop.episode_time_limit is 900 s) plus start-up
cpus_per_task: 1         # one episode per core: what bench=throughput measures (docs/experiments.md)
mem_gb: 2                # an episode's process peaks under 0.6 GB at 3-12 objects, the job's own ~0.1 GB
array_parallelism: 64    # jobs running at the same time (the array's %N)
tasks_per_node: 1
nodes: 1
