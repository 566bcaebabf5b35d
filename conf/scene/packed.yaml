# Seeded packed blocks (tcf.scenes.packed): rows, grids and rings of touching 4-6 cm blocks,
# some stacked; every ground block touches a neighbour. Change it with seed=<int> or
# scene.num_objects=<n>; layouts with scene.packed.layouts=[row,grid].
defaults: [base, _self_]

name: packed
generator: packed
num_objects: 6
