"""Speed on one core (issue 16): ours against plain OpenCV detect + pose on the same frames.

    python benchmarks/bench_speed.py [VARIANT_DIR] [--moving 20] [--still 40] [--occluded 20]
                                     [--cache F]

Frames: the demo sequence's renderer (`tracking.demo`, 848x480 for the default variant,
blur 0.8 px, noise 2 grey levels, a 15 % light gradient): `--moving` frames of its press
at 30 fps, then `--still` frames of the tag held at the last pose (one render, fresh noise
per frame). Then `--occluded` frames of the same press with 40 % of the board covered
from the right (`warp_frame` of the condition matrix's occlusion row), for a fresh tracker:
OpenCV finds no board in them, ours falls back on the decoded markers. Ours is
`Tracker.process` (detection, pose, dense fit, signal); OpenCV is
`CharucoDetector.detectBoard` on the full frame + `solvePnP` IPPE + `solvePnPRefineLM`
(`tests/tracking_fixtures/generators.opencv_pose`). Both run in this process, frame by
frame on the same images, with OpenCV and BLAS held to one thread. Wall and CPU time
(the thread's own) per frame: on a machine shared with other sessions, whose load is
printed, wall time includes waiting for the core. Rendering is not timed; `--cache`
keeps the frames in a .npz for the next run.
"""

from __future__ import annotations

import os

for _name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_name] = "1"  # one core: set before numpy loads its BLAS

import argparse  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from dataclasses import replace  # noqa: E402
from pathlib import Path  # noqa: E402

import cv2  # noqa: E402
import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from tracking_fixtures.generators import Condition, opencv_pose, warp_frame  # noqa: E402

from tracking.demo import DEMO_LOADS, DEMO_OPTIONS, camera_T_tag_deformed, demo_deformation  # noqa: E402
from tracking.render import render_tag  # noqa: E402
from tracking.tracker import Tracker  # noqa: E402
from tracking.variant import Variant, load_variant  # noqa: E402

FPS = 30.0
OCCLUDED = Condition("occlusion 40 %", occlusion=0.4)


def press(variant: Variant, count: int) -> list[np.ndarray]:
    """camera_T_tag of the first `count` frames of the demo's press."""
    start = DEMO_LOADS[0][0]
    return [
        camera_T_tag_deformed(variant, demo_deformation(start + (index + 1) / FPS))
        for index in range(count)
    ]


def frames(
    variant: Variant, moving: int, still: int, occluded: int, seed: int = 0
) -> list[np.ndarray]:
    """The press of the demo from its start, `moving` frames, then `still` frames at the
    last pose: one noiseless render with fresh sensor noise per frame; then `occluded`
    frames of the press from its start with OCCLUDED's occluder."""
    rng = np.random.default_rng(seed)
    poses = press(variant, moving + 1)
    images = [render_tag(variant.board, variant.camera, p, DEMO_OPTIONS, rng) for p in poses[:-1]]
    clean = render_tag(
        variant.board, variant.camera, poses[-1], replace(DEMO_OPTIONS, noise_sigma=0.0), rng
    ).astype(float)
    for _ in range(still):
        noisy = clean + rng.normal(0.0, DEMO_OPTIONS.noise_sigma, clean.shape)
        images.append(np.clip(np.rint(noisy), 0, 255).astype(np.uint8))
    images += [warp_frame(variant, pose, OCCLUDED, rng) for pose in press(variant, occluded)]
    return images


def cached_frames(
    variant: Variant, moving: int, still: int, occluded: int, cache: str | None
) -> list:
    path = Path(cache) if cache else None
    counts = np.array([moving, still, occluded])
    if path is not None and path.is_file():
        stored = np.load(path)
        if "counts" in stored and np.array_equal(stored["counts"], counts):
            return list(stored["images"])
    images = frames(variant, moving, still, occluded)
    if path is not None:
        np.savez_compressed(path, images=np.array(images), counts=counts)
    return images


def ours(variant: Variant):
    """A fresh tracker's `process`, as `image -> valid`."""
    tracker = Tracker(variant, zero_frames=1)
    return lambda image: tracker.process(image, 0.0).valid


