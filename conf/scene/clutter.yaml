# A seeded, thesis-like clutter of 6 objects (tcf.scenes.clutter): boxes 3-6 cm wide (what the
# 7 cm gripper takes; the thesis's 3-7 cm: scene.clutter.width_range=[0.03,0.07]) and up
# to 15 cm long, some cylinders, touching clusters and stacked pairs, inside the robot's
# comfortable reach (scene.clutter.region_min/region_max). Change the scene with seed=<int>
# or scene.num_objects=<n>.
defaults: [base, _self_]

name: clutter
generator: clutter
num_objects: 6
