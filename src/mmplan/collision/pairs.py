"""Which shapes are checked against which: all pairs minus adjacent links, an SRDF's
disabled pairs and an ``ignore`` list.

**Adjacent** (MoveIt Setup Assistant's rule): two links moved by the same Pinocchio joint
(joined through fixed joints: their distance never changes), or by two joints of which
one is the other's parent, where bodies without any shape are bridged (a body with no
geometry connects all its neighbours to each other: the planar root's ``x_link`` and
``y_link``, a bare mount link).

**SRDF**: ``<disable_collisions link1="a" link2="b" [reason="..."]/>`` (the MoveIt
convention). An unknown link name is an error naming it (Pinocchio's
``removeCollisionPairs`` skips it silently). A catalogue arm mounted on a base has its
clashing link names prefixed (``base_link`` -> ``arm_base_link``, :mod:`mmplan.robots.mount`):
``rename`` maps the SRDF's names.

Obstacle pairs: every obstacle with every robot shape (never obstacle with obstacle),
except a ground obstacle (a floor plane, :attr:`mmplan.obstacles.Obstacle.ground`) with the
wheels (``ground_links``): rolling on the floor is no collision.
"""

from __future__ import annotations

import itertools
import os
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

from ..exceptions import CollisionError, did_you_mean
from ..robots.library import robots_dir
from .geometry import CollisionModel

#: Largest SRDF file read [bytes].
MAX_SRDF_BYTES = 16 * 2**20

#: SRDF files of the catalogue robots in example-robot-data (``robots/`` relative).
CATALOGUE_SRDF = {
    "panda": "panda_description/srdf/panda.srdf",
    "ur5": "ur_description/srdf/ur5.srdf",
    "z1": "z1_description/srdf/z1.srdf",
    "xarm7": "xarm_description/srdf/xarm7.srdf",
}


@dataclass(frozen=True)
class DisabledPair:
    """One ``<disable_collisions>`` entry (link names as in the robot model)."""

    link1: str
    link2: str
    reason: str = ""


def body_graph(model, carrying: set[int]) -> dict[int, set[int]]:
    """Neighbours of each Pinocchio joint (body) of ``model`` after bridging the bodies
    that carry no shape: ``{joint: {adjacent joints}}`` over the joints in ``carrying``."""
    edges: dict[int, set[int]] = {j: set() for j in range(model.njoints)}
    for j in range(1, model.njoints):
        parent = model.parents[j]
        edges[j].add(parent)
        edges[parent].add(j)
    for j in range(model.njoints):
        if j in carrying:
            continue
        neighbours = edges.pop(j)
        for a in neighbours:
            edges[a].discard(j)
        for a, b in itertools.combinations(neighbours, 2):
            edges[a].add(b)
            edges[b].add(a)
    return edges


def adjacent_links(collision: CollisionModel) -> set[frozenset[str]]:
    """Pairs of links with shapes that are adjacent (module docstring)."""
    joint_of = {o.link: o.joint for o in collision.objects if not o.obstacle}
    graph = body_graph(collision.robot.model, set(joint_of.values()))
    out = set()
    for a, b in itertools.combinations(sorted(joint_of), 2):
        ja, jb = joint_of[a], joint_of[b]
        if ja == jb or jb in graph.get(ja, ()):
            out.add(frozenset((a, b)))
    return out


def read_srdf(
    path: str | os.PathLike[str], links: Iterable[str], rename: Mapping[str, str] | None = None
) -> list[DisabledPair]:
    """The ``<disable_collisions>`` entries of an SRDF file, names mapped by ``rename``.

    The XML is read strictly (lxml, no entities, no DTD, no network). Raises
    CollisionError naming the file and the unknown link (with the closest name)."""
    from lxml import etree

    path = Path(path)
    if not path.is_file():
        raise CollisionError(f"{path}: SRDF file does not exist")
    if path.stat().st_size > MAX_SRDF_BYTES:
        raise CollisionError(f"{path}: SRDF larger than {MAX_SRDF_BYTES} bytes")
    parser = etree.XMLParser(
        resolve_entities=False, no_network=True, load_dtd=False, huge_tree=False
    )
    try:
        root = etree.parse(str(path), parser).getroot()
    except (etree.XMLSyntaxError, OSError) as exc:
        raise CollisionError(f"{path}: SRDF does not parse: {exc}") from None
    known = list(links)
    names = set(known)
    rename = dict(rename or {})
    out = []
    for element in root.iter("disable_collisions"):
        pair = []
        for key in ("link1", "link2"):
            name = element.get(key)
            if name is None:
                raise CollisionError(
                    f"{path}: line {element.sourceline}: disable_collisions without {key}"
                )
            name = rename.get(name, name)
            if name not in names:
                raise CollisionError(
                    f"{path}: line {element.sourceline}: disable_collisions {key}="
                    f"'{name}': unknown link{did_you_mean(name, known)}"
                )
            pair.append(name)
        out.append(DisabledPair(pair[0], pair[1], element.get("reason", "")))
    return out


