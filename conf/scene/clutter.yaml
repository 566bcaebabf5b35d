# A seeded, thesis-like clutter of 6 objects (tcf.scenes.clutter): boxes 3-7 cm wide and up
# to 15 cm long, some cylinders, touching clusters and stacked pairs, inside the robot's
# comfortable reach (scene.clutter.region_min/region_max). Change the scene with seed=<int>
# or scene.num_objects=<n>.
defaults: [base, _self_]

name: clutter
generator: clutter
num_objects: 6
