"""Headless video of any MuJoCo model: frames with overlays, camera framing, MP4 output.

Import order matters for headless OpenGL. MuJoCo picks its OpenGL backend once, when
``mujoco`` is first imported, from ``MUJOCO_GL``. Importing ``legval.sim.render`` first runs
``sim/__init__.py``, which sets ``MUJOCO_GL=egl`` when unset, *before* the ``import mujoco``
below. When ``mujoco`` was already imported by someone else without ``MUJOCO_GL`` (so it chose
GLFW, which needs a display), :func:`ensure_egl` switches the offscreen renderer to EGL if
there is no display. Videos are written by mediapy with the ffmpeg binary shipped by
``imageio-ffmpeg`` (no system ffmpeg needed).

Typical use, from a simulation loop (a step callback) or from recorded states::

    rec = VideoRecorder(model, width=640, height=480, fps=30, speed=0.25)   # 4x slow motion
    while data.time < T:
        mujoco.mj_step(model, data)
        rec.capture(data, Overlay(text=(f"t = {data.time:.3f} s",),
                                  arrows=(Arrow(p, f * 1e-3),)))   # captures only when a frame is due
    rec.write("run.mp4")

    frames = render_states(model, qpos, t, overlays)                 # (T, H, W, 3) uint8

Coordinates of overlays are world coordinates in metres; arrows carry their own scale.
"""

from __future__ import annotations

import argparse
import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import mujoco  # sim/__init__.py, run before this module, has set MUJOCO_GL
import numpy as np

from legval.sim import MUJOCO_STATE, atomic
from legval.theory import validate
from legval.theory.errors import InvalidParameterError

__all__ = [
    "Arrow", "FrictionCone", "Overlay", "VideoRecorder", "add_video_argument", "ensure_egl",
    "frame_camera", "frame_indices", "planes_out_of_shadow_map", "read_video", "render_states",
    "video_options", "write_video",
]

_ORANGE = (1.0, 0.55, 0.0, 1.0)
_CONE_RGBA = (0.2, 0.6, 1.0, 0.8)
_HIGHLIGHT_RGBA = (1.0, 0.85, 0.0, 1.0)


# --------------------------------------------------------------------------------------------
# OpenGL backend and ffmpeg
# --------------------------------------------------------------------------------------------

def ensure_egl() -> str:
    """Make MuJoCo's offscreen renderer usable headless; return the backend in use.

    If ``mujoco`` was imported before ``sim`` with ``MUJOCO_GL`` unset it chose GLFW; without
    a display (no ``DISPLAY``/``WAYLAND_DISPLAY``) that cannot create a context, so the
    renderer's context class is switched to MuJoCo's EGL one. An explicit ``MUJOCO_GL`` other
    than ``egl`` is left alone.
    """
    from mujoco.rendering.classic import gl_context

    chosen = getattr(gl_context, "_MUJOCO_GL", "")
    if chosen or os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"):
        return chosen or "glfw"
    from mujoco.egl import GLContext  # sets PYOPENGL_PLATFORM=egl when unset

    gl_context.GLContext = GLContext
    return "egl"


def _ffmpeg() -> None:
    import imageio_ffmpeg
    import mediapy

    mediapy.set_ffmpeg(imageio_ffmpeg.get_ffmpeg_exe())


# --------------------------------------------------------------------------------------------
# Overlays
# --------------------------------------------------------------------------------------------

@validate.internal("a drawing spec legval builds for its videos")
@dataclass(frozen=True)
class Arrow:
    """An arrow from ``start`` to ``start + vec`` (world coordinates, m).

    To draw a force f (N) at a point p, pass ``Arrow(p, f * scale)`` with ``scale`` in m/N.
    """

    start: Sequence[float]
    vec: Sequence[float]
    rgba: Sequence[float] = _ORANGE
    width: float = 0.004  # m, shaft radius


