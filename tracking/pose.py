"""Tag pose in the camera from one grey image: detection, PnP, refinement, validity.

Per frame, cheapest first:
1. track: predict the chessboard corners from the last pose, refine them with
   `cornerSubPix`, keep those whose four quadrants show the expected dark/light pattern;
2. roi: `CharucoDetector.detectBoard` in a box around the last pose;
3. full: `detectBoard` on the whole frame.
The corners give a pose by IPPE (of its two planar solutions the one that reprojects
better, ties broken by closeness to the last or nominal pose) and Levenberg-Marquardt.
Dense refinement (`tracking.dense`) then fits the pose to the image pixels themselves over
the part of the board known to be unoccluded, which uses every edge pixel instead of a few
corners. A frame is valid when its pose is right, not when it is very precise: enough
well-spread corners that agree with the dense pose, a dense fit that converged with residuals
the frame's own noise explains, and a pose within the wrist's physical range. Precision is
reported (`signal_sigma`), and gated only if a user asks (`max_sigma_mm`, `max_sigma_deg`).
The template's blur follows the blur the fits see. An invalid frame carries no pose.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import cv2
import numpy as np

from tracking.board import board_pattern, chessboard_corners, make_board
from tracking.dense import BLUR_CHANGE, DenseFit, DenseRefiner
from tracking.geometry import adjoint, invert, make_transform, rotation_angle_deg
from tracking.render import project
from tracking.variant import Variant

IDENTITY = np.eye(4)
SUBPIX_CRITERIA = (cv2.TERM_CRITERIA_EPS | cv2.TERM_CRITERIA_COUNT, 30, 0.001)
MIN_BLUR_PX, MAX_BLUR_PX = 0.3, 4.0  # the template's blur stays within these
# Too few corners (an occluder): the pose rests on the decoded markers and the corners found,
# MIN_FEATURES of them in all (see `_enough`), whose points agree with it: a marker's corners
# within MARKER_CORNER_PX. They come from the detector's contours, unrefined: up to 1.8 px
# off on the warp frames, and an occluder across a marker's border (which may still let it
# decode) moves the corners there by 4 px.
MIN_FEATURES = 3
MARKER_CORNER_PX = 2.5
BLUR_FOLLOW = 0.3  # weight of each new frame in the running blur
# Residuals beyond the frame's noise above this share of the print's contrast are the
# model's error: the warp and VTK frames stay below 5 %, real photos of prints reach
# 9-15 % (see `_held_blur`).
MODEL_ERROR_SHARE = 0.07


@dataclass(frozen=True)
class TrackerSettings:
    """Thresholds of the pose stage. Pixels, millimetres, degrees."""

    min_corners: int = 6
    # RMS over the corners used, against the pose: corners on real prints sit 0.6-0.75 px
    # off a pose that fits every edge pixel, a wrong pose is pixels off.
    max_reprojection_px: float = 1.0
    max_deviation_mm: float = 25.0  # from the nominal tag pose: farther is not this wrist
    max_deviation_deg: float = 30.0
    min_contrast: float = 20.0  # grey levels between a corner's dark and light quadrants
    roi_margin_px: int = 24
    track_max_age: int = 2  # frames since the last valid pose: still close enough to track
    roi_max_age: int = 30  # ... still worth a search near it
    track_corners: bool = True
    dense_refinement: bool = True
    template_px_per_mm: float = 16.0  # the blurred print must be smooth at this sampling
    dense_iterations: int = 6
    dense_stride: int = 3  # 1 in n pixels near the print's edges takes part
    max_dense_disagreement_px: float = 0.5  # RMS, dense pose against the corners
    # Optional gates on the reported 1-sigma of every signal axis; None: precision is
    # reported, not gated.
    max_sigma_mm: float | None = None
    max_sigma_deg: float | None = None
    # The fit's robust residual sigma may be at most this many times the frame's own noise
    # plus max_model_error of the print's contrast (print texture, JPEG ringing, blur
    # shape; real photos of prints reach 10 %): a wrong pose leaves residuals of 30 % or more.
    max_residual_ratio: float = 3.0
    max_model_error: float = 0.2
    image_blur_px: float = 0.8  # optical blur (Gaussian sigma) the template starts from
    adapt_blur: bool = True  # rebuild the template when the fits see another blur
    blur_tolerance_px: float = 0.1


@dataclass(frozen=True)
class PoseResult:
    """One frame's tag pose. When not valid, `camera_T_tag` is the identity, never NaN."""

    valid: bool
    camera_T_tag: np.ndarray
    corners: int
    reprojection_px: float
    method: str  # "track", "roi", "full" or "lost"
    # predicted 1-sigma of the signal from this frame's fit (mm, mm, mm, deg, deg, deg);
    # zeros without dense refinement
    signal_sigma: np.ndarray = field(default_factory=lambda: np.zeros(6))
    noise: float = 0.0  # the frame's own noise on the tag, grey levels (dense only)
    residual: float = 0.0  # the dense fit's robust residual sigma, grey levels
    blur_px: float = 0.0  # optical blur the dense fit saw, image px


