"""The drawing settings of models/biped.xml, models/two_link_leg.xml and models/biped_3d.xml
against MuJoCo's defaults: the same physics to the bit, shadow texels finer than a pixel (or the
default's), and frames that differ only in a few shadow-edge pixels (and, for the spatial walker,
in the default's specks of shadow acne on the far floor).

The settings: the floor's render grid (a plane's third size: the spacing of the quads it is
drawn with; collisions treat a plane as infinite) at 0.25 m (biped, spatial walker) and 0.1 m
(leg) instead of 0.01 m (a flat floor under a directional light is lit alike on every quad), and
the directional light's shadow map smaller than the default 4096² texels (the leg's 2048² over the
default width; the biped's 1536² over 1534/4094 of it, which keeps the default texel and still
holds the shadow of the body laid flat at a lift-off); the spatial walker's light follows its
centre of mass with a 1024² map over 1022/4094 of the default width (the default texel again).
docs/performance.md has the times per frame.

The renderer (sim.render) also leaves planes out of the shadow maps: the last tests check that
this only ever takes shadow away, in specks.
"""

from __future__ import annotations

import mujoco
import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal
from scipy import ndimage

from legval.models import model_path
from legval.sim.render import frame_camera, planes_out_of_shadow_map, render_states

#: (MJCF file, plane geom, joints set per state and the half-range of their values (rad or m))
MODELS = {
    "biped": ("biped.xml", "floor", {"body_y": 0.05, "body_z": 0.02, "theta": 0.4, "hip1": 0.5,
                                     "hip2": 0.5, "knee1": 0.03, "knee2": 0.03}),
    "leg": ("two_link_leg.xml", "plane", {"hip": 1.2, "knee": 1.5}),
    "spatial": ("biped_3d.xml", "floor", {"hip1_x": 0.3, "hip1_y": 0.3, "hip2_x": 0.3, "hip2_y": 0.3,
                                          "knee1": 0.05, "knee2": 0.05}),
}
#: the planar models (the spatial walker's frames have their own test)
PLANAR = ["biped", "leg"]


def _models(name: str) -> tuple[mujoco.MjModel, mujoco.MjModel, dict[str, float]]:
    """(the MJCF's model, the same with MuJoCo's default drawing settings, the joints to vary)."""
    file, plane, joints = MODELS[name]
    model = mujoco.MjModel.from_xml_path(model_path(file))
    default = mujoco.MjModel.from_xml_path(model_path(file))
    default.geom_size[default.geom(plane).id][2] = 0.01  # m: what the MJCFs had before
    default.vis.quality.shadowsize, default.vis.map.shadowclip = 4096, 1.0  # MuJoCo's defaults
    default.light_mode[:] = mujoco.mjtCamLight.mjCAMLIGHT_FIXED
    assert model.vis.quality.shadowsize < 4096, "the MJCF draws with the default settings: nothing is tested"
    return model, default, joints


def _states(model: mujoco.MjModel, joints: dict[str, float], n: int) -> np.ndarray:
    rng = np.random.default_rng(7)
    q = np.tile(model.qpos0, (n, 1))
    for name, span in joints.items():
        q[:, model.jnt_qposadr[model.joint(name).id]] += rng.uniform(-span, span, n)
    return q


def _texel(m: mujoco.MjModel) -> float:
    """The shadow map's texel (m): MuJoCo's glOrtho spans ±extent·shadowclip onto a viewport of
    shadowsize − 2 texels."""
    return 2 * m.stat.extent * m.vis.map.shadowclip / (m.vis.quality.shadowsize - 2)


@pytest.mark.parametrize("name", ["biped", "spatial"])
def test_the_shadow_texel_is_the_default_one(name: str) -> None:
    """Half (a quarter of) the width on half (a quarter of) the map: the same texel (shadowclip is
    stored as float32: 1e-7)."""
    model, default, _ = _models(name)
    assert_allclose(_texel(model), _texel(default), rtol=1e-7, err_msg=f"the {name}'s shadow texel (m)")


@pytest.mark.parametrize("name", PLANAR, ids=PLANAR)
def test_a_shadow_texel_is_at_most_half_a_pixel(name: str) -> None:
    """At the automatic camera of a 640x480 video of the model at rest (the videos frame the motion,
    which only widens the view), at least two texels fall on a pixel's width, so a shadow edge
    keeps the pixel's sharpness."""
    model, _, _ = _models(name)
    cam = frame_camera(model, None, aspect=640 / 480)
    pixel = 2 * cam.distance * np.tan(np.deg2rad(model.vis.global_.fovy) / 2) / 480  # m at the look-at point
    assert _texel(model) <= pixel / 2, f"{name}: shadow texel {_texel(model):.3g} m, pixel {pixel:.3g} m"


