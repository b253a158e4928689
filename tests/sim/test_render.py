"""Headless rendering (sim/render.py): frames are not blank, change over time, overlays show,
the camera frames the whole motion, MP4s decode to the frames written, the EGL choice holds
whatever the import order."""

from __future__ import annotations

import os
import subprocess
import sys

import mujoco
import numpy as np
import pytest
from numpy.testing import assert_array_equal

from legval.sim.render import (
    Arrow,
    FrictionCone,
    Overlay,
    VideoRecorder,
    frame_camera,
    frame_indices,
    read_video,
    render_states,
    write_video,
)
from legval.theory.errors import InvalidParameterError

W, H = 160, 120  # px: small frames keep the tests fast

#: a pendulum swinging in the y-z plane (hinge about x) above a floor: a planar system like the
#: papers' leg and biped
PENDULUM = """
<mujoco><option timestep="0.002"/>
  <worldbody><light pos="0 0 2"/>
    <geom name="floor" type="plane" size="1 1 0.1" rgba=".8 .8 .8 1"/>
    <body name="link" pos="0 0 0.5"><joint name="hinge" type="hinge" axis="1 0 0"/>
      <geom name="rod" type="capsule" fromto="0 0 0 0 0 -0.3" size="0.02" rgba=".2 .3 .8 1"/>
      <geom name="bob" type="sphere" pos="0 0 -0.3" size="0.04" rgba=".2 .3 .8 1"/>
    </body>
  </worldbody>
</mujoco>"""


@pytest.fixture(scope="module")
def model() -> mujoco.MjModel:
    return mujoco.MjModel.from_xml_string(PENDULUM)


def _swing(model: mujoco.MjModel, n: int = 5) -> np.ndarray:
    return np.linspace(-1.2, 1.2, n)[:, None]  # rad: hinge angles, one per frame


def test_frames_not_blank_and_change_over_time(model):
    frames = render_states(model, _swing(model), width=W, height=H)
    assert frames.shape == (5, H, W, 3) and frames.dtype == np.uint8
    # A blank (uniform) frame has std 0; the lit floor, the dark sky and the link give tens of
    # grey levels. 10 separates "something drawn" from sensor-like noise with a wide margin.
    stds = frames.reshape(5, -1).std(axis=1)
    assert np.all(stds > 10), f"pixel std per frame {stds}: a frame is blank"
    # The link moves by 2.4 rad between the first and last frames: thousands of pixels change.
    changed = np.any(frames[0] != frames[-1], axis=-1).mean()
    assert changed > 0.01, f"only {changed:.4f} of pixels changed between first and last frame"


def test_camera_keeps_every_geom_in_view(model):
    """The automatic camera shows the bob at both extremes of the swing, away from the edges."""
    q = _swing(model)
    cam = frame_camera(model, q, aspect=W / H)
    bob = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "bob")
    r = mujoco.Renderer(model, H, W)
    r.enable_segmentation_rendering()
    d = mujoco.MjData(model)
    try:
        for row in q[[0, -1]]:
            d.qpos[:] = row
            mujoco.mj_forward(model, d)
            r.update_scene(d, camera=cam)
            seg = r.render()[..., 0]
            ys, xs = np.nonzero(seg == bob)
            # the bob (radius 4 cm) must be fully visible: some pixels, none on the border row/column
            assert len(xs) > 20, f"the bob is not visible at q = {row} rad ({len(xs)} px)"
            assert xs.min() > 0 and xs.max() < W - 1 and ys.min() > 0 and ys.max() < H - 1, \
                f"the bob touches the frame edge at q = {row} rad"
    finally:
        r.close()


