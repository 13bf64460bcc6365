"""Condition matrix (issue 16): ours against plain OpenCV on frames the tracker's template
model did not make, and on real photographs turned by known camera rotations.

    python benchmarks/bench_conditions.py [--frames 20] [--rows occlusion,noise 3]

Generators (`tests/tracking_fixtures/generators.py`): `warp`, OpenCV's own board picture
warped through the lens model into an 8x finer camera, blurred there and area-averaged;
`vtk`, the tag as a textured decal on a lit plate rendered by VTK through the camera's K
(6x window, area-averaged; a lens's distortion by resampling that pinhole render), the
path of exports' camera_view.png.
Per row: valid share, RMS and worst error (translation mm | rotation deg, over the axes),
for ours and for plain OpenCV (detectBoard + IPPE + LM) on the same frames, the
Cramer-Rao bound of the signal for that row's noise, blur and board, our RMS over it, the
share of our valid frames within 4 reported sigma, and our median time per frame (one
process; the load of other sessions included).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import cv2
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from tracking_fixtures.generators import (  # noqa: E402
    Condition,
    condition_camera,
    opencv_pose,
    photo_camera,
    photo_paths,
    photo_variant,
    rotate_photo,
    vtk_frame,
    warp_frame,
)

from tracking.demo import camera_T_tag_deformed  # noqa: E402
from tracking.dense import POSE_ROWS, DenseRefiner, _linearise  # noqa: E402
from tracking.geometry import invert, vector_from_transform  # noqa: E402
from tracking.pose import PoseEstimator, _probe_offsets  # noqa: E402
from tracking.variant import Variant, load_variant  # noqa: E402

ROWS = [
    Condition("noise 0.5", noise=0.5),
    Condition("noise 1.5", noise=1.5),
    Condition("noise 3", noise=3.0),
    Condition("noise 5", noise=5.0),
    Condition("blur 0.4", blur_px=0.4),
    Condition("blur 0.8", blur_px=0.8),
    Condition("blur 1.5", blur_px=1.5),
    Condition("blur 2.0 noise 3", blur_px=2.0, noise=3.0),
    Condition("contrast 60", black=100.0, white=160.0),
    Condition("contrast 220", black=15.0, white=235.0),
    Condition("gradient 30 %", gradient=0.3),
    Condition("gamma 0.8", gamma=0.8),
    Condition("gamma 1.25", gamma=1.25),
    Condition("JPEG 70", jpeg=70),
    Condition("k1 +0.1", k1=0.1),
    Condition("k1 -0.1", k1=-0.1),
    Condition("motion 3 px", motion_px=3.0),
    Condition("occlusion 40 %", occlusion=0.4),
]


def signal(variant: Variant, camera_T_tag: np.ndarray) -> np.ndarray:
    connector = variant.flange_T_camera @ camera_T_tag @ invert(variant.connector_T_tag)
    return vector_from_transform(invert(variant.flange_T_connector_rest) @ connector)


def cramer_rao(variant: Variant, condition: Condition) -> np.ndarray:
    """1-sigma of the signal no unbiased estimator beats: every pixel of the tag, white
    noise of the row's sigma, the print blurred by the row's blur, at the rest pose."""
    estimator = PoseEstimator(variant)
    dense = DenseRefiner(variant, 16.0, condition.blur_px, 1, 1, _probe_offsets(variant.board))
    pose = variant.camera_T_tag_rest
    pixels = dense._box_pixels(pose, 1)
    rays = np.c_[dense.normalised[pixels], np.ones(len(pixels))]
    light = np.array([condition.black, (condition.white - condition.black) / 255.0] + [0.0] * 6)
    rows, _ = _linearise(pose, rays, dense._sample, np.zeros(len(pixels)), light, dense._light_xy)
    pose_block = np.linalg.inv(rows @ rows.T)[POSE_ROWS, POSE_ROWS] * condition.noise**2
    return estimator._signal_sigma(pose_block)


def summary(errors: list[np.ndarray]) -> tuple[float, float, float, float]:
    if not errors:
        return (np.nan,) * 4
    e = np.array(errors)
    rms = np.sqrt((e**2).mean(axis=0))
    worst = np.abs(e).max(axis=0)
    return rms[:3].max(), rms[3:].max(), worst[:3].max(), worst[3:].max()


GENERATORS = {"warp": warp_frame, "vtk": vtk_frame}


def run_row(
    variant: Variant, condition: Condition, frames: int, seed: int, generator: str = "warp"
) -> str:
    variant = variant.with_camera(condition_camera(variant.camera, condition))
    rng = np.random.default_rng(seed)
    ours, cv, z, times = [], [], [], []
    ours_valid = cv_valid = 0
    estimator = PoseEstimator(variant)
    for _ in range(frames):
        truth = rng.uniform(-1.0, 1.0, 6) * [1.0, 1.0, 1.0, 1.5, 1.5, 1.5]
        pose = camera_T_tag_deformed(variant, truth)
        image = GENERATORS[generator](variant, pose, condition, rng)
        start = time.perf_counter()
        result = estimator.estimate(image)
        times.append(time.perf_counter() - start)
        if result.valid:
            ours_valid += 1
            error = signal(variant, result.camera_T_tag) - truth
            ours.append(error)
            z.append(np.all(np.abs(error) <= 4 * result.signal_sigma))
        pose = opencv_pose(variant.board, variant.camera, image)
        if pose is not None:
            cv_valid += 1
            cv.append(signal(variant, pose) - truth)
    bound = cramer_rao(variant, condition)
    o, c = summary(ours), summary(cv)
    ratio = o[0] / bound[:3].max(), o[1] / bound[3:].max()
    return (
        f"| {generator} {condition.name} | {ours_valid / frames:.0%} | {o[0]:.3f} / {o[1]:.3f} | "
        f"{o[2]:.3f} / {o[3]:.3f} | {cv_valid / frames:.0%} | {c[0]:.3f} / {c[1]:.3f} | "
        f"{c[2]:.3f} / {c[3]:.3f} | {bound[:3].max():.4f} / {bound[3:].max():.4f} | "
        f"{ratio[0]:.1f} / {ratio[1]:.1f} | {np.mean(z) if z else np.nan:.0%} | "
        f"{1000 * np.median(times):.1f} |"
    )


def photo_rows(turns: int, seed: int) -> list[str]:
    """Each photo turned by random camera rotations R of 0.2-2 deg: each method's rotation
    error against the known R, from its own mean pose of the board over the turned frames.

    The mean, not the pose on the unturned photo: every turned frame is resampled, which
    blurs it a little, and the unturned one is not; a pose bias that changes with the blur
    would count as error of every pair. The mean takes out 1 / n of the error's variance;
    the RMS is scaled back by sqrt(n / (n - 1)).
    """
    rng = np.random.default_rng(seed)
    camera = photo_camera()
    from tracking.pose import TrackerSettings

    lines = []
    for path in photo_paths():
        gray = cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
        rest = opencv_pose(photo_variant(np.eye(4)).board, camera, gray)
        if rest is None:
            lines.append(f"| {path.name} | OpenCV finds no board |")
            continue
        variant = photo_variant(rest)
        estimator = PoseEstimator(variant, TrackerSettings(template_px_per_mm=4.0))
        ours, cv = [], []  # (R, the tag's rotation seen, its 1-sigma in deg or None)
        for _ in range(turns):
            axis = rng.normal(size=3)
            angle = np.radians(rng.uniform(0.2, 2))
            rotation = cv2.Rodrigues(axis / np.linalg.norm(axis) * angle)[0]
            turned = rotate_photo(gray, camera, rotation)
            result = estimator.estimate(turned)
            if result.valid:
                ours.append((rotation, result.camera_T_tag[:3, :3], result.signal_sigma[3:]))
            pose = opencv_pose(variant.board, camera, turned)
            if pose is not None:
                cv.append((rotation, pose[:3, :3], None))
        error, z = _turn_errors(ours)
        cv_error, _ = _turn_errors(cv)
        lines.append(
            f"| {path.name} | {len(ours) / turns:.0%} | {_rms(error):.4f} | "
            f"{error.max() if len(error) else np.nan:.4f} | {np.mean(z) if len(z) else np.nan:.0%} | "
            f"{len(cv) / turns:.0%} | {_rms(cv_error):.4f} |"
        )
    return lines


def _turn_errors(seen: list) -> tuple[np.ndarray, np.ndarray]:
    """Rotation error (deg) of each frame against R times the mean pose, and whether each
    axis of it is within 4 of the frame's sigmas (where given)."""
    if len(seen) < 2:
        return np.zeros(0), np.zeros(0)
    # the chordal mean of R^T * seen: the board's pose in the unturned camera
    u, _, vt = np.linalg.svd(sum(rotation.T @ tag for rotation, tag, _ in seen))
    mean = u @ np.diag([1.0, 1.0, np.linalg.det(u @ vt)]) @ vt
    vectors = np.array([
        np.degrees(cv2.Rodrigues((rotation @ mean).T @ tag)[0].ravel())
        for rotation, tag, _ in seen
    ])  # fmt: skip
    within = [
        np.all(np.abs(v) <= 4 * s)
        for v, (_, _, s) in zip(vectors, seen, strict=True)
        if s is not None
    ]
    return np.linalg.norm(vectors, axis=1) * np.sqrt(len(seen) / (len(seen) - 1)), np.array(within)