def _changed_pixels(model: mujoco.MjModel, default: mujoco.MjModel, q: np.ndarray) -> np.ndarray:
    """Per state, the pixels of a 640x480 frame that the default drawing colours otherwise."""
    frames = render_states(model, q, width=640, height=480)
    assert frames.reshape(len(q), -1).std(axis=1).min() > 10, "a frame is blank: nothing compared"
    changed = np.any(frames != render_states(default, q, width=640, height=480), axis=-1)
    return changed.reshape(len(q), -1).sum(axis=1)


@pytest.mark.parametrize("name", PLANAR, ids=PLANAR)
def test_frames_differ_from_the_default_drawing_only_at_a_few_pixels(name: str) -> None:
    """Six random poses at the videos' 640x480. Measured here (Mesa llvmpipe): the report's video
    frames of these models differ from the defaults' in about 4 (biped: 305 frames, at most 9) and
    10 (leg: 103 frames, at most 24) pixels a frame, at shadow edges, where a texel on the other
    side of a rounding flips a pixel; these random poses in 2 to 8. The bound, 0.02 % (61 pixels a
    frame), leaves room for other drivers' rounding; a clipped shadow (the leg's map over half the
    default width) changed 159 in one of these frames."""
    model, default, joints = _models(name)
    share = _changed_pixels(model, default, _states(model, joints, 6)) / (640 * 480)
    assert share.max() <= 2e-4, f"the {name}'s drawing settings changed {share.max():.3%} of a frame's pixels"


def test_the_bipeds_map_holds_the_shadow_of_its_body_laid_flat() -> None:
    """The standing video's lift-off starts at θ = −π/2: the body lies level, reaching farthest from
    the hip, with the legs as in the stand. Six such poses (θ in [−1.9, −1.2] rad) at 640x480 differ
    from the default drawing in 1 to 10 pixels (measured here); a 1024² map over half this width,
    the same texel, cut off the body's shadow there and changed 552 to 627. The bound is the other
    frames' 0.02 % (61 pixels)."""
    model, default, _ = _models("biped")
    key = model.key_qpos[model.key("stand").id]
    i = {n: model.jnt_qposadr[model.joint(n).id] for n in ("theta", "hip1", "hip2")}
    rng = np.random.default_rng(3)
    q = np.tile(key, (6, 1))
    q[:, i["theta"]] = rng.uniform(-1.9, -1.2, len(q))
    for hip in ("hip1", "hip2"):  # each leg at its absolute angle in the stand, ±0.1 rad
        q[:, i[hip]] = key[i["theta"]] + key[i[hip]] - q[:, i["theta"]] + rng.uniform(-0.1, 0.1, len(q))
    worst = int(_changed_pixels(model, default, q).max())
    assert worst <= 61, f"the biped's map changed {worst} pixels of a lift-off frame: its shadow is cut off"


@pytest.mark.parametrize("name", MODELS, ids=MODELS)
def test_the_drawing_settings_do_not_touch_the_physics(name: str) -> None:
    """500 steps under the same constant ctrl from the same state give the same bits."""
    model, default, joints = _models(name)
    runs = []
    for m in (model, default):
        d = mujoco.MjData(m)
        d.qpos[:] = _states(m, joints, 1)[0]
        d.ctrl[:] = np.linspace(-0.5, 0.5, m.nu)
        mujoco.mj_step(m, d, nstep=500)
        runs.append(np.concatenate([d.qpos, d.qvel, d.qacc, [d.ncon]]))
    assert_array_equal(runs[0], runs[1], err_msg=f"the {name}'s drawing settings changed the physics")


def _largest_patch(mask: np.ndarray) -> int:
    """Pixels in the largest connected patch of a frame's boolean ``mask`` (0 if none is set)."""
    labels, n = ndimage.label(mask)
    return int(np.bincount(labels.ravel())[1:].max()) if n else 0


def _spatial_camera(model: mujoco.MjModel) -> mujoco.MjvCamera:
    """The spatial walk's video camera (experiments.biped.video.spatial_video)."""
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_TRACKING
    cam.trackbodyid = model.body("torso").id
    cam.distance, cam.azimuth, cam.elevation = 2.2, -120.0, -15.0
    return cam