@pytest.mark.parametrize("what", ["arrow", "cone", "highlight", "text"])
def test_each_overlay_changes_the_frame(model, what):
    q = np.array([[0.6]])  # rad
    cam = frame_camera(model, q, aspect=W / H, points=[[0, 0, 0], [0, 0.2, 0.3]])
    bob_pos = [0.0, 0.3 * np.sin(0.6), 0.5 - 0.3 * np.cos(0.6)]  # m: hinge at z = 0.5, length 0.3
    ov = {"arrow": Overlay(arrows=(Arrow(bob_pos, (0, 0.15, 0.0), width=0.01),)),
          "cone": Overlay(cones=(FrictionCone((0, 0, 0), (0, 0, 1), (0, 1, 0), mu=0.5, length=0.2,
                                              width=0.006),)),
          "highlight": Overlay(highlight=("bob",), highlight_rgba=(1, 0, 0, 1)),
          "text": Overlay(text=("F = 12.3 N",))}[what]
    plain, drawn = render_states(model, np.vstack([q, q]), [None, ov], width=W, height=H, camera=cam)
    changed = np.any(plain != drawn, axis=-1).sum()
    # each overlay covers at least a few dozen pixels at 160x120 (a 1 cm-thick, 15 cm arrow, the
    # two 20 cm cone edges, the 4 cm bob, one text line); 20 px is far above rendering jitter (0)
    assert changed > 20, f"the {what} overlay changed only {changed} pixels"
    if what == "highlight":
        red = (drawn[..., 0] > 150) & (drawn[..., 1] < 80) & (drawn[..., 2] < 80)
        assert red.sum() > 20, "the highlighted geom is not drawn in the highlight colour"


def test_rendering_is_deterministic(model):
    a = render_states(model, _swing(model, 3), width=W, height=H)
    b = render_states(model, _swing(model, 3), width=W, height=H)
    assert_array_equal(a, b, err_msg="the same states rendered twice gave different frames")


def test_friction_cone_edges_make_arctan_mu_with_the_normal():
    cone = FrictionCone((0, 0, 0), (0, 0, 2.0), (0, 3.0, 0), mu=0.3)
    e = cone.edges()
    np.testing.assert_allclose(np.linalg.norm(e, axis=1), 1.0, rtol=1e-12, err_msg="edge norms")
    # tan of the half-angle = tangential / normal component = mu (exact up to rounding)
    np.testing.assert_allclose(np.abs(e[:, 1] / e[:, 2]), 0.3, rtol=1e-12, err_msg="edge slope vs mu")


@pytest.mark.parametrize("speed,expected", [(1.0, 31), (0.25, 121), (4.0, 8)],
                         ids=["real-time", "slow-motion-4x", "fast-4x"])
def test_frame_indices_play_at_speed(speed, expected):
    t = np.arange(1001) * 1e-3  # s: 1 s sampled at 1 kHz
    idx = frame_indices(t, fps=30, speed=speed)
    # 1 s of sim at `speed` sim-s per video-s and 30 fps = 30/speed frames, plus the first
    assert len(idx) == expected
    # frame k shows sim time k*speed/30 to within one sample (1 ms)
    np.testing.assert_allclose(t[idx], np.arange(expected) * speed / 30, atol=1e-3 + 1e-12,
                               err_msg="sim time of each frame")


def test_recorder_writes_an_mp4_with_every_frame(model, tmp_path):
    d = mujoco.MjData(model)
    d.qpos[0] = 1.0
    rec = VideoRecorder(model, W, H, fps=25, speed=0.5, frame_qpos=np.array([[-1.0], [1.0]]))
    while d.time < 0.2 - 1e-9:  # s
        mujoco.mj_step(model, d)
        rec.capture(d, lambda dd: Overlay(text=(f"t = {dd.time:.3f} s",)))
    # 0.2 s of sim at 0.5 sim-s per video-s and 25 fps: a frame every 0.02 s of sim -> 10 frames
    # (the first at the first step); the dt of 2 ms divides 0.02 s
    assert len(rec.frames) == 10
    path = rec.write(tmp_path / "pendulum.mp4")
    frames, fps = read_video(path)
    assert frames.shape == (10, H, W, 3), f"decoded {frames.shape}"
    assert fps == 25.0
    # H.264 is lossy: the decoded frames match the rendered ones to a mean of a few grey levels
    err = np.abs(frames.astype(float) - np.stack(rec.frames)).mean()
    assert err < 8, f"decoded frames differ from the rendered ones by {err:.1f} grey levels on average"


