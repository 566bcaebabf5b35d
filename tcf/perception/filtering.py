"""Statistical outlier removal (thesis Sec. 4.3, step 1; PCL ``StatisticalOutlierRemoval``).

For every point the mean distance to its ``mean_k`` nearest neighbours is computed; points
whose mean distance is above ``mean + std_ratio * std`` (statistics over the filtered set)
are outliers. open3d's ``remove_statistical_outlier`` does the work; this wrapper takes and
returns plain arrays and tolerates NaN/inf points, which open3d cannot take.
"""

from __future__ import annotations

import numpy as np


def statistical_outlier_mask(points: np.ndarray, mean_k: int = 10, std_ratio: float = 1.0) -> np.ndarray:
    """(N,) bool over the input rows: True for the points kept.

    Args:
        points: (N, 3) coordinates (m, any frame); NaN/inf rows are allowed.
        mean_k: neighbours per point (the point itself excluded).
        std_ratio: multiple of the standard deviation above the mean that is still kept.

    Non-finite rows are dropped before open3d sees the cloud and reported as not kept. With
    ``mean_k`` or fewer finite points there are no statistics to speak of: all finite points
    are kept.
    """
    import open3d as o3d

    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    finite = np.isfinite(pts).all(axis=1)
    index = np.flatnonzero(finite)  # open3d's result indexes this subset
    keep = np.zeros(len(pts), dtype=bool)
    if len(index) <= mean_k:
        keep[index] = True
        return keep
    cloud = o3d.geometry.PointCloud(o3d.utility.Vector3dVector(np.ascontiguousarray(pts[index])))
    _, kept = cloud.remove_statistical_outlier(nb_neighbors=int(mean_k), std_ratio=float(std_ratio))
    keep[index[np.asarray(kept, dtype=np.int64)]] = True
    return keep
