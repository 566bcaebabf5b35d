"""Statistical outlier removal (thesis Sec. 4.3, step 1; PCL ``StatisticalOutlierRemoval``).

For every point the mean distance to its ``mean_k`` nearest neighbours is computed; points
whose mean distance is above ``mean + std_ratio * std`` (statistics over the filtered set)
are outliers. The statistic is open3d's ``remove_statistical_outlier``'s, computed on scipy's
k-d tree so that perception imports no open3d (2 s of a cold first call on the shared machine):
the ``mean_k`` neighbours count the point itself, the std has Bessel's correction, a point is
kept when its mean distance is positive and strictly below the threshold. The kept set is
open3d's (0 of 49k prism points differ on the 8-object bench frames); the tree and query cost
~26 ms of CPU on 16k points. NaN/inf points are allowed.
"""

from __future__ import annotations

import numpy as np


def statistical_outlier_mask(points: np.ndarray, mean_k: int = 10, std_ratio: float = 1.0) -> np.ndarray:
    """(N,) bool over the input rows: True for the points kept.

    Args:
        points: (N, 3) coordinates (m, any frame); NaN/inf rows are allowed.
        mean_k: neighbours per point, the point itself included (open3d's ``nb_neighbors``).
        std_ratio: multiple of the standard deviation above the mean that is still kept.

    Non-finite rows are dropped before the search and reported as not kept. With
    ``mean_k`` or fewer finite points there are no statistics to speak of: all finite points
    are kept.
    """
    from scipy.spatial import cKDTree

    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    finite = np.isfinite(pts[:, 0]) & np.isfinite(pts[:, 1]) & np.isfinite(pts[:, 2])  # per column: axis-1 reductions of (N, 3) are slow
    index = np.flatnonzero(finite)
    keep = np.zeros(len(pts), dtype=bool)
    if len(index) <= mean_k:
        keep[index] = True
        return keep
    q = np.ascontiguousarray(pts[index])
    # Sliding-midpoint splits (balanced_tree=False): the same exact distances, and on the bench frames' 15-18k
    # prism points build + query 30 -> 26 ms CPU (median splits cost more to build and search these surfaces).
    dist, _ = cKDTree(q, balanced_tree=False).query(q, k=int(mean_k))
    mean = dist.mean(axis=1) if dist.ndim == 2 else dist
    valid = mean > 0.0
    if valid.sum() < 2:
        keep[index[valid]] = True
        return keep
    centre = mean[valid].mean()
    std = np.sqrt(((mean[valid] - centre) ** 2).sum() / (valid.sum() - 1))
    keep[index[valid & (mean < centre + float(std_ratio) * std)]] = True
    return keep
