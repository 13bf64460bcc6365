"""Dense refinement: bias on known deformations, occlusion, its own error estimate, and the
shortcuts of a tracked tag (pixels chosen again, a still frame's first step)."""

from pathlib import Path

import numpy as np
from tracking_fixtures.variant import example_variant

import tracking.dense as dense_module
from tracking.demo import camera_T_tag_deformed
from tracking.dense import FLAT_BAND, RESELECT_PX, SLOPE
from tracking.geometry import invert, make_transform, rotation_x, rotation_z, vector_from_transform
from tracking.pose import PoseEstimator, TrackerSettings
from tracking.render import RenderOptions, project, render_tag
from tracking.variant import load_variant

EXPORTED = Path(__file__).resolve().parents[1] / "exports" / "default"
# A face-on edge is quantised to 1 / 36 px by 6 x 6 samples, a false tilt larger than the
# 0.01 deg asked for: the pixels an edge crosses get 24 x 24.
EXACT = RenderOptions(blur_px=0.8, supersample=6, edge_supersample=24)


def _variant():
    return load_variant(EXPORTED) if (EXPORTED / "tracker.yaml").is_file() else example_variant()


def _connector(variant, camera_T_tag):
    return variant.flange_T_camera @ camera_T_tag @ invert(variant.connector_T_tag)


def _signal(variant, camera_T_tag, rest):
    """dT of DESIGN.md: the connector's motion from its rest pose, (mm, deg)."""
    return vector_from_transform(invert(rest) @ _connector(variant, camera_T_tag))


def _image(variant, deformation, options, seed=0):
    pose = camera_T_tag_deformed(variant, np.asarray(deformation, dtype=float))
    return render_tag(variant.board, variant.camera, pose, options, np.random.default_rng(seed))


def test_known_deformations_come_out_without_bias():
    """Noise-free frames, so what is left is the method's bias: within 0.01 mm and 0.01 deg
    on steps of 2 mm and 3 deg, the axes where the lever from tag to connector turns the
    tag's weakly seen tilt into millimetres."""
    variant = _variant()
    estimator = PoseEstimator(variant)
    rest_result = estimator.estimate(_image(variant, np.zeros(6), EXACT))
    assert rest_result.valid
    rest = _connector(variant, rest_result.camera_T_tag)  # zeroed, as the tracker does
    for step in ([2, 0, 0, 0, 0, 0], [0, 0, -2, 0, 0, 0], [0, 0, 0, 3, 0, 0], [0, 0, 0, 0, -3, 0]):
        result = estimator.estimate(_image(variant, step, EXACT))
        assert result.valid
        error = _signal(variant, result.camera_T_tag, rest) - np.array(step)
        assert np.abs(error[:3]).max() < 0.01, f"step {step}: {error.round(4)}"
        assert np.abs(error[3:]).max() < 0.01, f"step {step}: {error.round(4)}"


def test_predicted_sigma_matches_the_spread_over_frames():
    """Each valid frame carries the 1-sigma its fit measures for the signal. Over frames at
    rest it must neither promise better than the spread actually seen nor be uselessly
    cautious (24 frames: a spread is known to about 15 %)."""
    variant = example_variant()
    estimator = PoseEstimator(variant)
    options = RenderOptions(blur_px=0.8, noise_sigma=2.0)
    results = [
        estimator.estimate(_image(variant, np.zeros(6), options, seed)) for seed in range(24)
    ]
    assert all(result.valid for result in results)
    rest = variant.flange_T_connector_rest
    signals = np.array([_signal(variant, result.camera_T_tag, rest) for result in results])
    predicted = np.median([result.signal_sigma for result in results], axis=0)
    measured = signals.std(axis=0, ddof=1)
    ratio = measured / predicted
    assert np.all((ratio > 0.6) & (ratio < 1.4)), ratio.round(2)


