# tcf-perceive: the main config (conf/config.yaml) plus `input` and `output_dir`.
# `tcf-perceive input=FILE` is shorthand for `input.file=FILE`.
defaults:
  - config
  - override schema: perceive
  - _self_

hydra:
  job:
    name: tcf-perceive
  # `tcf-perceive --help` (tcf/cli/help.py fills in the groups and the plugins installed here)
  help:
    template: |-
      tcf-perceive: perception and state generation of one point cloud, no robot motion. It reads a
      cloud file or an RGB-D pair, or captures the configured scene with the configured sensor, fits
      the table, segments the objects, models them as boxes and computes the symbolic state. The
      output folder gets perception.json, labels.npy, segmented.ply, objects.png, overlay.png and
      state.json (what tcf-plan reads); the last stdout line is a JSON summary.

      Usage: tcf-perceive [input=FILE] [output_dir=DIR] [GROUP=NAME ...] [KEY=VALUE ...]

      Groups (GROUP=NAME, * the default; `tcf-plugins` shows where each backend comes from):
      ${tcf.help_groups:segmenter,collision,perception,rules}
      Without input, a capture of:
      ${tcf.help_groups:scene,sensor,robot}

      Keys: input=FILE (.pcd .ply .xyz .npz), input.frame=world|camera, input.extrinsics=4x4.txt,
      input.depth=FILE input.intrinsics=FILE [input.color=FILE] (an RGB-D pair), input.scale=0.001
      (millimetres), input.crop=[xmin,ymin,zmin,xmax,ymax,zmax], output_dir=DIR, seed=N.

      Examples:
        tcf-perceive output_dir=out                         # a capture of the default scene, into out/
        tcf-perceive scene=clutter scene.num_objects=4 seed=1 segmenter=euclidean
        tcf-perceive input=out/segmented.ply output_dir=out2  # a cloud file in the world frame
        tcf-plan state=out/state.json                       # plan the state it wrote
        tcf-perceive --cfg job input=scan.pcd input.frame=camera perception=real  # a real scan's config

      More: `tcf-perceive --cfg job` prints every key, `--version` the versions; docs/perception.md
      (frames, units, RGB-D pairs, the table checks), docs/configuration.md.
