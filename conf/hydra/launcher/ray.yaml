# hydra/launcher=ray for tcf's apps: hydra-ray-launcher's own `ray` preset (same launcher, same
# keys), with one fix. The launcher sets ray.init.object_store_memory to 75 MiB for the Ray it
# starts on this machine, and a running cluster refuses that ("When connecting to an existing
# cluster, object_store_memory must not be provided"); here it is left out when
# ray.init.address is given:
#   tcf-bench -m ... hydra/launcher=ray +hydra.launcher.ray.init.num_cpus=2          # a local Ray
#   tcf-bench -m ... hydra/launcher=ray hydra.launcher.ray.init.address=HEAD:6379    # a running cluster
# Hydra merges this file onto the plugin's schema of the same name (its keys are validated).
# Any ray.init / ray.remote argument is one override: +hydra.launcher.ray.remote.scheduling_strategy=SPREAD
# (one job per node first), +hydra.launcher.ray.remote.num_cpus=2 (CPUs per job).
_target_: hydra_plugins.hydra_ray_launcher.ray_launcher.RayLauncher
ray:
  init:
    address: null
    object_store_memory: ${tcf.unless:${.address},78643200}
  remote: {}