def test_the_spatial_walkers_frames_keep_its_shadows_and_lose_only_specks() -> None:
    """Six random poses of the walker up to 6 m along its walk from the origin (beyond the tracked
    map's ±2.5 m: a light that did not follow would lose the shadows there), drawn by the video's
    camera at 640x480. Shadowed pixels are those darker than in the same frame drawn without
    shadows. (a) The walker's own shadow (the largest connected shadowed patch; 276-428 pixels in
    the default drawing of these poses) keeps at least 90 % of its default size (measured 97-107 %).
    (b) The pixels the new drawing shadows and the default's does not: on the report's 88 frames
    36 a frame on average, 62 at most, in these poses 12-41, at shadow edges (the map's texels move
    with the body instead of sitting at fixed points of the floor); bound 0.04 % (123), twice the
    largest. (c) What the default shadows and the new drawing does not is the default's shadow acne
    on the far floor: specks of at most 64 connected pixels on the report's frames. Since the
    renderer leaves the floor out of both maps there is no acne left to lose, and what is lost
    is shadow-edge pixels, at most 5 connected here (the walker's own shadow 282-457 pixels, the
    default's 276-428, added 12-40); bound 100, a third of the walker's shadow. The report-frame
    figures were measured before the floor was left out of the maps."""
    model, default, joints = _models("spatial")
    q = _states(model, joints, 6)
    q[:, 0] += np.linspace(-6.0, 6.0, len(q))  # m: the free joint's x, along the walk
    frames, old = (render_states(m, q, width=640, height=480, camera=_spatial_camera(m)).astype(int)
                   for m in (model, default))
    plain = mujoco.MjModel.from_xml_path(model_path("biped_3d.xml"))
    plain.light_castshadow[:] = 0
    lit = render_states(plain, q, width=640, height=480, camera=_spatial_camera(plain)).astype(int)
    new_shadow, old_shadow = (f.sum(-1) < lit.sum(-1) for f in (frames, old))

    for k in range(len(q)):
        own, own_default = _largest_patch(new_shadow[k]), _largest_patch(old_shadow[k])
        assert own_default > 200, f"pose {k}: the default drawing shows no shadow of the walker"
        assert own >= 0.9 * own_default, f"pose {k}: the walker's shadow {own} px against {own_default}"
        added = int((new_shadow[k] & ~old_shadow[k]).sum())
        assert added <= 123, f"pose {k}: the new drawing shadows {added} pixels the default leaves lit"
        lost = _largest_patch(old_shadow[k] & ~new_shadow[k])
        assert lost <= 100, f"pose {k}: a shadow of {lost} connected pixels is gone, not a speck"


def _frames_with_planes(model: mujoco.MjModel, q: np.ndarray, camera: mujoco.MjvCamera,
                        in_map: bool) -> np.ndarray:
    """640x480 frames of the states ``q`` with the planes drawn into the shadow map (MuJoCo's own
    drawing) or left out of it (:func:`planes_out_of_shadow_map`, as sim.render draws)."""
    renderer = mujoco.Renderer(model, 480, 640)
    data = mujoco.MjData(model)
    frames = []
    try:
        for row in q:
            data.qpos[:] = row
            mujoco.mj_forward(model, data)
            renderer.update_scene(data, camera=camera)
            if not in_map:
                assert planes_out_of_shadow_map(renderer.scene) == 1, "the model's one plane was not found"
            frames.append(renderer.render())
    finally:
        renderer.close()
    return np.stack(frames).astype(int)


@pytest.mark.parametrize("drawing", ["mjcf", "default"])
@pytest.mark.parametrize("name", MODELS, ids=MODELS)
def test_leaving_the_planes_out_of_the_shadow_map_only_takes_away_specks_of_shadow(
        name: str, drawing: str) -> None:
    """Six random poses per model, with the MJCF's drawing settings and MuJoCo's defaults, drawn
    with the planes in the shadow map and out of it. A plane has nothing behind it to shadow, so
    (a) no pixel gets darker without it (summed over the channels), and (b) what gets lighter is
    the plane's self-shadowing ("acne"), in specks: measured here, none on the biped, one pixel
    in one leg pose, 1-2 on the spatial walker, and on the spatial walker's default drawing (its
    far floor in a 4096² map over ±10 m) 223-550 pixels a frame, in specks of at most 32
    connected pixels. The bound on a speck, 64, is a fifth of the smallest shadow of a body in
    these frames (the spatial walker's, 276 pixels); (c) with the MJCF's settings at most 61
    pixels a frame (0.02 %, the other drawing tests' bound) change; (d) the spatial walker's
    default drawing loses at least 100 pixels of acne a frame: the plane really is out of the
    map."""
    model, default, joints = _models(name)
    m = model if drawing == "mjcf" else default
    q = _states(m, joints, 6)
    if name == "spatial":
        q[:, 0] += np.linspace(-6.0, 6.0, len(q))  # m: along the walk, as the test above
        camera = _spatial_camera(m)
    else:
        camera = frame_camera(m, q, aspect=640 / 480)
    with_planes, without = (_frames_with_planes(m, q, camera, in_map) for in_map in (True, False))
    assert with_planes.reshape(len(q), -1).std(axis=1).min() > 10, "a frame is blank: nothing compared"
    darker = (without.sum(-1) < with_planes.sum(-1)).sum()
    assert darker == 0, f"{name} ({drawing}): {darker} pixels darker without the planes in the shadow map"
    changed = np.any(with_planes != without, axis=-1)
    for k in range(len(q)):
        speck = _largest_patch(changed[k])
        assert speck <= 64, f"{name} ({drawing}), pose {k}: {speck} connected pixels lost their shadow"
        if drawing == "mjcf":
            assert changed[k].sum() <= 61, f"{name}, pose {k}: {changed[k].sum()} pixels changed"
        elif name == "spatial":
            assert changed[k].sum() >= 100, f"pose {k}: the far floor's acne stayed ({changed[k].sum()} px)"