def _rms(errors: np.ndarray) -> float:
    return float(np.sqrt(np.mean(np.square(errors)))) if len(errors) else np.nan


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("variant", nargs="?", default=str(ROOT / "exports" / "default"))
    parser.add_argument("--frames", type=int, default=20)
    parser.add_argument("--turns", type=int, default=10)
    parser.add_argument("--generators", default="warp,vtk", help="comma-separated: warp, vtk")
    parser.add_argument(
        "--rows", default="", help="comma-separated: only the rows whose names hold one of these"
    )
    parser.add_argument("--no-photos", action="store_true")
    parser.add_argument(
        "--cad-board",
        action="store_true",
        help="the board the CAD side now chooses for the variant's recess (24 mm at 90 mm)",
    )
    args = parser.parse_args()
    cv2.setNumThreads(1)
    variant = load_variant(args.variant)
    if args.cad_board:
        from dataclasses import replace

        from shapeforce_cad.tag.board import board_for_recess
        from shapeforce_cad.tag.camera import load_camera

        board = board_for_recess(24.0, 24.0, 90.0, load_camera(variant.camera.name))
        variant = replace(variant, board=board)
    print(f"variant {args.variant}: {variant.board.describe()}; generators {args.generators}, "
          f"{args.frames} frames per row")  # fmt: skip
    print("| row | ours valid | ours RMS mm / deg | ours worst | OpenCV valid | OpenCV RMS | "
          "OpenCV worst | CRB mm / deg | ours / CRB | within 4 sigma | ms/frame |")  # fmt: skip
    print("|" + "---|" * 11)
    wanted = [part.strip() for part in args.rows.split(",") if part.strip()]
    for generator in args.generators.split(","):
        for seed, row in enumerate(ROWS):
            if wanted and not any(part in row.name for part in wanted):
                continue
            print(run_row(variant, row, args.frames, seed, generator), flush=True)
    if photo_paths() and not args.no_photos:
        print(
            "\n| photo | ours valid | ours rotation RMS deg | worst | within 4 sigma | "
            "OpenCV valid | OpenCV RMS |"
        )
        print("|" + "---|" * 7)
        for line in photo_rows(args.turns, 99):
            print(line, flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
