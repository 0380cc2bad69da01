"""Type stubs of the `tangent` extension module (src/python)."""

from typing import Any, Dict, List, Optional, Sequence, Tuple

import numpy as np

__version__: str

class TangentError(Exception):
    """Base class of tangent's errors."""

class InputError(TangentError):
    """The input was rejected: bad numbers, files, URDF, scene or request."""

class Solution:
    """A solved minimum-time problem."""

    @property
    def T(self) -> float: ...
    @property
    def dim(self) -> int: ...
    def state(self, t: float) -> Tuple[List[float], List[float], List[float]]: ...
    def sample(self, rate: float) -> Dict[str, np.ndarray]: ...
    def figure(self, every: Optional[float] = None, marks: Optional[int] = None) -> str:
        """The paper's Fig. 1 for this solve (SVG text)."""

def solve(w0: Sequence[float], z0: Sequence[float], rbar: float) -> Solution:
    """Solves from position `w0` (relative to the goal) and velocity `z0` under |a| <= rbar."""

class Plan:
    """A plan's result."""

    @property
    def status(self) -> str: ...
    @property
    def reason(self) -> Optional[str]: ...
    @property
    def timing(self) -> str: ...
    @property
    def T(self) -> Optional[float]: ...
    @property
    def T_law(self) -> Optional[float]: ...
    @property
    def via(self) -> List[Tuple[float, float, float]]: ...
    @property
    def joint_names(self) -> List[str]: ...
    def at(self, t: float) -> Dict[str, Any]: ...
    def sample(self, rate: float) -> Dict[str, np.ndarray]: ...

class Planner:
    """A planner: robot, chain, collision model and scene, from a plan file."""

    def __init__(self, path: str) -> None: ...
    @staticmethod
    def from_json(text: str, base_dir: str = ".") -> "Planner": ...
    @property
    def joint_names(self) -> List[str]: ...
    def plan(self, move: Optional[Dict[str, Any]] = None) -> Plan: ...
    def figure(self, plan: Plan) -> str:
        """The plan's tip, joints and clearance against time (SVG text)."""
    def view(self, plan: Plan, frames: int = 240, title: str = "tangent plan") -> str:
        """The plan as one self-contained HTML page."""