LOST = PoseResult(False, IDENTITY, 0, 0.0, "lost")


@dataclass(frozen=True)
class _Corners:
    ids: np.ndarray  # (N,) ChArUco corner ids
    image: np.ndarray  # (N, 2) pixels
    method: str
    markers: np.ndarray = field(default_factory=lambda: np.zeros(0, int))  # board indices
    marker_image: np.ndarray = field(default_factory=lambda: np.zeros((0, 4, 2)))  # pixels


class PoseEstimator:
    """Tag pose per frame for one variant and camera; keeps the last pose as a seed."""

    def __init__(self, variant: Variant, settings: TrackerSettings | None = None):
        self.variant = variant
        self.settings = settings or TrackerSettings()
        self.camera = variant.camera
        self.board = make_board(variant.board)
        self.detector = cv2.aruco.CharucoDetector(self.board)
        self.object_corners = chessboard_corners(variant.board)
        # A 3 x 3 board has 4 corners, all needed; its edges (the dense fit) carry the pose.
        self.min_corners = min(self.settings.min_corners, len(self.object_corners))
        self.nominal = variant.camera_T_tag_rest
        self._nominal_inverse = invert(self.nominal)
        self.last: np.ndarray | None = None  # the last valid pose, the seed of the search
        self.frames_since_valid = 0
        self.last_corners = 0
        self._motion: np.ndarray | None = None  # last to this valid pose, consecutive frames
        self._tag_to_connector = adjoint(variant.connector_T_tag)
        self._last_fit: DenseFit | None = None  # the dense fit of the last valid frame
        self._blur_running: float | None = None  # running mean of the blur the fits saw
        self._quadrant_sign = _quadrant_signs(variant)
        self._probe_offsets = _probe_offsets(variant.board)
        # each corner, then its quadrant probes (corners, 9, 3 mm): one projection a frame
        probes = self.object_corners[:, None, :2] + np.vstack([np.zeros(2), self._probe_offsets])
        self._corner_probes = np.concatenate([probes, np.zeros(probes.shape[:2] + (1,))], axis=2)
        self._marker_corners = np.array(self.board.getObjPoints(), dtype=float)  # (n, 4, 3)
        self._marker_index = {int(i): k for k, i in enumerate(self.board.getIds().ravel())}
        self._dense = (
            DenseRefiner(
                variant, self.settings.template_px_per_mm, self.settings.image_blur_px,
                self.settings.dense_iterations, self.settings.dense_stride, self._probe_offsets,
            )
            if self.settings.dense_refinement
            else None
        )  # fmt: skip

    def estimate(self, image: np.ndarray | None) -> PoseResult:
        """Pose of the tag in `image` (grey or BGR uint8 of the camera's size)."""
        gray = self._as_gray(image)
        if gray is None:
            self._remember(LOST)
            return LOST
        result = LOST
        for corners in self._corner_candidates(gray):
            result = self._pose_from_corners(gray, corners)
            if result.valid:
                break
        self._remember(result)
        return result

    def _remember(self, result: PoseResult) -> None:
        if result.valid:
            consecutive = self.last is not None and self.frames_since_valid == 0
            # the tag's motion from the frame before (in its own frame), None after a gap
            self._motion = invert(self.last) @ result.camera_T_tag if consecutive else None
            self.last, self.frames_since_valid = result.camera_T_tag, 0
            self.last_corners = result.corners
        else:
            self.frames_since_valid += 1

    def _as_gray(self, image: np.ndarray | None) -> np.ndarray | None:
        if image is None or not isinstance(image, np.ndarray) or image.ndim not in (2, 3):
            return None
        if image.shape[:2] != (self.camera.height, self.camera.width):
            return None
        if image.dtype != np.uint8:
            image = np.clip(np.nan_to_num(image), 0, 255).astype(np.uint8)
        if image.ndim == 3:
            channels = image.shape[2]
            image = cv2.cvtColor(image, cv2.COLOR_BGR2GRAY) if channels == 3 else image[..., 0]
        return image

    def _corner_candidates(self, gray: np.ndarray):
        """Corner sets from the cheapest search to the most thorough, lazily."""
        age = self.frames_since_valid
        # After a pose from the markers (too few corners: an occluder), the corners tracked
        # are too few again: the detection, which decodes the markers, comes first.
        if (
            self.last is not None
            and self.settings.track_corners
            and age <= self.settings.track_max_age
            and self.last_corners >= self.min_corners
        ):
            yield self._track_corners(gray, self.last)
        if self.last is not None and age <= self.settings.roi_max_age:
            box = self._roi(self.last)
            if box is not None:
                yield self._detect(gray, box, "roi")
        yield self._detect(gray, (0, self.camera.width, 0, self.camera.height), "full")

    def _roi(self, camera_T_tag: np.ndarray) -> tuple[int, int, int, int] | None:
        spec = self.variant.board
        outline = np.array([[0, 0, 0], [spec.width_mm, 0, 0], [spec.width_mm, spec.height_mm, 0],
                            [0, spec.height_mm, 0]], dtype=float)  # fmt: skip
        pixels = project(self.camera, camera_T_tag, outline)
        margin = self.settings.roi_margin_px
        c0, r0 = np.floor(pixels.min(axis=0)).astype(int) - margin
        c1, r1 = np.ceil(pixels.max(axis=0)).astype(int) + margin
        c0, r0 = max(c0, 0), max(r0, 0)
        c1, r1 = min(c1, self.camera.width), min(r1, self.camera.height)
        return (c0, c1, r0, r1) if c1 - c0 > 16 and r1 - r0 > 16 else None

    def _detect(self, gray: np.ndarray, box: tuple[int, int, int, int], method: str) -> _Corners:
        """ChArUco corners in the box, with the markers decoded; when too few corners, those
        a pose from the decoded markers' own corners predicts (a blurred board keeps some
        markers and loses its corners: ChArUco interpolation needs two decoded markers
        beside each corner)."""
        c0, c1, r0, r1 = box
        corners, ids, markers, marker_ids = self.detector.detectBoard(
            np.ascontiguousarray(gray[r0:r1, c0:c1])
        )
        known = np.zeros(0, int)
        marker_image = np.zeros((0, 4, 2))
        if marker_ids is not None and len(marker_ids):
            index = [self._marker_index.get(int(i), -1) for i in marker_ids.ravel()]
            keep = [k for k, i in enumerate(index) if i >= 0]
            known = np.array([index[k] for k in keep], dtype=int)
            marker_image = np.array([markers[k].reshape(4, 2) + [c0, r0] for k in keep], float)
            marker_image = marker_image.reshape(-1, 4, 2)
        found = 0 if ids is None else len(ids)
        if found < self.min_corners and len(known):
            objects = self._marker_corners[known].reshape(-1, 3)
            pose = self._solve_pnp(objects, marker_image.reshape(-1, 2))
            if pose is not None and self._near_nominal(pose):
                seeded = self._track_corners(gray, pose)
                if len(seeded.ids) > found:
                    return _Corners(seeded.ids, seeded.image, method, known, marker_image)
        if found == 0:
            return _Corners(np.zeros(0, int), np.zeros((0, 2)), method, known, marker_image)
        image = corners.reshape(-1, 2).astype(float) + [c0, r0]
        return _Corners(ids.ravel(), image, method, known, marker_image)

    def _marker_pose(self, corners: _Corners) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
        """Pose from the decoded markers' own corners and the ChArUco corners found, the
        points that disagree with it left out one by one, worst first (an occluder across
        a marker's border moves its corners there by pixels and may still let it decode).

        A few millimetres of markers leave IPPE's two planar solutions both close to the
        points, the wrong one often closer once it tilts to absorb an occluded corner; it
        lies some 50 degrees off (twice the tag's tilt from the line of sight), beyond this
        wrist's range, so the solution nearer the last (or nominal) pose goes first.

        Returns the pose, which marker corners agree with it (markers x 4) and which
        ChArUco corners do; None unless they are enough (`_enough`).
        """
        count = 4 * len(corners.markers)
        objects = np.concatenate([self._marker_corners[corners.markers].reshape(-1, 3),
                                  self.object_corners[corners.ids]])  # fmt: skip
        pixels = np.concatenate([corners.marker_image.reshape(-1, 2), corners.image])
        camera = self.camera
        _, rvecs, tvecs, _ = cv2.solvePnPGeneric(
            objects, pixels, camera.camera_matrix, camera.dist_coeffs, flags=cv2.SOLVEPNP_IPPE
        )
        prior = self.last if self.last is not None else self.nominal
        starts = sorted(
            (_transform(r, t) for r, t in zip(rvecs, tvecs, strict=True)),
            key=lambda pose: rotation_angle_deg(pose[:3, :3] @ prior[:3, :3].T),
        )
        for pose in starts:
            kept = np.ones(len(objects), bool)
            while self._enough(kept[:count].reshape(-1, 4), int(kept[count:].sum())):
                rvec, tvec = cv2.solvePnPRefineLM(
                    objects[kept], pixels[kept], camera.camera_matrix, camera.dist_coeffs,
                    *_rvec_tvec(pose),
                )  # fmt: skip
                pose = _transform(rvec, tvec)
                error = np.linalg.norm(project(camera, pose, objects) - pixels, axis=1)
                worst = int(np.argmax(np.where(kept, error, -1.0)))
                if error[worst] <= MARKER_CORNER_PX:
                    return pose, kept[:count].reshape(-1, 4), kept[count:]
                kept[worst] = False
        return None

    def _enough(self, near: np.ndarray, corners: int) -> bool:
        """Enough of a detection to rest a pose on: `near` (markers x 4) marks the marker
        corners that agree with it, `corners` counts the ChArUco corners that do. A marker
        with three corners or more, MIN_FEATURES markers (of two or more) and corners in
        all, and min_corners points."""
        per_marker = near.sum(axis=1)
        counted = per_marker >= 2
        return bool(
            np.any(per_marker >= 3)
            and np.sum(counted) + corners >= MIN_FEATURES
            and per_marker[counted].sum() + corners >= self.settings.min_corners
        )

    def _track_corners(self, gray: np.ndarray, camera_T_tag: np.ndarray) -> _Corners:
        """Corners predicted from the last pose, refined, kept if their quadrants look right."""
        spec = self.variant.board
        projected = project(self.camera, camera_T_tag, self._corner_probes.reshape(-1, 3))
        projected = projected.reshape(self._corner_probes.shape[:2] + (2,))
        predicted = projected[:, 0]
        height, width = gray.shape
        # The window must stay inside the white strip between a corner and the next marker.
        px_per_mm = self._mm_to_px(predicted)
        margin_px = px_per_mm * (spec.square_mm - spec.marker_mm) / 2.0
        window = int(min(max(0.8 * margin_px, 2), 10))
        square_px = px_per_mm * spec.square_mm
        inside = np.all(
            (predicted > window + 1) & (predicted < [width - window - 2, height - window - 2]), 1
        )
        ids = np.flatnonzero(inside)
        if len(ids) == 0:
            return _Corners(ids, np.zeros((0, 2)), "track")
        refined = cv2.cornerSubPix(
            gray, predicted[ids].astype(np.float32).reshape(-1, 1, 2), (window, window), (-1, -1),
            SUBPIX_CRITERIA,
        ).reshape(-1, 2).astype(float)  # fmt: skip
        moved = np.linalg.norm(refined - predicted[ids], axis=1) < 0.25 * square_px
        ok = moved & self._quadrants_match(gray, ids, refined, projected[ids])
        return _Corners(ids[ok], refined[ok], "track")

    def _mm_to_px(self, projected_corners: np.ndarray) -> float:
        """Typical image scale (px per mm) on the board, from neighbouring projected corners."""
        per_row = self.variant.board.squares_x - 1
        grid = projected_corners.reshape(-1, per_row, 2)
        step = np.linalg.norm(np.diff(grid, axis=1), axis=2).mean()
        return float(step / self.variant.board.square_mm)

    def _quadrants_match(
        self, gray: np.ndarray, ids: np.ndarray, refined: np.ndarray, projected: np.ndarray
    ) -> np.ndarray:
        """True where the corner's four quadrants have the board's dark/light pattern
        (`projected`: the corners `ids` and their probes, `_corner_probes`, in the image).

        Each quadrant is probed in the white strip between the square's edge and its marker,
        so a marker's black border is never mistaken for a black square.
        """
        probes = projected[:, 1:] + (refined - projected[:, 0])[:, None]
        samples = _bilinear(gray, probes.reshape(-1, 2)).reshape(len(ids), 2, 4).mean(axis=1)
        # Quadrants (+,+) and (-,-) share a colour, (+,-) and (-,+) the other one; an occluder
        # or glare on one quadrant breaks that pairing even when it keeps the contrast.
        contrast = (
            (samples[:, 2] + samples[:, 3] - samples[:, 0] - samples[:, 1])
            / 2.0
            * self._quadrant_sign[ids]
        )
        mismatch = np.maximum(
            np.abs(samples[:, 0] - samples[:, 1]), np.abs(samples[:, 2] - samples[:, 3])
        )
        return (contrast > self.settings.min_contrast) & (mismatch < 0.25 * contrast)

    def _pose_from_corners(self, gray: np.ndarray, corners: _Corners) -> PoseResult:
        rejected = PoseResult(False, IDENTITY, len(corners.ids), 0.0, corners.method)
        if len(corners.ids) < self.min_corners or not self._well_spread(corners.ids):
            return self._pose_from_markers(gray, corners)
        if corners.method == "track" and len(corners.ids) < self.last_corners - 1:
            # Losing corners from one frame to the next means a jump or a new occluder: the
            # rest may have locked onto the wrong structure, so let detection (by id) decide.
            return rejected
        # Tracked corners sit where the last pose put them: LM from it needs no IPPE.
        seed = self.last if corners.method == "track" else None
        pose = self._solve_pnp(self.object_corners[corners.ids], corners.image, seed)
        if (
            pose is not None
            and corners.method != "track"
            and len(corners.ids) < len(self.object_corners)
        ):
            # The detector misses corners next to markers it did not decode; look for them
            # where this first pose puts them (each one still has to pass the quadrant test).
            completed = self._track_corners(gray, pose)
            if len(completed.ids) > len(corners.ids):
                corners = replace(corners, ids=completed.ids, image=completed.image)
                pose = self._solve_pnp(self.object_corners[corners.ids], corners.image)
        if pose is None:
            return rejected
        if self._dense is None:
            return self._judged(corners, pose, None)
        # With corners missing, the decoded markers this pose explains vouch for cells too.
        markers = np.zeros(0, int)
        if len(corners.ids) < len(self.object_corners):
            markers = corners.markers[
                self._marker_errors(pose, corners).max(axis=1) <= MARKER_CORNER_PX
            ]
        fit = self._refine(gray, pose, corners, markers)
        if fit is None:
            return rejected  # corners alone are far from the precision asked of a valid pose
        return self._judged(corners, fit.camera_T_tag, fit)

    def _pose_from_markers(self, gray: np.ndarray, corners: _Corners) -> PoseResult:
        """Too few corners for a pose of their own (an occluder hides the rest): a first pose
        from the decoded markers' own corners with the ChArUco corners found, then the dense
        fit from the cells those vouch for.

        Valid only if the detection agrees with the final pose (`_detection_agrees`, judged
        against the dense pose, not the first one: a pose from a few millimetres of markers
        tilts to absorb an occluded corner).
        """
        rejected = PoseResult(False, IDENTITY, len(corners.ids), 0.0, corners.method)
        if self._dense is None or not len(corners.markers):
            return rejected
        found = self._marker_pose(corners)
        if found is None or not self._near_nominal(found[0]):
            return rejected
        pose, agree, kept = found
        corners = replace(corners, ids=corners.ids[kept], image=corners.image[kept])
        tracked = self._track_corners(gray, pose)
        if len(tracked.ids) > len(corners.ids):
            corners = replace(corners, ids=tracked.ids, image=tracked.image)
        markers = corners.markers[agree.sum(axis=1) >= 2]  # they vouch for their cells
        fit = None
        if (
            self._last_fit is not None
            and self.frames_since_valid == 0
            and self._detection_agrees(self.last, corners)
        ):  # a still tag: the last fit is a far better start than the markers' pose
            fit = self._dense.refine(gray, self.last, corners.ids, self._last_fit.photometric,
                                     markers)  # fmt: skip
        if fit is None:
            fit = self._dense.refine(gray, pose, corners.ids, markers=markers)
        fit = self._follow_blur(gray, fit, corners.ids, markers)
        if fit is None or not self._detection_agrees(fit.camera_T_tag, corners):
            return rejected
        return self._judged(corners, fit.camera_T_tag, fit)

    def _marker_errors(self, camera_T_tag: np.ndarray, corners: _Corners) -> np.ndarray:
        """(markers, 4) distances (px) of the decoded markers' corners from the pose's."""
        objects = self._marker_corners[corners.markers].reshape(-1, 3)
        predicted = project(self.camera, camera_T_tag, objects)
        return np.linalg.norm(predicted - corners.marker_image.reshape(-1, 2), axis=1).reshape(
            -1, 4
        )

    def _detection_agrees(self, camera_T_tag: np.ndarray, corners: _Corners) -> bool:
        """The marker path's consistency: the ChArUco corners fit the pose as closely as on
        the corner path, and with the marker corners within MARKER_CORNER_PX of it they are
        `_enough`."""
        if len(corners.ids):
            objects = self.object_corners[corners.ids]
            if _rms(self.camera, camera_T_tag, objects, corners.image) > (
                self.settings.max_reprojection_px
            ):
                return False
        near = self._marker_errors(camera_T_tag, corners) <= MARKER_CORNER_PX
        return self._enough(near, len(corners.ids))

    def _judged(self, corners: _Corners, pose: np.ndarray, fit: DenseFit | None) -> PoseResult:
        """The result for a pose: valid when the dense fit (if any) converged with residuals
        the frame's noise explains, the corners agree, and the pose is near the nominal."""
        settings = self.settings
        sigma, explained = np.zeros(6), True
        if fit is not None:
            sigma = self._signal_sigma(fit.covariance)
            explained = fit.converged and fit.residual_scale <= (
                settings.max_residual_ratio * fit.noise
                + settings.max_model_error * 255.0 * abs(fit.photometric[1])
            )
        if len(corners.ids):
            error = _rms(self.camera, pose, self.object_corners[corners.ids], corners.image)
        else:  # the marker path with no corner: the markers' corners that agree
            errors = self._marker_errors(pose, corners)
            error = float(np.sqrt(np.mean(np.square(errors[errors <= MARKER_CORNER_PX]))))
        valid = (
            explained
            and error
            <= settings.max_reprojection_px + (0 if len(corners.ids) else MARKER_CORNER_PX)
            and self._near_nominal(pose)
            and _within(sigma[:3], settings.max_sigma_mm)
            and _within(sigma[3:], settings.max_sigma_deg)
        )
        if not valid:
            return PoseResult(False, IDENTITY, len(corners.ids), error, corners.method)
        self._last_fit = fit
        details = (fit.noise, fit.residual_scale, fit.blur_px) if fit is not None else ()
        return PoseResult(True, pose, len(corners.ids), error, corners.method, sigma, *details)

    def _refine(
        self, gray: np.ndarray, pose: np.ndarray, corners: _Corners, markers: np.ndarray
    ) -> DenseFit | None:
        """The dense fit, if it converged and agrees with the corners."""
        objects = self.object_corners[corners.ids]
        corner_rms = _rms(self.camera, pose, objects, corners.image)
        fit = None
        # A still tag: the last fit is a far better start than the corners (10-30 sigma
        # off); a moving one: the last fit moved on as it last moved, if that agrees with
        # the corners as well.
        if self._last_fit is not None and self.frames_since_valid == 0:
            seeds = [self.last] if self._motion is None else [self.last, self.last @ self._motion]
            for seed in seeds:
                if _rms(self.camera, seed, objects, corners.image) <= corner_rms + 0.05:
                    fit = self._dense.refine(
                        gray, seed, corners.ids, self._last_fit.photometric, markers
                    )
                    break
        if fit is None:
            fit = self._dense.refine(gray, pose, corners.ids, markers=markers)
        fit = self._follow_blur(gray, fit, corners.ids, markers)
        limit = max(self.settings.max_dense_disagreement_px, 1.5 * corner_rms)
        if fit is None or _rms(self.camera, fit.camera_T_tag, objects, corners.image) > limit:
            return None
        return fit

    def _follow_blur(
        self, gray: np.ndarray, fit: DenseFit | None, ids: np.ndarray, markers: np.ndarray
    ) -> DenseFit | None:
        """The fit again on a template of the blur the fits see, when that is far from the
        template's (the blur change dC is only first-order right; a far blur biases).

        The first fit may rebuild up to three times (a cold start); later ones follow a
        running mean of the blur seen, at most once a frame, so the first-order estimate's
        own scatter does not rebuild the template frame after frame.
        """
        if fit is None or not self.settings.adapt_blur:
            return fit
        if self._dense.blur_held:  # its fits see the template's blur: nothing to follow
            return self._held_blur(gray, fit, ids, markers)
        first = self._blur_running is None
        for _ in range(3 if first else 1):
            seen = fit.blur_px
            if not first:
                seen = (1 - BLUR_FOLLOW) * self._blur_running + BLUR_FOLLOW * fit.blur_px
            self._blur_running = seen
            current = self._dense.image_blur_px
            if abs(seen - current) <= max(self.settings.blur_tolerance_px, 0.15 * current):
                break
            self._dense.set_blur(float(np.clip(seen, MIN_BLUR_PX, MAX_BLUR_PX)))
            fit = self._refit_on_new_template(gray, fit, ids, markers)
        return self._held_blur(gray, fit, ids, markers)

    def _held_blur(
        self, gray: np.ndarray, fit: DenseFit, ids: np.ndarray, markers: np.ndarray
    ) -> DenseFit:
        """The fit again with the blur change held at zero, on a template no sharper than
        the starting one, when the residuals beyond the frame's own noise are the model's
        error (MODEL_ERROR_SHARE); the blur is fitted again from the frame after one whose
        held fit is within it.

        On real photos the error is the staircase of edges sharper than a pixel (aliased)
        and a print whose edges lie up to 0.4 mm off its nominal grid. The blur fitted to
        that sharpens the template to the staircase, and the tilt then moves with each
        frame's resampling (0.02 deg on the photos turned by known rotations); a template
        blurrier than the edges spreads the fit evenly over the pixels around them.
        """
        model_error = np.sqrt(max(fit.residual_scale**2 - fit.noise**2, 0.0))
        held = model_error > MODEL_ERROR_SHARE * 255.0 * abs(fit.photometric[1])
        if held == self._dense.blur_held:
            return fit
        self._dense.blur_held = held
        if not held:
            return fit
        # a camera truly this blurred keeps its blur; an aliased staircase drives the
        # fitted blur to the floor, and the start is the camera's nominal
        self._dense.set_blur(max(self._dense.image_blur_px, self.settings.image_blur_px))
        return self._refit_on_new_template(gray, fit, ids, markers)

    def _refit_on_new_template(
        self, gray: np.ndarray, fit: DenseFit, ids: np.ndarray, markers: np.ndarray
    ) -> DenseFit:
        """The fit made again from its pose and light on the template just rebuilt, which
        holds the blur (so the light starts with no blur change); the old fit if it fails."""
        light = fit.photometric.copy()
        light[BLUR_CHANGE] = 0.0
        return self._dense.refine(gray, fit.camera_T_tag, ids, light, markers) or fit

    def _signal_sigma(self, covariance: np.ndarray) -> np.ndarray:
        """1-sigma of the 6D signal (mm, deg) from the tag pose's covariance: the connector
        sees a tag pose step through the lever from tag to connector."""
        signal = self._tag_to_connector @ covariance @ self._tag_to_connector.T
        sigma = np.sqrt(np.clip(np.diag(signal), 0.0, None))
        return np.concatenate([sigma[:3], np.degrees(sigma[3:])])

    def _well_spread(self, ids: np.ndarray) -> bool:
        """Corners span at least one square in both directions (not all on one line)."""
        points = self.object_corners[ids][:, :2]
        spread = np.linalg.svd(points - points.mean(axis=0), compute_uv=False)
        return bool(spread[-1] / np.sqrt(len(ids)) > 0.25 * self.variant.board.square_mm)

    def _solve_pnp(
        self, objects: np.ndarray, image: np.ndarray, seed: np.ndarray | None = None
    ) -> np.ndarray | None:
        """IPPE then LM, or LM alone from `seed`; None when IPPE finds no solution
        (degenerate corners)."""
        camera = self.camera
        if seed is not None:
            rvec, tvec = cv2.solvePnPRefineLM(
                objects, image, camera.camera_matrix, camera.dist_coeffs, *_rvec_tvec(seed)
            )
            return _transform(rvec, tvec)
        _, rvecs, tvecs, errors = cv2.solvePnPGeneric(
            objects, image, camera.camera_matrix, camera.dist_coeffs, flags=cv2.SOLVEPNP_IPPE
        )
        if not rvecs:
            return None
        prior = self.last if self.last is not None else self.nominal
        candidates = [_transform(r, t) for r, t in zip(rvecs, tvecs, strict=True)]
        errors = np.ravel(errors)
        if len(candidates) == 2 and errors[1] < 1.5 * errors[0] + 0.05:
            # Ambiguous flip: both explain the corners, so trust the one near the prior.
            candidates.sort(key=lambda pose: rotation_angle_deg(pose[:3, :3] @ prior[:3, :3].T))
        rvec, tvec = _rvec_tvec(candidates[0])
        rvec, tvec = cv2.solvePnPRefineLM(
            objects, image, camera.camera_matrix, camera.dist_coeffs, rvec, tvec
        )
        return _transform(rvec, tvec)

    def _near_nominal(self, camera_T_tag: np.ndarray) -> bool:
        offset = self._nominal_inverse @ camera_T_tag
        return bool(
            np.linalg.norm(offset[:3, 3]) <= self.settings.max_deviation_mm
            and rotation_angle_deg(offset[:3, :3]) <= self.settings.max_deviation_deg
        )


