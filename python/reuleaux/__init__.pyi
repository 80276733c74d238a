# Type stubs for the reuleaux package (PEP 484 / PEP 561): what editors complete and what mypy
# checks. The implementation is __init__.py and the compiled _reuleaux module.
import os
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np
import numpy.typing as npt

__version__: str

ArrayLike = npt.ArrayLike
Path = Union[str, bytes, "os.PathLike[str]", "os.PathLike[bytes]"]
Mesh = Tuple[ArrayLike, ArrayLike]
Part = Union[Path, Mesh, ArrayLike]

class Result(Dict[str, Any]):
    """The CLI's JSON as a dict; keys also read as attributes, numbers as numpy arrays."""

    def __getattr__(self, name: str) -> Any: ...

def se3_exp(s: ArrayLike) -> np.ndarray: ...
def se3_log(T: ArrayLike) -> np.ndarray: ...
def so3_exp(w: ArrayLike) -> np.ndarray: ...
def so3_log(R: ArrayLike) -> np.ndarray: ...
def adjoint(T: ArrayLike) -> np.ndarray: ...
def dexp(s: ArrayLike) -> np.ndarray: ...
def dexp_inverse(s: ArrayLike) -> np.ndarray: ...

# The analysis options, shared by every function that analyses a part.
def analyze(
    path: Union[Path, Sequence[Path]],
    *,
    tolerance: float = ...,
    normals: str = ...,
    crease_angle: float = ...,
    neighbours: int = ...,
    no_check: bool = ...,
    patches: bool = ...,
    min_patch_area: float = ...,
    no_group: bool = ...,
    max_deviation: float = ...,
    max_elements: int = ...,
    max_bytes: int = ...,
    deflection: float = ...,
    unit: str = ...,
    sensor: str = ...,
    viewpoint: Sequence[float] = ...,
) -> Any: ...
def analyze_points(points: ArrayLike, normals: Union[None, str, ArrayLike] = None, **options: Any) -> Result: ...
def analyze_mesh(vertices: ArrayLike, faces: ArrayLike, **options: Any) -> Result: ...
def symmetries(part: Part, **options: Any) -> Result: ...
def bop(part: Union[Part, Path], **options: Any) -> Result: ...
def visibility(
    part: Part,
    views: Sequence[ArrayLike] = ...,
    target: Optional[ArrayLike] = None,
    fov: float = 0.0,
    plan: int = 0,
    candidates: int = 100,
    distance: float = 0.0,
    **options: Any,
) -> Result: ...
def grasp(
    part: Part,
    faces: Optional[ArrayLike] = None,
    fingers: int = 7,
    *,
    candidates: int = ...,
    random_sets: int = ...,
    seed: int = ...,
    min_distance: float = ...,
    edge_clearance: float = ...,
    torque_length: float = ...,
    refine: bool = ...,
    exclude_faces: Sequence[int] = ...,
    exclude_box: ArrayLike = ...,
    contacts: ArrayLike = ...,
    **options: Any,
) -> Result: ...
def joints(parts: Sequence[Union[Path, Mesh]], **options: Any) -> Result: ...

class Chain:
    @staticmethod
    def from_urdf(path: str, base: str = "", tip: str = "") -> "Chain": ...
    @property
    def dof(self) -> int: ...
    @property
    def joint_names(self) -> List[str]: ...
    @property
    def joint_types(self) -> List[str]: ...
    @property
    def limits(self) -> np.ndarray: ...
    @property
    def screws(self) -> np.ndarray: ...
    @property
    def home(self) -> np.ndarray: ...
    def fk(self, q: ArrayLike) -> np.ndarray: ...
    def jacobian(self, q: ArrayLike) -> np.ndarray: ...
    def ik(self, pose: ArrayLike, seed: Optional[ArrayLike] = None, tolerance: float = 1e-5, method: str = "newton") -> Dict[str, Any]: ...
