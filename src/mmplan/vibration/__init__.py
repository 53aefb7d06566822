"""Dynamic execution of a plan on a compliant model: the end-effector vibration.

:mod:`.compliant` builds the rigid-body robot of the plan (Pinocchio, the URDF's
inertias) with passive chassis heave, roll and pitch on spring-damper contacts;
:mod:`.floor` the seeded floor profiles; :mod:`.hermite` the plan between samples;
:mod:`.simulate` the integration; :mod:`.metrics` RMS, peak and spectrum;
:mod:`.execute` one run from a task file and its plan.
"""

from .compliant import CompliantModel, Contact, WheelSpec
from .floor import FloorProfile, FloorSpectrum, floor_profiles
from .simulate import DynamicRun, Plan, simulate

__all__ = [
    "CompliantModel",
    "Contact",
    "DynamicRun",
    "FloorProfile",
    "FloorSpectrum",
    "Plan",
    "WheelSpec",
    "floor_profiles",
    "simulate",
]