def _within(sigma: np.ndarray, limit: float | None) -> bool:
    return limit is None or bool(np.all(sigma <= limit))


def _probe_offsets(spec) -> np.ndarray:
    """Where the quadrant test samples around a corner (mm): in the white strips, half a
    square out along both board axes."""
    near, far = (spec.square_mm - spec.marker_mm) / 4.0, spec.square_mm / 2.0
    signs = np.array([[1, 1], [-1, -1], [1, -1], [-1, 1]], dtype=float)
    return np.concatenate([signs * [near, far], signs * [far, near]])


def _quadrant_signs(variant: Variant) -> np.ndarray:
    """+1 where a corner's (+x, +y) quadrant is printed black (samples 2+3 brighter than 0+1)."""
    spec = variant.board
    pattern = board_pattern(spec)
    corners = chessboard_corners(spec)
    probe = corners[:, :2] + (spec.square_mm - spec.marker_mm) / 4.0  # in the white strip
    return np.where(pattern.reflectance(probe[:, 0], probe[:, 1]) < 0.5, 1.0, -1.0)


def _bilinear(gray: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Grey values at sub-pixel points (pixel centres at integers), clamped at the border."""
    height, width = gray.shape
    x = np.clip(points[:, 0], 0, width - 1.001)
    y = np.clip(points[:, 1], 0, height - 1.001)
    x0, y0 = x.astype(int), y.astype(int)
    fx, fy = x - x0, y - y0
    at = y0 * width + x0
    image = gray.ravel()
    top = image[at] * (1 - fx) + image[at + 1] * fx
    bottom = image[at + width] * (1 - fx) + image[at + width + 1] * fx
    return top * (1 - fy) + bottom * fy


def _rms(camera, camera_T_tag: np.ndarray, objects: np.ndarray, image: np.ndarray) -> float:
    residual = project(camera, camera_T_tag, objects) - image
    return float(np.sqrt(np.mean(np.sum(residual**2, axis=1))))


def _rvec_tvec(camera_T_tag: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    rvec, _ = cv2.Rodrigues(camera_T_tag[:3, :3])
    return rvec, camera_T_tag[:3, 3].reshape(3, 1).copy()


def _transform(rvec: np.ndarray, tvec: np.ndarray) -> np.ndarray:
    rotation, _ = cv2.Rodrigues(np.asarray(rvec, dtype=float))
    return make_transform(rotation, np.ravel(tvec))