@pytest.mark.parametrize("bad", [
    lambda m: render_states(m, np.zeros((2, 1)), width=161, height=120),
    lambda m: render_states(m, np.zeros((2, 3))),
    lambda m: render_states(m, np.zeros((2, 1)), [None]),
    lambda m: VideoRecorder(m, fps=0),
    lambda m: VideoRecorder(m, speed=-1),
    lambda m: frame_indices(np.array([0.0, -1.0]), 30),
    lambda m: write_video("x.mp4", np.zeros((0, 16, 16, 3), np.uint8), 30),
    lambda m: render_states(m, np.zeros((1, 1)), [Overlay(highlight=("no-such-geom",))], width=W, height=H),
], ids=["odd-width", "qpos-shape", "overlay-count", "fps-zero", "speed-negative", "t-decreasing",
        "no-frames", "unknown-geom"])
def test_bad_input_is_a_typed_error(model, bad):
    with pytest.raises(InvalidParameterError):
        bad(model)


_SNIPPET = """
import os, numpy as np
{first}
from legval.sim.render import render_states
import mujoco
m = mujoco.MjModel.from_xml_string('''<mujoco><worldbody><light pos="0 0 2"/>
<geom type="box" size=".1 .1 .1"/></worldbody></mujoco>''')
f = render_states(m, np.zeros((1, 0)), width=32, height=32)
print(os.environ.get("MUJOCO_GL"), f.std() > 1)
"""


@pytest.mark.parametrize("first", ["", "import mujoco"], ids=["sim-first", "mujoco-first"])
def test_headless_without_mujoco_gl_or_display(first):
    """With MUJOCO_GL and DISPLAY unset, rendering works whether mujoco or sim is imported first."""
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "DISPLAY", "WAYLAND_DISPLAY",
                                                            "PYOPENGL_PLATFORM")}
    out = subprocess.run([sys.executable, "-c", _SNIPPET.format(first=first)], env=env,
                         capture_output=True, text=True, timeout=120)
    assert out.returncode == 0, out.stderr[-2000:]
    # sim sets MUJOCO_GL=egl in both orders; when mujoco came first (and so chose GLFW, which
    # needs a display), ensure_egl() switched the renderer to EGL: the frame is still drawn
    assert out.stdout.strip().splitlines()[-1] == "egl True", out.stdout


def test_arrow_tip_is_where_asked():
    """An arrow from a to b spans the same image rows as a thin capsule from a to b."""
    xml = """<mujoco><visual><headlight ambient="1 1 1" diffuse="0 0 0" specular="0 0 0"/></visual>
      <worldbody><geom type="sphere" pos="0 0 0.5" size="0.001" rgba="0 0 0 1"/></worldbody></mujoco>"""
    m = mujoco.MjModel.from_xml_string(xml)
    cam = frame_camera(m, np.zeros((1, 0)), points=[[0, -0.3, -0.1], [0, 0.3, 0.6]], elevation=0)
    spans = []
    for ov in (Overlay(arrows=(Arrow((0, 0, 0), (0, 0, 0.4), rgba=(1, 0, 0, 1), width=0.01),)),
               Overlay(cones=(FrictionCone((0, 0, 0), (0, 0, 1), (0, 1, 0), mu=1e-9, length=0.4,
                                           rgba=(1, 0, 0, 1), width=0.002),))):
        f = render_states(m, np.zeros((1, 0)), [ov], width=320, height=240, camera=cam)[0].astype(int)
        rows = np.nonzero(((f[..., 0] > 100) & (f[..., 1] < 60)).any(axis=1))[0]
        spans.append(rows.max() - rows.min())
    # 0.4 m is ~80 px here; the arrow's pointed tip loses a few rows to the colour threshold, the
    # capsule gains its 2 mm caps: 8 % (~6 px). A half-length arrow (MuJoCo's raw size) is 50 % off.
    np.testing.assert_allclose(spans[0], spans[1], rtol=0.08, err_msg="arrow length in pixels vs capsule")
