import numpy as np
import pytest
from tracking_fixtures.variant import example_variant

from tracking.demo import camera_T_tag_deformed
from tracking.geometry import invert, rotation_angle_deg
from tracking.pose import PoseEstimator, TrackerSettings
from tracking.render import RenderOptions, render_tag

VARIANT = example_variant()
REAL = RenderOptions(blur_px=0.8, noise_sigma=2.0)


def _render(deformation=(0, 0, 0, 0, 0, 0), options=REAL, seed=0):
    pose = camera_T_tag_deformed(VARIANT, np.array(deformation, dtype=float))
    return pose, render_tag(
        VARIANT.board, VARIANT.camera, pose, options, np.random.default_rng(seed)
    )


def _error(estimated, truth):
    offset = invert(truth) @ estimated
    return np.linalg.norm(offset[:3, 3]), rotation_angle_deg(offset[:3, :3])


@pytest.mark.parametrize("dense", [True, False])
def test_pose_of_rendered_tag_is_accurate_from_cold_start_and_tracking(dense):
    estimator = PoseEstimator(VARIANT, TrackerSettings(dense_refinement=dense))
    methods = set()
    # Small steps are followed by corner tracking, a jump by a search around the last pose.
    steps = [
        (0, 0, 0, 0, 0, 0),
        (0.1, -0.1, -0.2, 0.2, -0.2, 0.3),
        (1.0, -0.5, -1.5, 1.0, -2.0, 3.0),
    ]
    for seed, deformation in enumerate(steps):
        truth, image = _render(deformation, seed=seed)
        result = estimator.estimate(image)
        methods.add(result.method)
        assert result.valid and result.corners == 16
        translation, rotation = _error(result.camera_T_tag, truth)
        assert translation < (0.05 if dense else 0.15)
        assert rotation < (0.05 if dense else 0.2)
    assert methods == {"full", "track", "roi"}


def test_resolves_the_planar_ambiguity_towards_the_prior():
    """A fronto-parallel, small, noisy tag is where IPPE's two solutions are hardest to tell
    apart; the pose must still come out near the truth, not mirrored."""
    estimator = PoseEstimator(VARIANT, TrackerSettings(dense_refinement=False))
    truth, image = _render((0, 0, 0, 0, 0, 0), RenderOptions(blur_px=1.5, noise_sigma=6.0), seed=5)
    result = estimator.estimate(image)
    assert result.valid
    assert _error(result.camera_T_tag, truth)[1] < 1.0


@pytest.mark.parametrize(
    "image",
    [
        np.zeros((480, 848), np.uint8),
        np.full((480, 848), 255, np.uint8),
        np.random.default_rng(1).integers(0, 256, (480, 848), dtype=np.uint8),
        np.zeros((100, 100), np.uint8),  # wrong size for the intrinsics
        np.zeros((480, 848, 3), np.float64),
        None,
    ],
    ids=["black", "white", "noise", "wrong-size", "float-colour", "none"],
)
def test_empty_and_garbage_frames_are_invalid_without_nan(image):
    estimator = PoseEstimator(VARIANT)
    estimator.estimate(_render()[1])  # seeded: the garbage frame must not reuse the last pose
    result = estimator.estimate(image)
    assert not result.valid
    assert np.all(np.isfinite(result.camera_T_tag)) and np.isfinite(result.reprojection_px)
    assert estimator.estimate(_render(seed=1)[1]).valid  # and it recovers


def test_heavily_occluded_tag_is_flagged_and_moderate_occlusion_stays_accurate():
    estimator = PoseEstimator(VARIANT)
    _, hidden = _render(options=RenderOptions(blur_px=0.8, noise_sigma=2.0, occlusion=0.85))
    assert not estimator.estimate(hidden).valid
    truth, partly = _render(options=RenderOptions(blur_px=0.8, noise_sigma=2.0, occlusion=0.4))
    result = estimator.estimate(partly)
    assert result.valid and result.corners < 16
    translation, rotation = _error(result.camera_T_tag, truth)
    assert translation < 0.05 and rotation < 0.05


def test_pose_far_from_the_nominal_one_is_not_valid():
    """A board seen where this wrist's tag cannot be (e.g. another tag on the bench)."""
    pose = VARIANT.camera_T_tag_rest.copy()
    pose[0, 3] += 40.0
    image = render_tag(VARIANT.board, VARIANT.camera, pose, REAL)
    result = PoseEstimator(VARIANT).estimate(image)
    assert not result.valid and result.method == "full"


def test_jumps_and_light_changes_never_give_a_wrong_valid_pose():
    """Each frame far from the last (a knock, a dropped stretch of frames) and under another
    light: the tracker must search again rather than lock onto the wrong corners."""
    rng = np.random.default_rng(11)
    estimator = PoseEstimator(VARIANT)
    valid = 0
    for seed in range(8):
        deformation = rng.uniform(-1, 1, 6) * [2, 2, 2, 3, 3, 3]
        options = RenderOptions(blur_px=0.8, noise_sigma=2.0, brightness=rng.choice([0.7, 1.0]))
        truth, image = _render(deformation, options, seed=seed)
        result = estimator.estimate(image)
        if result.valid:
            valid += 1
            translation, rotation = _error(result.camera_T_tag, truth)
            assert translation < 0.1 and rotation < 0.1
    assert valid >= 6
