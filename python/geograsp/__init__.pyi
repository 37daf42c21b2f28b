# Type stubs of the geograsp package (editors, mypy). Units: metres, radians;
# every result in the camera frame (x right, y down, z forward).
from typing import Any, Dict, Iterator, List, Optional, Sequence, Tuple, Union
import os
import numpy as np
import numpy.typing as npt

__version__: str
SCHEMA: str

class Error(RuntimeError): ...
class InputError(Error, ValueError): ...
class ConfigError(Error, ValueError): ...

class Settings:
    def __init__(self) -> None: ...
    @classmethod
    def from_json(cls, source: Union[str, os.PathLike, Dict[str, Any]]) -> "Settings": ...
    def set(self, key: str, value: Any) -> None: ...
    def __setitem__(self, key: str, value: Any) -> None: ...
    def __getitem__(self, key: str) -> Any: ...
    def keys(self) -> List[str]: ...
    def to_dict(self) -> Dict[str, Any]: ...
    def validate(self) -> None: ...
    def copy(self) -> "Settings": ...

class Cloud:
    points: npt.NDArray[np.float32]            # (N, 3) or (H, W, 3), NaNs kept
    colors: Optional[npt.NDArray[np.uint8]]    # (N, 3) or (H, W, 3) RGB
    labels: Optional[npt.NDArray[np.uint32]]   # (N,) or (H, W)
    frame: str                                 # "camera" or "viewpoint"
    viewpoint: Optional[npt.NDArray[np.float64]]  # T_cloud_sensor, 4 x 4
    path: str
    format: str
    @property
    def organized(self) -> bool: ...

class Hand:
    T_camera_palm: npt.NDArray[np.float64]     # 4 x 4
    position_m: npt.NDArray[np.float64]        # (3,)
    quaternion_wxyz: npt.NDArray[np.float64]   # (4,)
    T_camera_pregrasp: npt.NDArray[np.float64]
    T_camera_lift: npt.NDArray[np.float64]
    opening_m: float
    fingertips: Dict[str, npt.NDArray[np.float64]]
    joints_rad: Dict[str, npt.NDArray[np.float64]]
    profile: str
    @property
    def quaternion_xyzw(self) -> npt.NDArray[np.float64]: ...

class ArmTarget:
    reachable: bool
    joints_rad: Optional[npt.NDArray[np.float64]]  # (7,)
    psi_rad: Optional[float]
    reason: str

class Grasp:
    contacts: npt.NDArray[np.float64]   # (2, 3)
    normals: npt.NDArray[np.float64]    # (2, 3)
    width_m: float
    rank: float
    fallback: bool
    hand: Optional[Hand]
    arm: Optional[Dict[str, ArmTarget]]  # "pregrasp", "grasp", "lift"

class SceneObject:
    id: int
    indices: npt.NDArray[np.uint32]
    points: npt.NDArray[np.float32]
    centroid: npt.NDArray[np.float64]
    axis: npt.NDArray[np.float64]
    obb: Dict[str, npt.NDArray[np.float64]]
    status: str
    message: str
    grasps: List[Grasp]
    height_m: float
    rests_on: List[int]
    blocked_by: List[int]
    hidden_points: npt.NDArray[np.float32]  # (M, 3), camera frame; (0, 3) when not completed
    completion: Optional[Dict[str, Any]]     # mirrored, offset_m, violations (grasp.method = completed)

class Result:
    objects: List[SceneObject]
    labels: npt.NDArray[np.uint32]      # shaped like the input's grid
    table: Dict[str, Any]
    pick_order: List[int]
    not_picked: List[Dict[str, Any]]
    warnings: List[str]
    timings_ms: Dict[str, float]
    def to_dict(self) -> Dict[str, Any]: ...
    def to_json(self) -> str: ...

def read_cloud(path: Union[str, os.PathLike]) -> Cloud: ...

class BagMessage:
    topic: str
    index: int
    stamp: Tuple[int, int]
    frame_id: str
    bag_time: Tuple[int, int]

def read_bag(path: Union[str, os.PathLike], topic: str, every: int = ...) -> Iterator[Tuple[BagMessage, Cloud]]: ...
def from_open3d(pcd: Any, name: str = ...) -> Cloud: ...
def compute_grasps(points: Union[Cloud, npt.ArrayLike], colors: Optional[npt.ArrayLike] = ...,
                   settings: Union[None, Settings, Dict[str, Any]] = ..., *, organized: Union[None, bool, Tuple[int, int]] = ...,
                   frame: str = ..., T_zup_camera: Optional[npt.ArrayLike] = ..., name: str = ...) -> Result: ...
