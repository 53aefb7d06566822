"""meshcat animation clips: per-frame node placements as three.js keyframe tracks.

meshcat's ``set_animation`` command carries, per scene node, a three.js ``AnimationClip``
whose keys are at integer frame numbers ``k`` and whose ``fps`` scales them to seconds:
key ``k`` plays at ``k / fps``. mmplan puts frame ``k`` at sample ``k stride``, so with
``fps = 1 / (stride dt)`` the animation runs in real time. Positions are ``vector3``
tracks [m], orientations ``quaternion`` tracks in three.js order ``(x, y, z, w)``, made
sign-continuous so that interpolation between frames takes the short way.
"""

from __future__ import annotations

import numpy as np


def quaternions_xyzw(rotations: np.ndarray) -> np.ndarray:
    """Unit quaternions ``(x, y, z, w)`` of rotation matrices (F, 3, 3) -> (F, 4), with
    consecutive quaternions in the same hemisphere (``q_k . q_{k-1} >= 0``)."""
    R = np.asarray(rotations, dtype=float)
    trace = R[:, 0, 0] + R[:, 1, 1] + R[:, 2, 2]
    # Shepperd's method: pick the largest of 4 w^2, 4 x^2, 4 y^2, 4 z^2 for stability.
    cand = np.stack([trace, R[:, 0, 0], R[:, 1, 1], R[:, 2, 2]], axis=1)
    choice = np.argmax(cand, axis=1)
    q = np.empty((R.shape[0], 4))
    for k, (i, Rk) in enumerate(zip(choice, R, strict=True)):
        if i == 0:
            s = 2.0 * np.sqrt(max(1.0 + trace[k], 1e-300))
            w = 0.25 * s
            x = (Rk[2, 1] - Rk[1, 2]) / s
            y = (Rk[0, 2] - Rk[2, 0]) / s
            z = (Rk[1, 0] - Rk[0, 1]) / s
        elif i == 1:
            s = 2.0 * np.sqrt(max(1.0 + Rk[0, 0] - Rk[1, 1] - Rk[2, 2], 1e-300))
            w = (Rk[2, 1] - Rk[1, 2]) / s
            x = 0.25 * s
            y = (Rk[0, 1] + Rk[1, 0]) / s
            z = (Rk[0, 2] + Rk[2, 0]) / s
        elif i == 2:
            s = 2.0 * np.sqrt(max(1.0 + Rk[1, 1] - Rk[0, 0] - Rk[2, 2], 1e-300))
            w = (Rk[0, 2] - Rk[2, 0]) / s
            x = (Rk[0, 1] + Rk[1, 0]) / s
            y = 0.25 * s
            z = (Rk[1, 2] + Rk[2, 1]) / s
        else:
            s = 2.0 * np.sqrt(max(1.0 + Rk[2, 2] - Rk[0, 0] - Rk[1, 1], 1e-300))
            w = (Rk[1, 0] - Rk[0, 1]) / s
            x = (Rk[0, 2] + Rk[2, 0]) / s
            y = (Rk[1, 2] + Rk[2, 1]) / s
            z = 0.25 * s
        q[k] = (x, y, z, w)
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    for k in range(1, len(q)):
        if q[k] @ q[k - 1] < 0:
            q[k] = -q[k]
    return q


def track(name: str, jstype: str, values: np.ndarray) -> dict:
    """A three.js keyframe track ``.name`` with key ``k`` at frame ``k`` (values (F, d))."""
    return {
        "name": "." + name,
        "type": jstype,
        "keys": [{"time": k, "value": [float(x) for x in v]} for k, v in enumerate(values)],
    }


def placement_clip(transforms: np.ndarray, fps: float, extra: list[dict] | None = None) -> dict:
    """Clip of a node moving through placements (F, 4, 4): position + quaternion tracks,
    plus ``extra`` tracks (e.g. a ``scale``)."""
    T = np.asarray(transforms, dtype=float)
    tracks = [
        track("position", "vector3", T[:, :3, 3]),
        track("quaternion", "quaternion", quaternions_xyzw(T[:, :3, :3])),
    ]
    return {"fps": float(fps), "name": "default", "tracks": tracks + list(extra or [])}


def position_clip(positions: np.ndarray, fps: float) -> dict:
    """Clip of a node translating through positions (F, 3) [m]."""
    return {
        "fps": float(fps),
        "name": "default",
        "tracks": [track("position", "vector3", np.asarray(positions, dtype=float))],
    }