@validate.internal("a drawing spec legval builds for its videos")
@dataclass(frozen=True)
class FrictionCone:
    """The friction cone at a contact point, drawn as a wedge in the plane of motion.

    Its two edges make the angle ``arctan(mu)`` with the contact normal ``normal`` on either
    side, within the plane spanned by ``normal`` and ``tangent`` (world unit vectors).
    """

    apex: Sequence[float]
    normal: Sequence[float]
    tangent: Sequence[float]
    mu: float
    length: float = 0.1  # m, edge length
    rgba: Sequence[float] = _CONE_RGBA
    width: float = 0.002  # m, edge radius

    def edges(self) -> np.ndarray:
        """The two edge directions (2, 3), unit vectors."""
        n = np.asarray(self.normal, float)
        t = np.asarray(self.tangent, float)
        n, t = n / np.linalg.norm(n), t / np.linalg.norm(t)
        c, s = 1.0 / np.hypot(1.0, self.mu), self.mu / np.hypot(1.0, self.mu)
        return np.stack([c * n + s * t, c * n - s * t])


@validate.internal("a drawing spec legval builds for its videos")
@dataclass(frozen=True)
class Overlay:
    """What is drawn over one frame.

    Attributes:
        text: lines written at the top left (pixel text, not part of the 3-D scene).
        arrows: force arrows in the scene.
        cones: friction-cone wedges in the scene.
        highlight: geom names or ids recoloured with ``highlight_rgba`` (e.g. the support foot).
    """

    text: Sequence[str] = ()
    arrows: Sequence[Arrow] = ()
    cones: Sequence[FrictionCone] = ()
    highlight: Sequence[int | str] = ()
    highlight_rgba: Sequence[float] = _HIGHLIGHT_RGBA


def _add_connector(scene: mujoco.MjvScene, kind: int, width: float, a: np.ndarray, b: np.ndarray,
                   rgba: Sequence[float]) -> None:
    if scene.ngeom >= scene.maxgeom or np.linalg.norm(b - a) == 0.0:
        return
    g = scene.geoms[scene.ngeom]
    mujoco.mjv_initGeom(g, kind, np.zeros(3), np.zeros(3), np.eye(3).ravel(),
                        np.asarray(rgba, np.float32))
    mujoco.mjv_connector(g, kind, width, np.asarray(a, float), np.asarray(b, float))
    if kind == mujoco.mjtGeom.mjGEOM_ARROW:
        # measured (mujoco 4.0.1): an arrow of size[2] = L is drawn L/2 long, so the connector's
        # arrow ended half-way; doubling puts its tip at b (tests/sim/test_render.py checks it)
        g.size[2] *= 2
    scene.ngeom += 1


def _decorate(model: mujoco.MjModel, scene: mujoco.MjvScene, ov: Overlay) -> None:
    for arrow in ov.arrows:
        a = np.asarray(arrow.start, float)
        _add_connector(scene, mujoco.mjtGeom.mjGEOM_ARROW, arrow.width, a,
                       a + np.asarray(arrow.vec, float), arrow.rgba)
    for cone in ov.cones:
        apex = np.asarray(cone.apex, float)
        for e in cone.edges():
            _add_connector(scene, mujoco.mjtGeom.mjGEOM_CAPSULE, cone.width, apex,
                           apex + cone.length * e, cone.rgba)
    ids = {_geom_id(model, g) for g in ov.highlight}
    for i in range(scene.ngeom):
        g = scene.geoms[i]
        if g.objtype == mujoco.mjtObj.mjOBJ_GEOM and g.objid in ids:
            g.rgba[:] = ov.highlight_rgba


@validate.internal(MUJOCO_STATE)
def planes_out_of_shadow_map(scene: mujoco.MjvScene) -> int:
    """Leave the scene's planes out of the shadow maps of the next ``mjr_render``; return how many.

    MuJoCo collides a plane as a half-space: whatever touches it stays on its front side, so a
    plane has nothing behind it to shadow. Drawn into a shadow map it can only shadow itself,
    which the depth offset of ``mjr_render`` is meant to prevent and does not always (specks and
    streaks of "shadow acne" on a floor seen at a grazing angle, and along the edges of a body
    in front of them), while filling every texel of the map. ``mjr_render`` draws no geom of the
    decor category into a shadow map and treats it as any other geom otherwise (it still receives
    shadows), so the planes are marked as decor after ``mjv_updateScene``, which sets the
    categories anew each frame. On the report's videos (Mesa llvmpipe, 640x480): the leg's, the
    standing and the walking biped's frames are the same pixel for pixel, the spatial walk's
    lose specks of acne (docs/performance.md).
    """
    plane, decor = mujoco.mjtGeom.mjGEOM_PLANE, mujoco.mjtCatBit.mjCAT_DECOR
    n = 0
    for i in range(scene.ngeom):
        g = scene.geoms[i]
        if g.type == plane:
            g.category = decor
            n += 1
    return n


