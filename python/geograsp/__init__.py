"""geograsp: grasping points on 3D point clouds of tabletop scenes.

Zapata-Impata, Gil, Pomares and Torres, "Fast geometry-based computation of
grasping points on three-dimensional point clouds" (IJARS 2019), with the
completed method of geograsp (symmetry completion and the most antipodal line
through the centre) as the default.

Units are metres and radians. Clouds are in the camera frame (x right, y down,
z forward) unless ``frame="zup"`` says otherwise; every result is in the camera
frame. Example::

    import geograsp
    cloud = geograsp.read_cloud("scene.pcd")
    result = geograsp.compute_grasps(cloud)
    for obj in result.objects:
        if obj.grasps:
            g = obj.grasps[0]
            print(obj.id, obj.status, g.width_m, g.contacts, g.hand.position_m)

The numbers are those of the CLI's JSON document (``result.to_dict()`` is that
document, schema geograsp/1), rounded as the document rounds them (6 decimals).
"""

from __future__ import annotations

import json as _json
from dataclasses import dataclass, field
from typing import Any, Dict, Iterator, List, Optional, Tuple

import numpy as np

from . import _geograsp
from ._geograsp import ConfigError, Error, InputError

__all__ = [
    "Cloud", "Settings", "Result", "SceneObject", "Grasp", "Hand", "ArmTarget",
    "read_cloud", "read_bag", "BagMessage", "compute_grasps", "from_open3d",
    "Error", "InputError", "ConfigError", "__version__",
]
__version__ = _geograsp.version
SCHEMA = _geograsp.schema


def _array(rows, dtype=np.float64) -> np.ndarray:
    a = np.asarray(rows, dtype=dtype)
    a.setflags(write=False)
    return a


# ---------------------------------------------------------------- settings

class Settings:
    """Every key of ``config/default.json`` (``geograsp-cli config``), with the
    CLI's validation and messages: an unknown key, a wrong type or a value out
    of range raises :class:`ConfigError` (a ``ValueError``) naming the key.

    >>> s = geograsp.Settings()
    >>> s.set("grasp.method", "paper")
    >>> s["cluster.tolerance_m"] = 0.012
    >>> s["cluster.tolerance_m"]
    0.012

    Setting ``hand.profile`` applies the profile's values, as ``--hand`` does.
    """

    def __init__(self) -> None:
        self._native = _geograsp.Settings()

    @classmethod
    def from_json(cls, source) -> "Settings":
        """Settings from a configuration file's path, or from a dict nested by
        section (``{"grasp": {"method": "paper"}}``), applied on the defaults."""
        s = cls()
        if isinstance(source, dict):
            s._native.apply_json(_json.dumps(source), "dict")
        else:
            s._native.apply_file(str(source))
        return s

    def set(self, key: str, value: Any) -> None:
        """Sets one value, as ``--set key=value`` does (the value as a Python
        number, bool, string or list)."""
        text = value if isinstance(value, str) else _json.dumps(value)
        self._native.apply(f"{key}={text}")

    def __setitem__(self, key: str, value: Any) -> None:
        self.set(key, value)

    def __getitem__(self, key: str) -> Any:
        node: Any = self.to_dict()
        for part in key.split("."):
            if not isinstance(node, dict) or part not in node:
                raise KeyError(key)
            node = node[part]
        return node

    def keys(self) -> List[str]:
        """Every key, dotted (``"grasp.method"``), in the order of config/default.json."""
        out: List[str] = []

        def walk(prefix: str, node: Any) -> None:
            for k, v in node.items():
                if isinstance(v, dict):
                    walk(prefix + k + ".", v)
                else:
                    out.append(prefix + k)
        walk("", self.to_dict())
        return out

    def to_dict(self) -> Dict[str, Any]:
        """Every value, nested by section, as config/default.json holds it."""
        return _json.loads(self._native.to_json())

    def validate(self) -> None:
        """Checks the rules between values (compute_grasps does it too)."""
        self._native.validate()

    def copy(self) -> "Settings":
        s = Settings()
        s._native = self._native.copy()
        return s

    def __repr__(self) -> str:
        return f"Settings(grasp.method={self['grasp.method']!r}, hand.profile={self['hand.profile']!r})"


