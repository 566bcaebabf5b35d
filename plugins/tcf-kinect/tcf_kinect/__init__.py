"""tcf-kinect: a simulated Microsoft Kinect v1 depth sensor for tcf (``sensor=kinect``).

The entry module :mod:`tcf_kinect.plugin` registers it; :mod:`tcf_kinect.sensor` builds it;
:mod:`tcf_kinect.noise` is the noise model; :mod:`tcf_kinect.config` its parameters.
"""

from tcf_kinect.config import KinectConfig

__all__ = ["KinectConfig"]
