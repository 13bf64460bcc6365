"""The tracker on images its template model did not make: a plain supersampled homography
warp of OpenCV's own board picture, real photographs turned by a known camera rotation, and
frames that hold no tag at all (issue 16)."""

from dataclasses import replace

import cv2
import numpy as np
import pytest
from test_tracking_dense import _signal, _variant
from tracking_fixtures.generators import (
    Condition,
    opencv_pose,
    photo_camera,
    photo_paths,
    photo_variant,
    rotate_photo,
    warp_frame,
)

from tracking.demo import camera_T_tag_deformed
from tracking.geometry import rotation_angle_deg
from tracking.pose import PoseEstimator, TrackerSettings


def test_frames_of_another_renderer_at_noise_3_are_valid_right_and_within_their_sigma():
    """At least 95 % valid, every valid frame within 0.05 mm and 0.05 deg, and within 4 of
    its own reported sigmas on every axis (the sigma is measured from the frame's residuals,
    so a frame whose error it does not explain fails)."""
    variant = _variant()
    rng = np.random.default_rng(3)
    estimator = PoseEstimator(variant)
    frames, errors, sigmas = 12, [], []
    for _ in range(frames):
        truth = rng.uniform(-1.0, 1.0, 6) * [1.0, 1.0, 1.0, 1.5, 1.5, 1.5]
        image = warp_frame(
            variant, camera_T_tag_deformed(variant, truth), Condition(noise=3.0), rng
        )
        result = estimator.estimate(image)
        if result.valid:
            errors.append(
                _signal(variant, result.camera_T_tag, variant.flange_T_connector_rest) - truth
            )
            sigmas.append(result.signal_sigma)
    assert len(errors) >= 0.95 * frames
    assert not estimator._dense.blur_held  # the fits follow the blur
    errors = np.abs(np.array(errors))
    assert errors[:, :3].max() < 0.05 and errors[:, 3:].max() < 0.05, errors.max(axis=0).round(3)
    z = errors / np.array(sigmas)
    assert z.max() < 4.0, z.max(axis=0).round(1)


@pytest.mark.parametrize("side", ["right", "top"])
def test_frames_of_another_renderer_with_40_percent_occluded_are_valid_and_right(side):
    """A straight-edged grey occluder over 40 % of the default tag's width (or height)
    leaves two of its 3 x 3 board's four corners, too few for a pose of their own: the
    pose rests on the decoded markers' corners, the dense fit on the cells left. At least
    80 % of frames valid, every valid one within 0.5 mm and 0.5 deg, and no NaN."""
    variant = _variant()
    rng = np.random.default_rng(7)
    estimator = PoseEstimator(variant)
    frames, errors = 8, []
    for _ in range(frames):
        truth = rng.uniform(-1.0, 1.0, 6) * [1.0, 1.0, 1.0, 1.5, 1.5, 1.5]
        condition = Condition(occlusion=0.4, occluded_side=side)
        result = estimator.estimate(
            warp_frame(variant, camera_T_tag_deformed(variant, truth), condition, rng)
        )
        assert np.all(np.isfinite(result.camera_T_tag))
        if result.valid:
            errors.append(
                _signal(variant, result.camera_T_tag, variant.flange_T_connector_rest) - truth
            )
    assert len(errors) >= 0.8 * frames
    errors = np.abs(np.array(errors))
    assert errors[:, :3].max() < 0.5 and errors[:, 3:].max() < 0.5, errors.max(axis=0).round(3)


def test_a_tracked_press_with_40_percent_occluded_stays_right_and_within_its_sigma():
    """A slow press (0.07 mm / 0.05 deg a frame) under an occluder over 40 % of the tag:
    after the first frame each fit starts from the cells the last one ended on. Every
    frame valid, within 0.05 mm / 0.05 deg, and within 4 of its own reported sigmas."""
    variant = _variant()
    rng = np.random.default_rng(11)
    estimator = PoseEstimator(variant)
    press = np.array([0.2, -0.1, -0.6, 0.4, -0.3, 0.5])  # mm, deg at the end of the press
    errors, sigmas = [], []
    for step in np.linspace(0.0, 1.0, 10):
        truth = step * press
        condition = Condition(occlusion=0.4, occluded_side="right")
        image = warp_frame(variant, camera_T_tag_deformed(variant, truth), condition, rng)
        result = estimator.estimate(image)
        assert result.valid
        errors.append(
            _signal(variant, result.camera_T_tag, variant.flange_T_connector_rest) - truth
        )
        sigmas.append(result.signal_sigma)
    errors = np.abs(np.array(errors))
    assert errors[:, :3].max() < 0.05 and errors[:, 3:].max() < 0.05, errors.max(axis=0).round(3)
    z = errors / np.array(sigmas)
    assert z.max() < 4.0, z.max(axis=0).round(1)