# ---------------------------------------------------------------- clouds

@dataclass
class Cloud:
    """A point cloud as geograsp reads it.

    points: float32, (N, 3), or (H, W, 3) when organized; NaN pixels kept. Metres.
    colors: uint8 (N, 3) or (H, W, 3) RGB, or None.
    labels: uint32 (N,) or (H, W) (the file's ``label`` field), or None.
    frame:  "camera" (the points are in the camera frame) or "viewpoint" (the
            file's VIEWPOINT gives the sensor pose: ``viewpoint``, T_cloud_sensor, 4 x 4).
    """
    points: np.ndarray
    colors: Optional[np.ndarray] = None
    labels: Optional[np.ndarray] = None
    frame: str = "camera"
    viewpoint: Optional[np.ndarray] = None
    path: str = ""
    format: str = ""
    fields: List[str] = field(default_factory=list)
    _rgba: Optional[np.ndarray] = field(default=None, repr=False)

    @property
    def organized(self) -> bool:
        return self.points.ndim == 3


def _rgb_of(rgba: np.ndarray) -> np.ndarray:
    return np.stack([(rgba >> 16) & 255, (rgba >> 8) & 255, rgba & 255], axis=-1).astype(np.uint8)


def read_cloud(path) -> Cloud:
    """Reads a PCD or PLY file with the CLI's reader and limits (bounded memory,
    a one-line :class:`InputError` naming the file for anything broken)."""
    return _cloud_of(_geograsp.read_cloud(str(path)))


@dataclass(frozen=True)
class BagMessage:
    """One sensor_msgs/PointCloud2 message of a ROS 1 bag: its topic, its position
    among the topic's messages (from 0), its header's stamp and frame, and the
    time the bag recorded it at (seconds, nanoseconds)."""
    topic: str
    index: int
    stamp: Tuple[int, int]
    frame_id: str
    bag_time: Tuple[int, int]


def read_bag(path, topic: str, every: int = 1) -> Iterator[Tuple[BagMessage, Cloud]]:
    """The PointCloud2 messages on ``topic`` of a ROS 1 bag (format 2.0; chunks
    uncompressed, lz4 or bz2), every ``every``-th from the first, as (BagMessage, Cloud) in file order;
    no ROS needed (``geograsp-cli batch BAG --topic T`` reads them the same way). The
    bag is read from its start, never through its index: a bag cut short gives every
    message before the cut, then raises :class:`InputError` saying where it stopped.
    An unknown topic, or one that is not PointCloud2, raises at once, naming the bag's
    cloud topics."""
    path = str(path)
    bag = _geograsp.scan_bag(path, topic, int(every))
    kind = bag["topics"].get(topic)
    clouds = ", ".join(t for t, k in sorted(bag["topics"].items()) if k == "sensor_msgs/PointCloud2") or "none"
    if kind is None and not bag["error"]:
        raise InputError(f"{path}: no topic {topic}; its PointCloud2 topics: {clouds}")
    if kind is not None and kind != "sensor_msgs/PointCloud2":
        raise InputError(f"{path}: topic {topic} carries {kind}, not sensor_msgs/PointCloud2")
    for m in bag["messages"]:
        d = _geograsp.read_bag_cloud(path, m)
        yield (BagMessage(topic=m["topic"], index=m["index"], stamp=(d["stamp_sec"], d["stamp_nsec"]),
                          frame_id=d["frame_id"], bag_time=(m["bag_sec"], m["bag_nsec"])), _cloud_of(d))
    if bag["error"]:
        raise InputError(f"{path}: {bag['error']}")