def mounted_rename(srdf_links: Iterable[str], links: Sequence[str], prefix: str = "arm_"):
    """``{name: prefix + name}`` for the SRDF names the model has prefixed: the arm's
    links whose names clashed with the base's (an arm's SRDF means its own link)."""
    have = set(links)
    return {n: prefix + n for n in srdf_links if prefix + n in have}


def srdf_link_names(path: str | os.PathLike[str]) -> set[str]:
    """Every link name an SRDF's ``<disable_collisions>`` uses (no check)."""
    from lxml import etree

    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False)
    try:
        root = etree.parse(str(path), parser).getroot()
    except (etree.XMLSyntaxError, OSError) as exc:
        raise CollisionError(f"{path}: SRDF does not parse: {exc}") from None
    return {
        e.get(k) for e in root.iter("disable_collisions") for k in ("link1", "link2") if e.get(k)
    }


def catalogue_srdf(arm: str) -> Path | None:
    """example-robot-data's SRDF of catalogue arm ``arm``, or None."""
    relative = CATALOGUE_SRDF.get(arm)
    if relative is None:
        return None
    path = robots_dir() / relative
    return path if path.is_file() else None


@dataclass(frozen=True)
class PairSelection:
    """The shape pairs kept, as index pairs into the collision model.

    Attributes:
        pairs: ``(a, b)`` shape indices, ``a < b`` (an obstacle is always ``b``).
        self_pair: True for a pair of two robot shapes, per pair.
        removed: ``{frozenset(links): reason}`` of the link pairs left out.
    """

    pairs: tuple[tuple[int, int], ...]
    self_pair: tuple[bool, ...]
    removed: dict


def select_pairs(
    collision: CollisionModel,
    self_collision: bool = True,
    disabled: Iterable[DisabledPair] = (),
    ignore: Iterable[Sequence[str]] = (),
    ground_links: Iterable[str] = (),
) -> PairSelection:
    """All shape pairs minus adjacent links, SRDF-disabled and ignored pairs (module
    docstring). ``ignore`` names links or obstacles; an unknown name is an error."""
    names = list(collision.links) + [o.link for o in collision.objects if o.obstacle]
    removed: dict[frozenset[str], str] = {}
    for pair in ignore:
        if len(pair) != 2:
            raise CollisionError(f"collision.ignore: expected a pair of names, got {list(pair)}")
        for name in pair:
            if name not in names:
                raise CollisionError(
                    f"collision.ignore: unknown link or obstacle '{name}'"
                    f"{did_you_mean(name, names)}"
                )
        removed[frozenset(pair)] = "User"
    for entry in disabled:
        removed.setdefault(frozenset((entry.link1, entry.link2)), entry.reason or "SRDF")
    for adjacent in adjacent_links(collision):
        removed.setdefault(adjacent, "Adjacent")
    ground = set(ground_links)
    objects = collision.objects
    pairs, selfs = [], []
    for a, b in itertools.combinations(range(len(objects)), 2):
        oa, ob = objects[a], objects[b]
        if oa.obstacle and ob.obstacle:
            continue
        if oa.obstacle:
            a, b, oa, ob = b, a, ob, oa
        is_self = not ob.obstacle
        if is_self and (not self_collision or oa.joint == ob.joint):
            continue
        if ob.ground and oa.link in ground:
            continue
        if frozenset((oa.link, ob.link)) in removed or oa.link == ob.link:
            continue
        pairs.append((a, b))
        selfs.append(is_self)
    return PairSelection(tuple(pairs), tuple(selfs), removed)
