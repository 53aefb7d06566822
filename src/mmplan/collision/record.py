"""What a run records of collision avoidance: the distances of the pairs checked, the
rows in force and binding, and the events (:attr:`mmplan.result.Result.collision`)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class CollisionRecord:
    """Collision avoidance over the ``N`` samples of a run.

    Attributes:
        pairs: Labels of the pairs checked, ``"link_a -- link_b"`` or ``"obstacle -- link"``.
        distances: (N, P) signed distance of each pair [m]; nan where beyond the
            detection distance.
        active: (N,) number of collision rows in force at each sample.
        binding: (N,) number of them active at the QP solution.
        events: ``{"t", "kind", "pair", "detail"}`` dicts, ``kind`` one of
            ``entering_too_fast`` and ``task_relaxed``.
        security_distance: ``d_s`` to obstacles [m].
        self_security_distance: ``d_s`` between the robot's own links [m].
        detection_distance: Pairs closer than this get a row [m].
    """

    pairs: tuple[str, ...]
    distances: np.ndarray
    active: np.ndarray
    binding: np.ndarray
    events: list[dict] = field(default_factory=list)
    security_distance: float = 0.02
    self_security_distance: float = 0.01
    detection_distance: float = 0.15