def opencv(variant: Variant):
    """Plain OpenCV's detect + pose, as `image -> valid`."""
    return lambda image: opencv_pose(variant.board, variant.camera, image) is not None


def timed(step, images: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray, int]:
    """Wall and CPU (this thread's own) ms per frame of `step(image) -> valid`, and how
    many frames were valid. On a loaded machine the wall time includes waiting for the
    core; the CPU time does not (but still pays for the caches other processes share)."""
    wall, cpu, valid = [], [], 0
    for image in images:
        start, start_cpu = time.perf_counter(), time.thread_time()
        valid += bool(step(image))
        wall.append(time.perf_counter() - start)
        cpu.append(time.thread_time() - start_cpu)
    return 1000.0 * np.array(wall), 1000.0 * np.array(cpu), valid


def timed_sequences(method, variant: Variant, sequences) -> tuple[np.ndarray, np.ndarray]:
    """`timed` of each sequence with a fresh `method(variant)`: ms (wall | cpu, the frames
    of all) and the valid count of each sequence."""
    parts = [timed(method(variant), images) for images in sequences]
    return np.concatenate([part[:2] for part in parts], axis=1), np.array([p[2] for p in parts])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("variant", nargs="?", default=str(ROOT / "exports" / "default"))
    parser.add_argument("--moving", type=int, default=20, help="frames of the tag moving")
    parser.add_argument("--still", type=int, default=40, help="then frames of it held still")
    parser.add_argument(
        "--occluded", type=int, default=20, help="then frames of the press, 40 %% covered"
    )
    parser.add_argument("--repeat", type=int, default=3, help="passes over the frames")
    parser.add_argument("--cache", help="a .npz to keep the rendered frames in")
    args = parser.parse_args()
    cv2.setNumThreads(1)
    variant = load_variant(args.variant)
    images = cached_frames(variant, args.moving, args.still, args.occluded, args.cache)
    unoccluded = args.moving + args.still
    # the occluded press is a sequence of its own, for a tracker of its own
    sequences = (images[:unoccluded], images[unoccluded:])
    ours_ms, cv_ms, valid, cv_valid = [], [], np.zeros(2, int), np.zeros(2, int)
    load = [os.getloadavg()[0]]
    for _ in range(args.repeat):  # interleaved, so a burst of load slows both alike
        for times, counts, method in ((ours_ms, valid, ours), (cv_ms, cv_valid, opencv)):
            ms, count = timed_sequences(method, variant, sequences)
            times.append(ms)
            counts += count
    load.append(os.getloadavg()[0])
    ours_ms, cv_ms = np.array(ours_ms), np.array(cv_ms)  # (repeat, wall | cpu, frames)
    print(f"variant {args.variant}: {variant.board.describe()}, "
          f"{variant.camera.width}x{variant.camera.height}; {args.moving} moving + "
          f"{args.still} still + {args.occluded} occluded frames x {args.repeat}; one core; "
          "load average "
          f"{load[0]:.2f} at the start, {load[1]:.2f} at the end (2 cores)")  # fmt: skip
    print("| frames | clock | ours median ms | ours p90 | OpenCV median ms | OpenCV p90 | "
          "ours / OpenCV |")  # fmt: skip
    print("|" + "---|" * 7)
    for name, part in (("unoccluded", np.s_[:unoccluded]), ("moving", np.s_[: args.moving]),
                       ("still", np.s_[args.moving : unoccluded]),
                       ("occluded", np.s_[unoccluded:])):  # fmt: skip
        for clock, index in (("wall", 0), ("cpu", 1)):
            o, c = ours_ms[:, index, part], cv_ms[:, index, part]
            if o.size == 0:
                continue
            print(f"| {name} | {clock} | {np.median(o):.2f} | {np.percentile(o, 90):.2f} | "
                  f"{np.median(c):.2f} | {np.percentile(c, 90):.2f} | "
                  f"{np.median(o) / np.median(c):.2f} |")  # fmt: skip
    counts = args.repeat * np.array([unoccluded, args.occluded])
    for name, o, c, total in zip(("unoccluded", "occluded"), valid, cv_valid, counts, strict=True):
        print(f"valid {name}: ours {o}/{total}, OpenCV {c}/{total}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