def _cloud_of(d: dict) -> Cloud:
    h, w = d["height"], d["width"]
    points = d["points"]
    rgba, labels = d["rgba"], d["labels"]
    if h > 1:
        points = points.reshape(h, w, 3)
        rgba = None if rgba is None else rgba.reshape(h, w)
        labels = None if labels is None else labels.reshape(h, w)
    viewpoint = d["viewpoint"]
    identity = viewpoint is None or np.allclose(viewpoint, np.eye(4))
    return Cloud(points=points, colors=None if rgba is None else _rgb_of(rgba), labels=labels,
                 frame="camera" if identity else "viewpoint", viewpoint=viewpoint, path=d["path"],
                 format=d["format"], fields=list(d["fields"]), _rgba=rgba)


def from_open3d(pcd, name: str = "open3d") -> Cloud:
    """An ``open3d.geometry.PointCloud`` as a :class:`Cloud` (points as float32;
    colours, floats in [0, 1], as uint8). Open3D itself is not imported."""
    points = np.asarray(pcd.points, dtype=np.float32)
    colors = None
    if pcd.has_colors():
        colors = np.clip(np.rint(np.asarray(pcd.colors) * 255.0), 0, 255).astype(np.uint8)
    return Cloud(points=points, colors=colors, path=name, format="open3d")


# ---------------------------------------------------------------- results

@dataclass(frozen=True)
class Hand:
    """Stage 10: the hand at the grasp (camera frame). ``T_camera_palm`` maps
    palm coordinates into the camera frame; the quaternions are of its rotation."""
    T_camera_palm: np.ndarray
    position_m: np.ndarray
    quaternion_wxyz: np.ndarray
    T_camera_pregrasp: np.ndarray
    T_camera_lift: np.ndarray
    opening_m: float
    fingertips: Dict[str, np.ndarray]
    joints_rad: Dict[str, np.ndarray]
    profile: str

    @property
    def quaternion_xyzw(self) -> np.ndarray:
        """The rotation as ROS and scipy write it (x, y, z, w)."""
        w, x, y, z = self.quaternion_wxyz
        return _array([x, y, z, w])


@dataclass(frozen=True)
class ArmTarget:
    """One arm target (pre-grasp, grasp or lift): PA-10 joint angles when reachable."""
    reachable: bool
    joints_rad: Optional[np.ndarray]
    psi_rad: Optional[float]
    reason: str


@dataclass(frozen=True)
class Grasp:
    """A ranked pair of contacts (camera frame): ``contacts[0]`` is the thumb's."""
    contacts: np.ndarray          # (2, 3), metres
    normals: np.ndarray           # (2, 3), unit, towards the camera
    width_m: float
    rank: float
    fallback: bool
    hand: Optional[Hand]
    arm: Optional[Dict[str, ArmTarget]]  # "pregrasp", "grasp", "lift"


class SceneObject:
    """One segmented object: its input-point indices and points, its centroid,
    main axis and oriented box (center, axes as rows, size_m), its status and
    message, and its grasps (best first); height_m above the table, the objects it
    rests_on, and (status "blocked") the objects blocked_by: in its hand's way. With
    grasp.method "completed" (the default): hidden_points, the mirrored back the method
    assumed the camera cannot see (float32, M x 3, camera frame; 0 x 3 when the
    mirror was not kept), and completion (mirrored, offset_m, violations)."""
    __slots__ = ("id", "indices", "centroid", "axis", "obb", "status", "message", "grasps", "height_m", "rests_on",
                 "blocked_by", "hidden_points", "completion", "_cloud")

    def __init__(self, d: dict, indices: np.ndarray, cloud: np.ndarray, hidden: np.ndarray) -> None:
        self.id: int = d["id"]
        self.indices: np.ndarray = indices
        self.centroid = _array(d["centroid"])
        self.axis = _array(d["axis"])
        self.obb: Dict[str, np.ndarray] = {k: _array(v) for k, v in d["obb"].items()}
        self.status: str = d["status"]
        self.message: str = d["message"]
        self.grasps: List[Grasp] = [_grasp(g) for g in d["grasps"]]
        self.height_m: float = d["height_m"]
        self.rests_on: List[int] = d["rests_on"]
        self.blocked_by: List[int] = d["blocked_by"]
        self.hidden_points: np.ndarray = hidden
        self.completion: Optional[Dict[str, Any]] = d.get("completion")
        self._cloud = cloud

    @property
    def points(self) -> np.ndarray:
        """The object's points (float32, N x 3, camera frame), from the input."""
        return self._cloud[self.indices]

    def __repr__(self) -> str:
        return f"SceneObject(id={self.id}, status={self.status!r}, points={len(self.indices)}, grasps={len(self.grasps)})"