@pytest.mark.skipif(
    not photo_paths(), reason="../shared/photos is absent (not part of the project)"
)
def test_real_photo_turned_by_a_known_rotation_gives_that_rotation():
    camera = photo_camera()
    gray = cv2.imread(str(photo_paths()[0].with_name("img_00.jpg")), cv2.IMREAD_GRAYSCALE)
    variant = photo_variant(opencv_pose(photo_variant(np.eye(4)).board, camera, gray))
    estimator = PoseEstimator(variant, TrackerSettings(template_px_per_mm=4.0))
    base = estimator.estimate(rotate_photo(gray, camera, np.eye(3)))  # resampled alike
    assert base.valid
    rotation = cv2.Rodrigues(np.radians([0.8, -1.2, 0.5]).reshape(3, 1))[0]
    turned = estimator.estimate(rotate_photo(gray, camera, rotation))
    assert turned.valid
    assert estimator._dense.blur_held  # the photo's residuals are the model's error
    seen = turned.camera_T_tag[:3, :3] @ base.camera_T_tag[:3, :3].T
    assert rotation_angle_deg(seen @ rotation.T) < 0.05


@pytest.mark.skipif(
    not photo_paths(), reason="../shared/photos is absent (not part of the project)"
)
def test_photo_with_a_mouse_on_the_board_turned_by_a_known_rotation_gives_that_rotation():
    """The mouse covers cells among the corners found (an occluder inside their hull): the
    fit starts from the cells the detection vouches for and grows over those it explains."""
    camera = photo_camera()
    path = photo_paths()[0].with_name("chocclusion_original.jpg")
    gray = cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
    variant = photo_variant(opencv_pose(photo_variant(np.eye(4)).board, camera, gray))
    estimator = PoseEstimator(variant, TrackerSettings(template_px_per_mm=4.0))
    base = estimator.estimate(rotate_photo(gray, camera, np.eye(3)))
    assert base.valid and base.corners < len(estimator.object_corners)
    rotation = cv2.Rodrigues(np.radians([-0.6, 1.1, 0.4]).reshape(3, 1))[0]
    turned = estimator.estimate(rotate_photo(gray, camera, rotation))
    assert turned.valid
    seen = turned.camera_T_tag[:3, :3] @ base.camera_T_tag[:3, :3].T
    assert rotation_angle_deg(seen @ rotation.T) < 0.1


@pytest.mark.parametrize("kind", ["no tag", "noise", "grey"])
def test_frames_without_a_tag_are_never_valid(kind):
    variant = _variant()
    rng = np.random.default_rng(5)
    shape = (variant.camera.height, variant.camera.width)
    if kind == "no tag":  # the scene with the tag moved out of view
        far = camera_T_tag_deformed(variant, np.zeros(6)).copy()
        far[0, 3] += 500.0
        image = warp_frame(variant, far, Condition(noise=3.0), rng)
    elif kind == "noise":
        image = rng.integers(0, 256, shape, dtype=np.uint8)
    else:
        image = np.full(shape, 128, np.uint8)
    estimator = PoseEstimator(variant)
    assert not any(estimator.estimate(image).valid for _ in range(3))


def test_the_default_tag_is_tracked_through_a_blur_of_2_px():
    """The board the CAD side chooses for the default recess (24 mm at 90 mm) is detected
    and tracked at blur sigma 2.0 px and noise 3 grey levels."""
    from shapeforce_cad.tag.board import board_for_recess
    from shapeforce_cad.tag.camera import load_camera

    base = _variant()
    variant = replace(base, board=board_for_recess(24.0, 24.0, 90.0, load_camera(base.camera.name)))
    rng = np.random.default_rng(2)
    estimator = PoseEstimator(variant)
    frames, errors = 8, []
    for _ in range(frames):
        truth = rng.uniform(-1.0, 1.0, 6) * [1.0, 1.0, 1.0, 1.5, 1.5, 1.5]
        condition = Condition(blur_px=2.0, noise=3.0)
        result = estimator.estimate(
            warp_frame(variant, camera_T_tag_deformed(variant, truth), condition, rng)
        )
        if result.valid:
            errors.append(
                _signal(variant, result.camera_T_tag, variant.flange_T_connector_rest) - truth
            )
    assert len(errors) >= 0.95 * frames
    errors = np.abs(np.array(errors))
    assert errors[:, :3].max() < 0.1 and errors[:, 3:].max() < 0.1, errors.max(axis=0).round(3)


def test_a_corner_dropping_out_does_not_switch_the_fit_to_other_pixels():
    """Glare on one square loses its corner; nothing is hidden, so the final fit must use
    the whole-tag pixels and land where the fit with every corner does (the old partial
    mode jumped 10-20 sigma)."""
    variant = _variant()
    rng = np.random.default_rng(4)
    pose = camera_T_tag_deformed(variant, np.array([0.3, -0.2, 0.4, 0.5, -0.7, 0.3]))
    image = warp_frame(variant, pose, Condition(noise=1.5), rng)
    estimator = PoseEstimator(variant)
    every = np.arange(len(estimator.object_corners))
    whole = estimator._dense.refine(image, pose, every)
    dropped = estimator._dense.refine(image, pose, every[every != 5])
    rest = variant.flange_T_connector_rest
    jump = _signal(variant, dropped.camera_T_tag, rest) - _signal(variant, whole.camera_T_tag, rest)
    sigma = estimator._signal_sigma(whole.covariance)
    assert np.all(np.abs(jump) < 0.2 * sigma), (jump / sigma).round(2)
