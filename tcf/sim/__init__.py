"""The simulated Panda, engine-free: what every simulator backend shares.

- :mod:`tcf.sim.panda`: the Franka Panda's joint, link and pad names, its home pose and
  torque limits, its URDF, and the tool frame and gripper measured from its hulls.
- :mod:`tcf.sim.config`: :class:`~tcf.sim.config.SimRobotConfig`, the parameters every
  simulated Panda backend reads (a backend's config extends it with its engine's keys).
- :mod:`tcf.sim.base`: :class:`~tcf.sim.base.SimulatedRobot`, a
  :class:`tcf.interfaces.robot.RobotBackend` that holds everything but the engine calls:
  the order in which the world and the scene are built, the scene's checks, the arm's
  measurement, the home pose, trajectory following, the gripper's settle loop, fallen
  objects, the bookkeeping of bodies, names and materials, the life cycle.

A new simulator subclasses ``SimulatedRobot`` and writes only its engine calls (the hooks
listed in that class's docstring). Nothing here imports an engine: pybullet, sapien and
pybullet_data are imported by the plugins, or inside the function that needs them.
"""