def _grasp(g: dict) -> Grasp:
    return Grasp(contacts=_array(g["contacts"]), normals=_array(g["normals"]), width_m=g["width_m"], rank=g["rank"],
                 fallback=g["fallback"], hand=_hand(g.get("hand")), arm=_arm(g.get("arm")))


def _hand(h: Optional[dict]) -> Optional[Hand]:
    if h is None:
        return None
    return Hand(T_camera_palm=_array(h["T_camera_palm"]), position_m=_array(h["position_m"]),
                quaternion_wxyz=_array(h["quaternion_wxyz"]),
                T_camera_pregrasp=_array(h["pregrasp"]["T_camera_palm"]),
                T_camera_lift=_array(h["lift"]["T_camera_palm"]), opening_m=h["opening_m"],
                fingertips={k: _array(v) for k, v in h.get("fingertips", {}).items()},
                joints_rad={k: _array(v) for k, v in h.get("joints_rad", {}).items()},
                profile=h.get("profile", ""))


def _arm(a: Optional[dict]) -> Optional[Dict[str, ArmTarget]]:
    if a is None:
        return None
    return {k: ArmTarget(reachable=t["reachable"],
                         joints_rad=_array(t["joints_rad"]) if t.get("joints_rad") is not None else None,
                         psi_rad=t.get("psi_rad"), reason=t.get("reason", ""))
            for k, t in a.items()}


class Result:
    """What compute_grasps returns: ``objects``, ``labels`` (one per input point,
    shaped like the input: 0 none, 1 table, 2 + k object k), ``table``,
    ``pick_order``, ``warnings``, ``timings_ms``; ``to_dict()`` is the CLI's
    JSON document and ``to_json()`` its text. The document is read into Python
    objects on first use."""

    def __init__(self, text: str, labels: np.ndarray, indices: List[np.ndarray], hidden: List[np.ndarray],
                 points: np.ndarray, shape) -> None:
        self._text = text
        self._doc: Optional[dict] = None
        self._objects: Optional[List[SceneObject]] = None
        self._indices = indices
        self._hidden = hidden
        self._points = points
        labels.setflags(write=False)
        self.labels: np.ndarray = labels.reshape(shape)

    def _document(self) -> dict:
        if self._doc is None:
            self._doc = _json.loads(self._text)
        return self._doc

    @property
    def objects(self) -> List[SceneObject]:
        if self._objects is None:
            for a in self._indices + self._hidden:
                a.setflags(write=False)
            self._objects = [SceneObject(o, idx, self._points, back)
                             for o, idx, back in zip(self._document()["objects"], self._indices, self._hidden)]
        return self._objects

    @property
    def table(self) -> dict:
        return self._document().get("table", {})

    @property
    def pick_order(self) -> List[int]:
        return self._document().get("pick_order", [])

    @property
    def not_picked(self) -> List[Dict[str, Any]]:
        """The objects left out of pick_order: [{"id": k, "reason": "..."}]."""
        return self._document().get("not_picked", [])

    @property
    def warnings(self) -> List[str]:
        return self._document().get("warnings", [])

    @property
    def timings_ms(self) -> Dict[str, float]:
        return self._document().get("timings_ms", {})

    def to_dict(self) -> dict:
        """The CLI's JSON document (schema geograsp/1) as Python objects."""
        return _json.loads(self._text)

    def to_json(self) -> str:
        """The CLI's JSON document as text (what ``geograsp-cli grasp -o`` writes)."""
        return self._text

    def __repr__(self) -> str:
        with_grasp = sum(1 for o in self.objects if o.grasps)
        return f"Result({len(self.objects)} objects, {with_grasp} with a grasp)"


