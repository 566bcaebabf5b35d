"""tcf-stereo: a simulated stereo-vision depth sensor for tcf (``sensor=stereo``, thesis Sec. 4.2).

The entry module :mod:`tcf_stereo.plugin` registers it; :mod:`tcf_stereo.sensor` builds it;
:mod:`tcf_stereo.calibration` calibrates a rig and reads/writes its files; :mod:`tcf_stereo.rig`
is the true rig geometry; :mod:`tcf_stereo.imaging` the camera model (highlights, saturation,
noise); :mod:`tcf_stereo.config` the parameters; :mod:`tcf_stereo.cli` the ``tcf-calibrate`` app.
"""

from tcf_stereo.config import ChessboardConfig, StereoConfig

__all__ = ["ChessboardConfig", "StereoConfig"]