def test_occluded_tag_is_refined_on_everything_the_occluder_leaves():
    """40 % of the tag hidden from each of four sides: the fit grows from the cells the seen
    corners vouch for to every cell it explains, and stays within 0.05 mm and 0.05 deg. The
    sigma gate (off here, to see every fit) passes most such frames, not all. On a board
    with corners to spare: the default's 3 x 3 board has four and needs them all."""
    variant = example_variant()
    rest = variant.flange_T_connector_rest
    deformation = np.array([0.6, -0.4, -1.0, 1.0, -1.5, 2.0])
    passed_gate = 0
    for angle in (20.0, 110.0, 200.0, 290.0):
        options = RenderOptions(
            blur_px=0.8, noise_sigma=2.0, supersample=6, edge_supersample=24, occlusion=0.4,
            occlusion_angle_deg=angle,
        )  # fmt: skip
        image = _image(variant, deformation, options, seed=int(angle))
        ungated = PoseEstimator(variant, TrackerSettings(max_sigma_mm=1.0, max_sigma_deg=1.0))
        result = ungated.estimate(image)
        assert result.valid and result.corners < len(ungated.object_corners)
        error = _signal(variant, result.camera_T_tag, rest) - deformation
        assert np.abs(error[:3]).max() < 0.05, f"occluder from {angle} deg: {error.round(4)}"
        assert np.abs(error[3:]).max() < 0.05, f"occluder from {angle} deg: {error.round(4)}"
        passed_gate += PoseEstimator(variant).estimate(image).valid
    assert passed_gate >= 3


def test_pixels_chosen_again_from_the_candidates_are_those_a_whole_pass_chooses():
    """A tag that moved by less than a blur sigma since the last whole pass over its box
    gets its pixels from that pass's candidates: the same edge pixels a whole pass at the
    new pose chooses, and flat ones still flat. In a set of cells there are none: a cell's
    border crosses the edges that run across it, whose pixels move between cells."""
    variant = example_variant()
    dense = PoseEstimator(variant)._dense
    start = variant.camera_T_tag_rest
    made = project(variant.camera, start, dense.outline)
    _, candidates = dense._select(start, made, None)
    for shift_mm, turn_deg in (([0.05, 0.0, 0.0], 0.0), ([0.0, -0.08, 0.0], 0.2),
                               ([0.02, 0.02, -0.1], -0.1), ([0.0, 0.0, 0.0], 0.15)):  # fmt: skip
        pose = start @ make_transform(rotation_z(turn_deg) @ rotation_x(turn_deg), shift_mm)
        outline = project(variant.camera, pose, dense.outline)
        moved = np.abs(outline - made).max()
        assert RESELECT_PX < moved < dense._reselect_px, moved
        again = dense._reselect(pose, candidates)
        whole, _ = dense._select(pose, outline, None)
        np.testing.assert_array_equal(again.edges, whole.edges)
        _, slope = dense._sample(dense._plane_of(pose, again.flat), SLOPE)
        assert np.all(slope < FLAT_BAND * dense.steepest)
        assert len(again.flat) > 0.9 * len(whole.flat)
    cells = np.zeros(len(dense.cells) + 1, bool)
    cells[: len(dense.cells) // 2] = True
    assert dense._select(start, made, cells)[1] is None


def test_a_still_frame_starts_from_the_last_fit_and_ends_where_a_fresh_fit_does(monkeypatch):
    """A still tag's fit starts with the step of the last fit's own Gauss-Newton system and
    needs one linearisation where a fit without it needs two; both end within a tenth of
    the frame's sigma of each other."""
    variant = example_variant()
    options = RenderOptions(blur_px=0.8, noise_sigma=2.0)
    frames = [_image(variant, np.zeros(6), options, seed) for seed in (1, 2, 3)]
    linearised = []
    original = dense_module._linearise
    monkeypatch.setattr(
        dense_module, "_linearise", lambda *a, **k: linearised.append(1) or original(*a, **k)
    )
    results = {}
    for carried in (True, False):
        estimator = PoseEstimator(variant)
        for frame in frames[:2]:
            assert estimator.estimate(frame).valid
        if not carried:
            estimator._dense._linearised = None
        linearised.clear()
        results[carried] = estimator.estimate(frames[2])
        assert results[carried].valid
        assert len(linearised) == (1 if carried else 2), len(linearised)
    rest = variant.flange_T_connector_rest
    apart = _signal(variant, results[True].camera_T_tag, rest) - _signal(
        variant, results[False].camera_T_tag, rest
    )
    assert np.all(np.abs(apart) < 0.1 * results[True].signal_sigma), (
        apart / results[True].signal_sigma
    )