# ---------------------------------------------------------------- the method

def _settings_of(settings) -> Settings:
    if settings is None:
        return Settings()
    if isinstance(settings, Settings):
        return settings.copy()
    if isinstance(settings, dict):
        if all(isinstance(k, str) and "." in k for k in settings):
            s = Settings()
            for key, value in settings.items():
                s.set(key, value)
            return s
        return Settings.from_json(settings)
    raise TypeError("settings: a geograsp.Settings or a dict, not %s" % type(settings).__name__)


def compute_grasps(points, colors=None, settings=None, *, organized=None,
                   frame: str = "camera", T_zup_camera=None, name: str = "numpy") -> Result:
    """Segments the scene and computes grasps for every object.

    points: a :class:`Cloud`, or an array of float32 or float64, (N, 3), or
        (H, W, 3) for an organized cloud (NaN pixels kept), in metres.
    colors: None, uint8 RGB (N, 3) / (H, W, 3), or packed 0xAARRGGBB uint32 (N,) / (H, W):
        checked (one per point) and named in the document's input fields; the
        method itself uses the geometry alone.
    settings: a :class:`Settings` (default: config/default.json's values), or a dict:
        dotted keys (``{"grasp.method": "paper"}``, as ``--set``) or nested by section
        (``{"grasp": {"method": "paper"}}``, as a configuration file), applied on the defaults.
    organized: None (organized when the array is H x W x 3), False, or (height, width)
        for an N x 3 array in row order.
    frame: "camera" (x right, y down, z forward) or "zup" (a robot frame with z up;
        then T_zup_camera, 4 x 4, the camera's pose in it, is required).

    The points are copied once into the library's cloud; the GIL is released
    while the method runs, so Python threads can compute at once.
    Raises InputError for unusable points, ConfigError for bad settings.
    """
    s = _settings_of(settings)
    viewpoint = None
    fmt, fields = "numpy", ["x", "y", "z"] + ([] if colors is None else ["rgba"])
    if isinstance(points, Cloud):
        cloud = points
        if colors is None:
            colors = cloud._rgba if cloud._rgba is not None else cloud.colors
        viewpoint = cloud.viewpoint
        if name == "numpy":
            name = cloud.path or "cloud"
        fmt, fields = cloud.format or "numpy", cloud.fields or fields
        points = cloud.points
    if frame not in ("camera", "zup"):
        raise ConfigError(f"frame must be 'camera' or 'zup', not {frame!r}")
    if frame == "zup":
        if T_zup_camera is None:
            raise ConfigError("frame='zup' needs T_zup_camera (the camera's pose in the z-up frame, 4 x 4)")
        s.set("input.frame", "zup")
        s.set("input.T_zup_camera", np.asarray(T_zup_camera, dtype=float).reshape(4, 4).tolist())
    arr = np.asarray(points)
    if arr.dtype not in (np.float32, np.float64):
        raise InputError(f"{name}: points must be float32 or float64, not {arr.dtype}")
    # The image grid (height, width), or None for an unorganized cloud.
    if arr.ndim == 3 and arr.shape[2] == 3:
        grid = None if organized is False else arr.shape[:2]
    elif arr.ndim == 2 and arr.shape[1] == 3:
        grid = None if organized in (None, False) else (int(organized[0]), int(organized[1]))
    else:
        raise InputError(f"{name}: points must be N x 3 or H x W x 3, not {arr.shape}")
    flat = np.ascontiguousarray(arr.reshape(-1, 3), dtype=np.float32)
    if colors is not None:  # checked, not used: the method uses the geometry alone
        c = np.asarray(colors)
        rows = c.size if c.dtype == np.uint32 else c.reshape(-1, 3).shape[0]
        if rows != flat.shape[0]:
            raise InputError(f"{name}: colors must have one row per point")
    height, width = grid if grid is not None else (1, 0)
    text, labels, indices, hidden = _geograsp.compute(flat, width, height, viewpoint, s._native, name, fmt, fields)
    return Result(text, labels, indices, hidden, flat, grid if grid is not None else (flat.shape[0],))
