"""Example third-party tcf action kind: ``nudge``, a short push (1 cm by default) along dir1..dir4.

Registered by :mod:`tcf_example_nudge.plugin` (entry point ``nudge`` of the ``tcf`` group);
the kind itself is :mod:`tcf_example_nudge.nudge`. A run uses it with
``tcf actions=[grasp,push,nudge]``.
"""