def _geom_id(model: mujoco.MjModel, g: int | str) -> int:
    if isinstance(g, str):
        gid = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, g)
        if gid < 0:
            raise InvalidParameterError(f"highlight: the model has no geom named {g!r}")
        return gid
    return int(g)


@validate.internal("a frame and caption lines legval draws")
def draw_text(frame: np.ndarray, lines: Sequence[str], top: int = 4) -> np.ndarray:
    """Write text lines (black on white boxes) at the left of ``frame`` from pixel row ``top``."""
    if not lines:
        return frame
    from PIL import Image, ImageDraw, ImageFont

    img = Image.fromarray(frame)
    draw = ImageDraw.Draw(img)
    size = max(10, frame.shape[0] // 28)  # px: ~28 lines fit the frame height
    font = ImageFont.load_default(size=size)
    y = top
    for line in lines:
        box = draw.textbbox((6, y), line, font=font)
        draw.rectangle((box[0] - 2, box[1] - 1, box[2] + 2, box[3] + 1), fill=(255, 255, 255))
        draw.text((6, y), line, fill=(0, 0, 0), font=font)
        y = box[3] + 3
    return np.asarray(img)


# --------------------------------------------------------------------------------------------
# Camera and timing
# --------------------------------------------------------------------------------------------

def _extent_points(model: mujoco.MjModel, data: mujoco.MjData) -> np.ndarray:
    """Corners (k, 3) of the bounding spheres' boxes of every non-plane geom, world frame."""
    keep = model.geom_type != mujoco.mjtGeom.mjGEOM_PLANE
    c = data.geom_xpos[keep]
    r = model.geom_rbound[keep][:, None]
    return np.concatenate([c - r, c + r]) if len(c) else data.xpos.copy()


@validate.internal(MUJOCO_STATE)
def frame_camera(model: mujoco.MjModel, qpos: np.ndarray | None = None, *, aspect: float = 4 / 3,
                 azimuth: float | None = None, elevation: float = -5.0, margin: float = 1.25,
                 points: np.ndarray | None = None) -> mujoco.MjvCamera:
    """A free camera that shows the whole system over all ``qpos`` states.

    Args:
        model: the model.
        qpos: states (T, nq) or (nq,) to frame; ``None`` frames ``model.qpos0``.
        aspect: width / height of the frames.
        azimuth: degrees; ``None`` looks perpendicular to the plane of motion, i.e. along the
            world axis (x or y) in which the geoms move least, so a planar model is seen side on.
        elevation: degrees (negative looks down).
        margin: >= 1, space left around the bounding box.
        points: (k, 3) extra world points (m) to keep in view, e.g. overlay arrow tips.

    Returns:
        ``mujoco.MjvCamera`` of type free, looking at the centre of the bounding box of every
        non-plane geom (bounding spheres) over the states, at a distance that fits it.
    """
    q = np.atleast_2d(model.qpos0 if qpos is None else np.asarray(qpos, float))
    data = mujoco.MjData(model)
    pts = []
    for row in q[:: max(1, len(q) // 200)]:  # <= ~200 states suffice for the extent
        data.qpos[:] = row
        mujoco.mj_kinematics(model, data)
        pts.append(_extent_points(model, data))
    if points is not None:
        pts.append(np.asarray(points, float).reshape(-1, 3))
    pts = np.concatenate(pts)
    lo, hi = pts.min(0), pts.max(0)
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.lookat[:] = (lo + hi) / 2
    span = hi - lo
    if azimuth is None:
        azimuth = 180.0 if span[0] <= span[1] else 90.0  # view along -x (+y right) or +y (+x right)
    cam.azimuth, cam.elevation = azimuth, elevation
    horiz = span[1] if azimuth == 180.0 else span[0] if azimuth == 90.0 else max(span[0], span[1])
    half_fov = np.deg2rad(model.vis.global_.fovy) / 2
    need = max(span[2], horiz / aspect, 1e-3) / 2 * margin
    cam.distance = need / np.tan(half_fov) + max(span) / 2
    return cam


@validate.declare(t=validate.Reals(np.array([0.0, 0.1]), ndim=1, unit="s"),
                  fps=validate.Real(30.0, lo=0.0, lo_open=True),
                  speed=validate.Real(1.0, lo=0.0, lo_open=True))
def frame_indices(t: np.ndarray, fps: float, speed: float = 1.0) -> np.ndarray:
    """Indices into the sim times ``t`` (s, increasing) of the samples shown at ``fps``.

    ``speed`` is sim seconds per video second: 1 real time, 0.25 four times slower, 4 faster.
    Frame k shows the last sample at or before sim time t[0] + k·speed/fps.
    """
    t = np.asarray(t, float)
    _check_timing(fps, speed)
    if t.ndim != 1 or len(t) == 0 or np.any(np.diff(t) < 0):
        raise InvalidParameterError("frame_indices: t must be a non-empty increasing 1-D array")
    n = int(np.floor((t[-1] - t[0]) * fps / speed + 1e-9)) + 1
    want = t[0] + np.arange(n) * speed / fps
    return np.clip(np.searchsorted(t, want + 1e-12, side="right") - 1, 0, len(t) - 1)


def _check_timing(fps: float, speed: float) -> None:
    if not (np.isfinite(fps) and fps > 0):
        raise InvalidParameterError(f"video: fps must be > 0; got {fps}")
    if not (np.isfinite(speed) and speed > 0):
        raise InvalidParameterError(f"video: speed (sim s per video s) must be > 0; got {speed}")


def _check_size(width: int, height: int) -> None:
    if not (16 <= width <= MAX_SIZE and 16 <= height <= MAX_SIZE) or width % 2 or height % 2:
        raise InvalidParameterError(
            f"video: width and height must be even and in [16, {MAX_SIZE}] px (H.264; an offscreen "
            f"frame of that size takes {MAX_SIZE**2 * 3 / 2**20:.0f} MiB); got {width}x{height}")


#: largest video width or height (px)
MAX_SIZE = 8192


# --------------------------------------------------------------------------------------------
# Rendering
# --------------------------------------------------------------------------------------------

class _Frames:
    """A ``mujoco.Renderer`` plus camera; renders one frame of ``data`` with an overlay."""

    def __init__(self, model: mujoco.MjModel, width: int, height: int,
                 camera: mujoco.MjvCamera | str | int | None, qpos_for_framing: np.ndarray | None,
                 points: np.ndarray | None = None):
        _check_size(width, height)
        ensure_egl()
        if model.vis.global_.offwidth < width or model.vis.global_.offheight < height:
            model.vis.global_.offwidth = max(width, model.vis.global_.offwidth)
            model.vis.global_.offheight = max(height, model.vis.global_.offheight)
        self.model = model
        self.renderer = mujoco.Renderer(model, height=height, width=width)
        self.camera = camera if camera is not None else frame_camera(
            model, qpos_for_framing, aspect=width / height, points=points)

    def render(self, data: mujoco.MjData, overlay: Overlay | None) -> np.ndarray:
        self.renderer.update_scene(data, camera=self.camera)
        if overlay is not None:
            _decorate(self.model, self.renderer.scene, overlay)
        planes_out_of_shadow_map(self.renderer.scene)
        frame = self.renderer.render()
        return draw_text(frame, overlay.text) if overlay is not None else frame

    def close(self) -> None:
        self.renderer.close()


@validate.internal(MUJOCO_STATE)
def render_states(model: mujoco.MjModel, qpos: np.ndarray,
                  overlays: Sequence[Overlay | None] | Callable[[int, mujoco.MjData], Overlay | None]
                  | None = None, *, width: int = 320, height: int = 240,
                  camera: mujoco.MjvCamera | str | int | None = None,
                  frame_points: np.ndarray | None = None) -> np.ndarray:
    """Render one frame per state.

    Args:
        model: the model.
        qpos: (T, nq) generalized positions, one per frame (pick them with :func:`frame_indices`).
        overlays: one :class:`Overlay` per frame, or a function ``(frame index, data) -> Overlay``
            called after the state is set (forward kinematics done), or ``None``.
        width, height: frame size in pixels (even).
        camera: a camera (``MjvCamera``, or a model camera's name or id); ``None`` frames the
            whole motion with :func:`frame_camera`.
        frame_points: (k, 3) extra world points (m) the automatic camera keeps in view.

    Returns:
        (T, height, width, 3) uint8 frames.
    """
    q = np.atleast_2d(np.asarray(qpos, float))
    if q.shape[1] != model.nq:
        raise InvalidParameterError(f"render_states: qpos must be (T, nq={model.nq}); got {q.shape}")
    if overlays is not None and not callable(overlays) and len(overlays) != len(q):
        raise InvalidParameterError(
            f"render_states: {len(overlays)} overlays for {len(q)} states; give one per state")
    fr = _Frames(model, width, height, camera, q, frame_points)
    data = mujoco.MjData(model)
    frames = []
    try:
        for k, row in enumerate(q):
            data.qpos[:] = row
            mujoco.mj_forward(model, data)
            ov = overlays(k, data) if callable(overlays) else None if overlays is None else overlays[k]
            frames.append(fr.render(data, ov))
    finally:
        fr.close()
    return np.stack(frames)


@validate.internal(MUJOCO_STATE)
@dataclass
class VideoRecorder:
    """Captures frames from a running simulation at a fixed video rate.

    Call :meth:`capture` after every step (or as often as you like): it renders only when the
    sim time has reached the next frame time, so the video plays at ``speed`` sim seconds per
    video second whatever the timestep. ``overlay`` may be an :class:`Overlay` or a function
    ``data -> Overlay`` (evaluated only for captured frames).

    Args:
        model: the model being simulated.
        width, height: frame size in pixels (even).
        fps: playback frames per second.
        speed: sim seconds per video second (1 real time, 0.1 ten times slower).
        camera: as in :func:`render_states`; ``None`` frames ``frame_qpos`` (default: the
            model's state at the first capture).
        frame_qpos: (T, nq) states whose extent the automatic camera must show.
        frame_points: (k, 3) extra world points (m) the automatic camera keeps in view.
    """

    model: mujoco.MjModel
    width: int = 640
    height: int = 480
    fps: float = 30.0
    speed: float = 1.0
    camera: mujoco.MjvCamera | str | int | None = None
    frame_qpos: np.ndarray | None = None
    frame_points: np.ndarray | None = None
    frames: list[np.ndarray] = field(default_factory=list)
    _next_t: float | None = None
    _fr: _Frames | None = None

    def __post_init__(self) -> None:
        _check_timing(self.fps, self.speed)
        _check_size(self.width, self.height)

    @validate.internal("called after every step with the loop's own MjData")
    def capture(self, data: mujoco.MjData,
                overlay: Overlay | Callable[[mujoco.MjData], Overlay | None] | None = None) -> bool:
        """Render a frame if one is due at ``data.time``; return whether one was rendered."""
        if self._next_t is not None and data.time + 1e-12 < self._next_t:
            return False
        if self._fr is None:
            framing = self.frame_qpos if self.frame_qpos is not None else data.qpos.copy()
            self._fr = _Frames(self.model, self.width, self.height, self.camera, framing,
                               self.frame_points)
            self.camera = self._fr.camera  # later segments keep this framing
        if self._next_t is None:
            self._next_t = data.time
        ov = overlay(data) if callable(overlay) else overlay
        self.frames.append(self._fr.render(data, ov))
        self._next_t += self.speed / self.fps
        return True

    @validate.internal("called by legval's video writers between segments (it checks a new speed itself)")
    def new_segment(self, model: mujoco.MjModel | None = None, speed: float | None = None) -> None:
        """Start a new segment: the next :meth:`capture` renders at once, on the segment's own
        clock (e.g. a fresh ``MjData`` starting at t = 0), of ``model`` if given (a rebuilt
        model of the same system), at ``speed`` if given (e.g. slow motion for a fast event);
        the camera and the frames so far are kept."""
        if speed is not None:
            _check_timing(self.fps, speed)
            self.speed = speed
        if model is not None and model is not self.model:
            if self._fr is not None:
                self._fr.close()
                self._fr = None
            self.model = model
        self._next_t = None

    @validate.self_checked
    def write(self, path: str | os.PathLike) -> Path:
        """Write the captured frames as MP4 (H.264) and release the renderer."""
        if self._fr is not None:
            self._fr.close()
            self._fr = None
        if not self.frames:
            raise InvalidParameterError("VideoRecorder.write: no frame was captured")
        return write_video(path, np.stack(self.frames), self.fps)


@validate.self_checked
def write_video(path: str | os.PathLike, frames: np.ndarray, fps: float) -> Path:
    """Write (T, H, W, 3) uint8 frames to ``path`` (MP4, H.264) with imageio-ffmpeg's ffmpeg."""
    import mediapy

    path = validate.writable_file("write_video: path", path)
    try:
        frames = np.asarray(frames)
    except (TypeError, ValueError):
        raise InvalidParameterError(f"write_video: frames must be a (T>0, H, W, 3) array; got "
                                    f"{validate.typed(frames)}") from None
    if frames.dtype.kind not in "iuf" or frames.ndim != 4 or frames.shape[-1] != 3 or len(frames) == 0:
        raise InvalidParameterError(f"write_video: frames must be a (T>0, H, W, 3) array of pixels; got "
                                    f"shape {frames.shape}, dtype {frames.dtype}")
    _check_timing(fps, 1.0)
    _check_size(frames.shape[2], frames.shape[1])
    _ffmpeg()
    with atomic.temporary(path) as tmp:  # the suffix kept: ffmpeg picks the container from it
        mediapy.write_video(tmp, frames, fps=fps)
    return path


@validate.self_checked
def read_video(path: str | os.PathLike) -> tuple[np.ndarray, float]:
    """Decode an MP4 into ((T, H, W, 3) uint8 frames, fps).

    Uses ``imageio_ffmpeg.read_frames``: ``mediapy.read_video`` 1.2.7 passes ``-vsync``, which
    the ffmpeg 9 shipped by imageio-ffmpeg no longer accepts ("Unrecognized option 'vsync'").
    """
    import imageio_ffmpeg

    if not isinstance(path, str | os.PathLike) or not Path(path).is_file():
        raise InvalidParameterError(f"read_video: path must name a video file; got {validate.typed(path)}")
    try:
        gen = imageio_ffmpeg.read_frames(str(path))
        meta = next(gen)
        w, h = meta["size"]
        frames = [np.frombuffer(b, np.uint8).reshape(h, w, 3) for b in gen]
    except (OSError, RuntimeError, StopIteration, KeyError, ValueError) as exc:
        raise InvalidParameterError(f"read_video: {str(path)!r} is not a readable video: {exc}") from None
    return (np.stack(frames) if frames else np.zeros((0, h, w, 3), np.uint8)), float(meta["fps"])


# --------------------------------------------------------------------------------------------
# The --video option of the experiment commands
# --------------------------------------------------------------------------------------------

@validate.internal("an argparse parser of the legval CLI")
def add_video_argument(parser: argparse.ArgumentParser) -> None:
    """Add ``--video PATH``, ``--video-speed`` and ``--video-size`` to an experiment command."""
    g = parser.add_argument_group("video")
    g.add_argument("--video", metavar="PATH", default=None,
                   help="also write an MP4 of a representative run to PATH, headless (EGL) (default: none)")
    g.add_argument("--video-speed", type=_positive_real, default=None, metavar="S",
                   help="sim seconds per video second (1 = real time, 0.1 = 10x slow motion; "
                        "default: the command's choice)")
    g.add_argument("--video-size", default="640x480", metavar="WxH",
                   help="frame size in pixels, even numbers (default: %(default)s)")


def _positive_real(text: str) -> float:
    """argparse ``type`` of ``--video-speed``: a finite real > 0."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a real number; got {text!r}") from None
    if not (math.isfinite(value) and value > 0):
        raise argparse.ArgumentTypeError(f"must be a finite number > 0; got {text!r}")
    return value


@validate.self_checked
def parse_video_size(text: object) -> tuple[int, int]:
    """(width, height) from ``"WxH"`` (e.g. ``"640x480"``), checked as the renderer needs.

    Raises:
        InvalidParameterError: not two integers joined by ``x``, or a size the renderer refuses.
    """
    try:
        w, h = (int(v) for v in str(text).lower().split("x"))
    except ValueError:
        raise InvalidParameterError(f"--video-size must be WxH, e.g. 640x480; got {text!r}") from None
    _check_size(w, h)
    return w, h


@validate.internal("the argparse namespace of the legval CLI")
def video_options(args: argparse.Namespace) -> dict | None:
    """The keyword arguments for a ``video_*`` function from the parsed ``--video`` options,
    or ``None`` when no video was asked for."""
    path = getattr(args, "video", None)
    if not path:
        return None
    w, h = parse_video_size(args.video_size)
    opts = {"path": path, "width": w, "height": h}
    if args.video_speed is not None:
        _check_timing(30.0, args.video_speed)
        opts["speed"] = args.video_speed
    return opts
