"""Dense refinement: the tag pose that best explains the image pixels themselves.

Corners give a pose to a few hundredths of a pixel; the tag's tilt, which the lever from
the tag to the connector turns into millimetres, needs better. This stage fits the 6D pose
by Gauss-Newton directly on the camera's pixels: each pixel near an edge of the print is
predicted as `gain * S(x) + offset`, where x is where the pixel's ray meets the tag plane
and S is the print blurred as the camera blurs it, stored finely enough (16 px/mm) that
interpolating S is exact to a fraction of a grey level. Nothing is resampled from the
camera image, so no interpolation blur or aliasing enters the fit.

The light is fitted too, per frame: offset, gain, a gain gradient across the tag (uneven
light) and a mid-tone bend (a gamma other than 1). Three more unknowns absorb a blur other
than the template's (motion blur, defocus): a change dC of the blur's covariance changes S
by (dC : grad grad S) / 2, to first order; `blur_px` of a fit turns it into the blur seen,
which the caller uses to rebuild the template when it is far off (`set_blur`), or holds
at zero (`blur_held`) when the residuals are the model's error rather than the blur.
Residuals get Huber weights, so a glint or an occluder's blurred edge cannot pull the
pose, and saturated pixels are left out, since clipping breaks the linear light model.
The first fit uses the cells the detection vouches for (all of them when every corner was
found, else each found corner's own cell and those its quadrant probes fall in, and the
bit cell of each decoded marker); the final fit is on the cells that fit explains, chosen
by the pixels alone. So a corner that drops out
(glare on one of its squares) does not switch the final fit to other pixels.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import cv2
import numpy as np

from tracking.board import BoardSpec, chessboard_corners, make_board
from tracking.geometry import make_transform
from tracking.render import board_texture, normalise, project
from tracking.variant import Variant

HUBER_K = 1.5  # in robust sigmas: the usual 95 %-efficiency point
MIN_PIXELS = 200
# offset, gain, mid-tone bend, gain gradient x and y (per tag width), blur dC xx, xy, yy
INITIAL_LIGHT = np.array([0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
LIGHT = len(INITIAL_LIGHT)
GRADIENT = slice(3, 5)  # the gain gradient: from the flat print, held in the fit
BLUR_CHANGE = slice(5, LIGHT)  # dC: what a template rebuilt at the blur seen holds
# The Jacobian's rows, as indices into (light, pose step): those the Gauss-Newton steps
# lead, so that they are a leading block of rows (a view).
ORDER = np.r_[0:3, LIGHT : LIGHT + 6, BLUR_CHANGE.start : LIGHT, GRADIENT.start : GRADIENT.stop]
POSE_ROWS = slice(3, 9)
FREE = 12  # rows the Gauss-Newton steps: all but the gradient
BLUR_HELD = 9  # ... while the blur change is held at zero
FLAT_BAND = 0.01  # of the steepest slope: print this flat says nothing of the pose
FLAT_EVERY = 7  # 1 in this many of the box's flat pixels fits the light (at strides up to it)
OUTLIER_SIGMAS = 3.0
MAX_OUTLIER_SHARE = 0.05  # of a cell's pixels: above it, something covers part of the cell
# ... and above this, something covers it. Unhidden cells of frames from other renderers
# reach 12 % (model error has heavy tails), covered ones 95-100 %.
HIDDEN_SHARE = 0.3
GROW_ROUNDS = 3  # fits on the cells the last one explains, after the first
MIN_CELL_PIXELS = 4
REMAP_ROW = 1024
RESELECT_PX = 0.25
# A pixel whose slope is above EDGE_BAND lies within 1.8 blur sigmas of an edge, so above
# FLAT_BAND (3.0 sigmas) until the tag moves 1.2 sigmas: while it moves less than this, the
# pixels near the edges and on flat print chosen before hold every pixel a selection can take.
RESELECT_FROM_SIGMAS = 1.0
SELECTIONS_KEPT = 4  # pixel selections kept: a partly hidden tag's use up to three a frame
BOX_PAD_PX = 2
EDGE_BAND = 0.2  # of the steepest slope: a band of +-1.8 blur sigmas around each edge
ALL, SLOPE = "all", "slope"  # channel sets of the template tables: to fit, to choose pixels
MIN_NOISE = 1.0  # grey levels: below it the residuals are model error, not noise to weigh
SATURATED = (1, 254)  # grey levels outside which a pixel is clipped
TILE_PX = 16  # image px: the tiles whose pixels' errors the covariance takes as one


@dataclass(frozen=True)
class DenseFit:
    """A refined pose and its covariance (6 x 6: v in mm, w in rad, on the right of the
    pose), from the residual noise and the pixels' information."""

    camera_T_tag: np.ndarray
    covariance: np.ndarray
    photometric: np.ndarray  # INITIAL_LIGHT's unknowns (grey levels, blur change in mm^2)
    residual_scale: float  # robust sigma of the residuals, grey levels
    converged: bool = True  # the last step was below the convergence limits
    blur_px: float = 0.0  # optical blur (Gaussian sigma, image px) the fit saw
    noise: float = MIN_NOISE  # the frame's own noise (grey levels) on the fit's flat print


@dataclass(frozen=True)
class _Selection:
    """The pixels of a fit at one pose (flat indices): those on the print's edges, and
    those on flat print that fit the light, with the light gradient's design there
    (`_light_design`)."""

    edges: np.ndarray
    flat: np.ndarray
    design: np.ndarray | None


@dataclass(frozen=True)
class _Candidates:
    """The pixels a selection may hold near the pose they were chosen at (`outline`, the
    tag's outline in image px): those near the print's edges, and those chosen on flat
    print (`flat` of them)."""

    outline: np.ndarray
    pixels: np.ndarray
    flat: np.ndarray


@dataclass(frozen=True)
class _Linearisation:
    """A fit's last Gauss-Newton system, carried to its final pose: where it was made
    (selection, unclipped pixels, final pose and light), the pixels' values and residuals
    there (to first order), the Jacobian's rows, the weights and the normal matrix's
    inverse."""

    selection: _Selection
    unclipped: np.ndarray
    pose: np.ndarray
    photometric: np.ndarray
    values: np.ndarray
    residual: np.ndarray
    rows: np.ndarray
    weights: np.ndarray
    inverse: np.ndarray


class DenseRefiner:
    """Photometric pose refinement for one variant and camera (pixels, mm, rad inside)."""

    def __init__(
        self,
        variant: Variant,
        px_per_mm: float,
        image_blur_px: float,
        iterations: int,
        stride: int,
        probe_offsets: np.ndarray,
    ):
        spec = variant.board
        self.camera = variant.camera
        self.iterations = iterations
        self.probe_offsets = probe_offsets
        self.corners = chessboard_corners(spec)[:, :2]
        # each marker's centre on the board (mm), in the board's marker order
        self.marker_centres = np.array(make_board(spec).getObjPoints(), float).mean(axis=1)[:, :2]
        self.cuts = _flat_cuts(spec)
        self.cells = _cells(*self.cuts)
        self.margin_mm = 0.25 * spec.square_mm  # the printed white strip around the squares
        self.px_per_mm = px_per_mm
        self.variant = variant
        self.image_px_per_mm = _image_px_per_mm(variant)
        self.centre = np.array([spec.width_mm, spec.height_mm]) / 2.0
        self.distance_scale = max(float(variant.camera_T_tag_rest[2, 3]) / 90.0, 1.0)
        self._texture: np.ndarray | None = None
        self.blur_held = False  # the fits keep the blur change at zero (the caller decides)
        self.set_blur(image_blur_px)
        self.stride = stride
        self.normalised = _normalised_pixel_grid(self.camera).reshape(-1, 2)
        # homogeneous, (3, pixels): a ray set self.rays[:, pixels].T has contiguous columns
        self.rays = np.vstack([self.normalised.T, np.ones(len(self.normalised))])
        inner = np.zeros((self.camera.height, self.camera.width), bool)
        inner[1:-1, 1:-1] = True
        self._inner = inner.ravel()  # pixels with four neighbours
        m = self.margin_mm
        self.outline = np.array([[-m, -m, 0], [spec.width_mm + m, -m, 0],
                                 [spec.width_mm + m, spec.height_mm + m, 0],
                                 [-m, spec.height_mm + m, 0]], dtype=float)  # fmt: skip
        # `_selected`'s last few, by their cells: their outline (image px), selection and
        # the candidates it was chosen from
        self._selections: dict[bytes, tuple[np.ndarray, _Selection, _Candidates | None]] = {}
        # the last `refine` on a partly hidden tag: its detection's `_key`, the cells it ended on
        self._explained: tuple[bytes, np.ndarray] | None = None
        self._rays: tuple[np.ndarray, np.ndarray] | None = None
        self._tiles: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
        self._linearised: _Linearisation | None = None  # the last fit's

    def set_blur(self, image_blur_px: float) -> None:
        """Rebuild the template for an optical blur (Gaussian sigma, image px)."""
        self.image_blur_px = image_blur_px
        if self._texture is None:  # sampling the print is the slow part: once per refiner
            self._texture = _texture(self.variant, self.px_per_mm, self.margin_mm)
        maps = _template_maps(self.variant, self._texture, self.px_per_mm, image_blur_px)
        # remap interpolates up to four channels at once, and four (or one) several times
        # faster than two or three: S, its gradient and the slope (to choose pixels) in one
        # table, the second derivatives in another
        second = np.zeros(maps.shape[:2] + (4,), np.float32)
        second[:, :, :3] = maps[:, :, 3:6]
        self.tables = [np.ascontiguousarray(maps[:, :, [0, 1, 2, 6]]), second]
        self.steepest = float(maps[:, :, 6].max())
        self._reselect_px = RESELECT_FROM_SIGMAS * _total_blur_px(image_blur_px)
        self._selections = {}

    def refine(
        self,
        gray: np.ndarray,
        camera_T_tag: np.ndarray,
        ids: np.ndarray,
        light: np.ndarray | None = None,
        markers: np.ndarray | None = None,
    ) -> DenseFit | None:
        """Refined camera_T_tag from the image, given the ids of the corners seen (and the
        board indices of the markers decoded, if any); None if too little of the tag can be
        used or the fit does not converge. `light` is a previous fit's `photometric`, when
        `camera_T_tag` is that fit's pose (a still tag) or near it (tracking).

        With corners missing, the fit on the cells the detection vouches for is followed by
        fits on every cell the last fit explains, until that set settles (GROW_ROUNDS at
        most): the vouched cells are fewer than what an occluder leaves (the tilt hangs on
        the tag's extent), and a fit on a few cells explains the far ones only roughly. When
        nothing is hidden, the final fit uses the whole-tag pixel set, as with all corners:
        a corner lost to glare must not switch the fit to other pixels (the pose jumped
        10-20 sigma between them).

        Tracking a partly hidden tag (`light` given, the same corners and markers seen as
        by the last refine, which found cells hidden), the first fit is on the cells that one
        ended on: the occluder where it was. One round then follows it: when a cell that fit
        used is hidden, the fit is made again without; cells no longer explained leave, and
        cells explained again join, from the next frame on. A cell on the occluder's edge
        comes and goes from frame to frame (its share of outliers is near the limit), so
        settling every frame would fit twice.
        """
        whole = len(ids) == len(self.corners)
        markers = _no_markers(markers)
        key = self._key(ids, markers)
        explained, self._explained = self._explained, None  # the last refine's alone
        tracked = None
        if light is not None and explained is not None and explained[0] == key:
            tracked = explained[1]
        fitted = self._vouched(ids, markers) if tracked is None else tracked
        selection = self._selected(camera_T_tag, fitted)
        fit = self._fit(gray, camera_T_tag, selection, light)
        if fit is None or whole:
            return fit
        for _ in range(GROW_ROUNDS if tracked is None else 1):
            # the whole-tag pixels and light, chosen as with every corner seen
            whole_tag = self._selected(fit.camera_T_tag, None)
            clean, hidden = self._explained_cells(gray, fit, fitted, whole_tag)
            if not hidden.any():
                return self._fit(gray, fit.camera_T_tag, whole_tag, fit.photometric) or fit
            changed = clean != fitted if tracked is None else fitted & hidden
            if not changed.any():
                break
            fitted = clean
            # with the light across the cells now fitted: a gain off on far edges shifts them
            grown = self._selected(fit.camera_T_tag, clean)
            fit = self._fit(gray, fit.camera_T_tag, grown, fit.photometric) or fit
        self._explained = (key, clean)
        return fit

    def _noise(self, gray: np.ndarray, flat: np.ndarray) -> float:
        """The frame's own noise (grey levels, 1-sigma): robust spread of each flat-print
        pixel against the mean of its four neighbours, which is (5/4) sigma^2 for white
        noise. Flat print has no edge to model, so this owns nothing of the fit's error."""
        width = self.camera.width
        pixels = flat[self._inner[flat]]
        if len(pixels) < MIN_PIXELS // 4:
            return MIN_NOISE
        image = gray.ravel()
        around = (image[pixels - 1].astype(float) + image[pixels + 1] + image[pixels - width]
                  + image[pixels + width]) / 4.0  # fmt: skip
        spread = 1.4826 * _median(np.abs(image[pixels] - around))
        return float(spread / np.sqrt(1.25))

    def _fit(
        self,
        gray: np.ndarray,
        seed: np.ndarray,
        selection: _Selection,
        light: np.ndarray | None,
    ) -> DenseFit | None:
        """Gauss-Newton from `seed` on the selection's edge pixels of the image, with the
        light gradient of its flat ones, from a fit's `light` if given. Without it the first
        step is unweighted (far from the fit every edge pixel looks an outlier) and its
        covariance not one to report (its residuals come before the light was fitted)."""
        warm = light is not None
        pixels = selection.edges
        values = gray.ravel()[pixels].astype(float)
        unclipped = (values > SATURATED[0]) & (values < SATURATED[1])
        if unclipped.sum() < MIN_PIXELS:
            return None
        values = values[unclipped]
        # the selection's own array when nothing is clipped: the rays and tiles kept for it
        used = pixels[unclipped] if len(values) < len(pixels) else pixels
        rays = self._rays_of(used)
        pose = seed.copy()
        photometric = (light if warm else INITIAL_LIGHT).copy()
        unknowns = BLUR_HELD if self.blur_held else FREE
        known = self._still_step(selection, unclipped, values, seed, light, unknowns)
        photometric[GRADIENT] = self._light_gradient(gray, selection)
        if known is not None:
            pose, _ = _stepped(pose, photometric, known, unknowns)
        converged = False
        for iteration in range(self.iterations):
            rows, residual = _linearise(
                pose, rays, self._sample, values, photometric, self._light_xy, unknowns
            )
            solved = _robust_step(rows, residual, robust=warm or iteration > 0)
            if solved is None:
                return None
            stepped, inverse, scale, root = solved
            pose, step = _stepped(pose, photometric, stepped, unknowns)
            # Near the fit steps shrink over tenfold per iteration: what is left is under
            # 1e-4 mm (at 90 mm; it scales with the distance) and 5e-6 rad.
            converged = (
                np.abs(step[LIGHT : LIGHT + 3]).max() < 1e-3 * self.distance_scale
                and np.abs(step[LIGHT + 3 :]).max() < 5e-5
            )
            if converged and (warm or iteration > 0):
                break
        # the residuals after the last step, to first order
        residual = residual - stepped @ rows
        self._linearised = _Linearisation(
            selection, unclipped, pose, photometric, values, residual, rows, root * root, inverse
        )
        tiles = self._tiles_of(used)
        return DenseFit(
            pose, _pose_covariance(rows, residual, root, inverse, *tiles), photometric,
            scale, bool(converged), self._blur_seen(photometric),
            self._noise(gray, selection.flat),
        )  # fmt: skip

    def _still_step(
        self,
        selection: _Selection,
        unclipped: np.ndarray,
        values: np.ndarray,
        seed: np.ndarray,
        light: np.ndarray | None,
        unknowns: int,
    ) -> np.ndarray | None:
        """A still tag's first step (unknowns' rows), when the fit starts where the last one
        ended, on its pixels: the last Gauss-Newton system, which holds there, with this
        frame's values. It is the step a linearisation would give, at a tenth the cost,
        with last frame's weights (the steps after it weigh this frame's residuals)."""
        last = self._linearised
        if (
            light is None
            or last is None
            or last.selection is not selection
            or len(last.rows) != unknowns
            or not np.array_equal(last.pose, seed)
            or not np.array_equal(last.photometric, light)
            or not np.array_equal(last.unclipped, unclipped)
        ):
            return None
        residual = last.residual + (values - last.values)
        return last.inverse @ (last.rows @ (last.weights * residual))

    def _tiles_of(self, pixels: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The pixels (flat indices) in the order of their TILE_PX x TILE_PX image tiles,
        and where each tile starts in that order; kept for the last pixel set."""
        if self._tiles is None or self._tiles[0] is not pixels:
            width = self.camera.width
            across = -(-width // TILE_PX)
            tiles = (pixels // width // TILE_PX) * across + (pixels % width) // TILE_PX
            order = np.argsort(tiles, kind="stable")
            starts = np.flatnonzero(np.diff(tiles[order], prepend=-1))
            self._tiles = (pixels, order, starts)
        return self._tiles[1:]

    def _rays_of(self, pixels: np.ndarray) -> np.ndarray:
        """Homogeneous rays (N, 3, contiguous columns) of pixels; kept for the last set."""
        if self._rays is None or self._rays[0] is not pixels:
            self._rays = (pixels, self.rays[:, pixels].T)
        return self._rays[1]

    def _light_gradient(self, gray: np.ndarray, selection: _Selection) -> np.ndarray:
        """The gain gradient (x, y per tag width), from the selection's flat print alone.

        Fitted with the pose on edge pixels, a gradient trades with a tilt (both shift the
        edges in proportion across the tag); flat print is blind to the pose, and in the
        Gauss-Newton it would only dilute the edges, so it is fitted apart, first.
        """
        design = selection.design
        if design is None:
            return np.zeros(2)  # the gradient acts on white print: too little of it to tell
        values = gray.ravel()[selection.flat].astype(float)
        coef = _least_squares(design, values, np.ones(len(values)))
        for _ in range(2):  # reweighted: a glint or an occluder on flat print must not tilt it
            if coef is None:
                return np.zeros(2)
            error = np.abs(values - coef @ design)
            scale = HUBER_K * max(1.4826 * _median(error), MIN_NOISE)
            coef = _least_squares(design, values, 1.0 / np.maximum(error / scale, 1.0))
        if coef is None or abs(coef[1]) < 1e-6:
            return np.zeros(2)
        return np.clip(coef[2:] / coef[1], -1.0, 1.0)

    def _light_design(self, s: np.ndarray, plane: np.ndarray) -> np.ndarray | None:
        """The light gradient's design (4, N): 1, S, S x, S y from S at flat-print plane
        points (N, 2); None with too little white or black print."""
        white = s > 128.0
        if white.sum() < MIN_PIXELS // 4 or (~white).sum() < MIN_PIXELS // 4:
            return None
        design = np.empty((4, len(s)))  # C order: the least squares run along its rows
        design[0], design[1] = 1.0, s
        np.multiply(s, self._light_xy(plane), out=design[2:])
        return design

    def _light_xy(self, plane: np.ndarray) -> np.ndarray:
        """Tag-plane points (N, 2) as the light gradient's coordinates (2, N): per tag width,
        0 at the tag's centre (so the gradient does not trade with the gain)."""
        return (plane.T - self.centre[:, None]) * (0.5 / self.centre[0])

    def _blur_seen(self, photometric: np.ndarray) -> float:
        """The optical blur (image px) the fitted blur change dC points to."""
        variance_mm2 = (_total_blur_px(self.image_blur_px) / self.image_px_per_mm) ** 2
        seen_mm2 = variance_mm2 + 0.5 * (photometric[5] + photometric[7])
        seen_px2 = max(seen_mm2, 0.0) * self.image_px_per_mm**2 - 1.0 / 12.0
        return float(np.sqrt(max(seen_px2, 0.0)))

    def _explained_cells(
        self, gray: np.ndarray, fit: DenseFit, seen: np.ndarray, whole_tag: _Selection
    ) -> tuple[np.ndarray, np.ndarray]:
        """Per cell (plus a last False for the margin): few of its pixels (`whole_tag`'s,
        chosen as with every corner seen) are outliers of the fit, so nothing hides it; and
        whether it is hidden (more than HIDDEN_SHARE are, with enough pixels to tell).

        "Few" is MAX_OUTLIER_SHARE, or twice the median share of the cells the fit was on
        (`seen`), if more, next to a hidden cell: the occluder that hides one crosses its
        neighbours. Elsewhere it is HIDDEN_SHARE: the model's error has heavy tails (real
        photos' sharpening halos and print texture, VTK's texture filtering), a cell far
        from any hidden one reaches 10-40 %, and the fit on the whole tag uses it as well.
        """
        plane = self._plane_of(fit.camera_T_tag, whole_tag.edges)
        shading = _shading(fit.photometric, self._light_xy(plane))
        seen_print, _ = _seen_print(self._sample(plane), fit.photometric, shading)
        residual = gray.ravel()[whole_tag.edges] - seen_print
        cells = self._cell_of(plane)
        counted = cells >= 0
        outlier = np.abs(residual[counted]) > OUTLIER_SIGMAS * fit.residual_scale
        size = len(self.cells)
        total = np.bincount(cells[counted], minlength=size)
        bad = np.bincount(cells[counted], weights=outlier, minlength=size)
        counted = total >= MIN_CELL_PIXELS
        share = bad / np.maximum(total, 1)
        vouched = counted & seen[:-1]
        allowed = max(MAX_OUTLIER_SHARE, 2.0 * np.median(share[vouched]) if vouched.any() else 0.0)
        hidden = counted & (share > max(HIDDEN_SHARE, allowed))
        grid = (len(self.cuts[1]) - 1, len(self.cuts[0]) - 1)
        near = cv2.dilate(hidden.reshape(grid).astype(np.uint8), np.ones((3, 3), np.uint8))
        limit = np.where(near.ravel() > 0, allowed, max(HIDDEN_SHARE, allowed))
        clean = counted & (share <= limit)
        return np.append(clean, False), np.append(hidden, False)

    def _selected(self, camera_T_tag: np.ndarray, cells: np.ndarray | None) -> _Selection:
        """`_select` in `cells` (the whole tag if None), kept while the tag moves less than
        RESELECT_PX (a tag at rest, or slowly moving, reuses it); on the whole tag, chosen
        again from its candidates while it moves less than RESELECT_FROM_SIGMAS blurs. One
        per set of cells: a partly hidden tag's fits use the vouched cells', the whole tag's
        and the grown ones'."""
        key = b"" if cells is None else cells.tobytes()
        outline = project(self.camera, camera_T_tag, self.outline)
        if key in self._selections:
            made, selection, candidates = self._selections[key]
            if np.abs(outline - made).max() < RESELECT_PX:
                return selection
            if (
                candidates is not None
                and np.abs(outline - candidates.outline).max() < self._reselect_px
            ):
                selection = self._reselect(camera_T_tag, candidates)
                self._selections[key] = (outline, selection, candidates)
                return selection
        if len(self._selections) >= SELECTIONS_KEPT:
            self._selections.clear()
        selection, candidates = self._select(camera_T_tag, outline, cells)
        self._selections[key] = (outline, selection, candidates)
        return selection

    def _vouched(self, ids: np.ndarray, markers: np.ndarray) -> np.ndarray | None:
        """`_seen_cells` when corners are missing, else None (the whole tag)."""
        return self._seen_cells(ids, markers) if len(ids) < len(self.corners) else None

    def _key(self, ids: np.ndarray, markers: np.ndarray) -> bytes:
        """What the detection is: the markers count only when corners are missing."""
        whole = len(ids) == len(self.corners)
        # one integer type: the detector's ids are int32, the tracked corners' int64
        ids, markers = ids.astype(np.int64), markers.astype(np.int64)
        return ids.tobytes() + (b"" if whole else b"|" + markers.tobytes())

    def _select(
        self, camera_T_tag: np.ndarray, outline: np.ndarray, seen: np.ndarray | None
    ) -> tuple[_Selection, _Candidates | None]:
        """Pixels whose centres see the print's slope, on a lattice of 1 in the refiner's
        `stride` pixels on the whole tag, every pixel in the cells `seen`, if given; and 1
        in FLAT_EVERY of the box's pixels on flat print (in those cells), to fit the light
        and measure the noise. On the whole tag, with the candidates for a selection near
        this pose (the tag's `outline` in image px); none in cells, whose borders cross the
        edges that run across them.

        Flat print says nothing about the pose. Choosing by where each pixel centre falls
        keeps the band around every edge symmetric: pixels on one side only would turn any
        blur mismatch into a shift of the edge.
        """
        # A lattice (blind to where the edges fall); a partly hidden tag needs all its pixels.
        stride = self.stride if seen is None else 1
        pixels = self._box_pixels(camera_T_tag, stride, seen)
        plane = self._plane_of(camera_T_tag, pixels)
        if seen is not None:
            inside = seen[self._cell_of(plane)]
            pixels, plane = pixels[inside], plane[inside]
        print_s, slope = self._sample(plane, SLOPE)
        near = slope >= FLAT_BAND * self.steepest
        flat = ~near & self._in_cells(plane)
        # `stride` in every FLAT_EVERY of the lattice's: the same share of the box at any stride
        flat[flat] = np.arange(np.count_nonzero(flat)) * stride % FLAT_EVERY < stride
        candidates = None
        if seen is None:
            kept = near | flat
            candidates = _Candidates(outline, pixels[kept], flat[kept])
        return self._selection(pixels, plane, print_s, slope, flat), candidates

    def _reselect(self, camera_T_tag: np.ndarray, candidates: _Candidates) -> _Selection:
        """`_select`'s pixels on the whole tag chosen from its candidates, the tag moved by
        less than RESELECT_FROM_SIGMAS blurs: the same edge pixels, and those of its flat
        print that still are."""
        pixels = candidates.pixels
        plane = self._plane_of(camera_T_tag, pixels)
        print_s, slope = self._sample(plane, SLOPE)
        flat = candidates.flat & (slope < FLAT_BAND * self.steepest) & self._in_cells(plane)
        return self._selection(pixels, plane, print_s, slope, flat)

    def _selection(
        self,
        pixels: np.ndarray,
        plane: np.ndarray,
        print_s: np.ndarray,
        slope: np.ndarray,
        flat: np.ndarray,
    ) -> _Selection:
        """The selection of `pixels` whose `slope` makes them edge pixels, with the `flat`
        ones and the light gradient's design on those."""
        edges = slope > EDGE_BAND * self.steepest
        design = self._light_design(print_s[flat].astype(float), plane[flat])
        return _Selection(pixels[edges], pixels[flat], design)

    def _box_pixels(
        self, camera_T_tag: np.ndarray, stride: int, seen: np.ndarray | None = None
    ) -> np.ndarray:
        """Flat indices of 1 in `stride` pixels (a diagonal lattice) of the tag's box, or of
        the box round the cells `seen`, if any."""
        width, height = self.camera.width, self.camera.height
        corners = self.outline
        if seen is not None and seen.any():
            rectangles = self.cells[seen[:-1]].reshape(-1, 2)
            low, high = rectangles.min(axis=0), rectangles.max(axis=0)
            corners = np.array([[low[0], low[1], 0], [high[0], low[1], 0],
                                [high[0], high[1], 0], [low[0], high[1], 0]])  # fmt: skip
        outline = project(self.camera, camera_T_tag, corners)
        c0, r0 = np.maximum(np.floor(outline.min(axis=0)).astype(int) - BOX_PAD_PX, 0)
        c1, r1 = np.minimum(np.ceil(outline.max(axis=0)).astype(int) + BOX_PAD_PX, [width, height])
        rows = np.arange(r0, r1)
        # each row's lattice columns, from its first one: (row + col) % stride == 0
        cols = (c0 + (-(rows + c0)) % stride)[:, None] + np.arange(0, max(c1 - c0, 0), stride)
        return (rows[:, None] * width + cols)[cols < c1]

    def _plane_of(self, camera_T_tag: np.ndarray, pixels: np.ndarray) -> np.ndarray:
        """Where the rays of pixels (flat indices) meet the tag plane: (N, 2) mm with
        contiguous columns."""
        h = np.linalg.inv(camera_T_tag[:3][:, [0, 1, 3]])  # image to plane
        u, v = self.rays[0, pixels], self.rays[1, pixels]
        w = h[2, 0] * u + h[2, 1] * v + h[2, 2]
        plane = np.empty((2, len(pixels)))
        np.divide(h[0, 0] * u + h[0, 1] * v + h[0, 2], w, out=plane[0])
        np.divide(h[1, 0] * u + h[1, 1] * v + h[1, 2], w, out=plane[1])
        return plane.T

    def _cell_of(self, points: np.ndarray) -> np.ndarray:
        """Index into `cells` of the cell holding each point, -1 in the outer margin."""
        xs, ys = self.cuts
        ix = np.searchsorted(xs, points[:, 0]) - 1
        iy = np.searchsorted(ys, points[:, 1]) - 1
        return np.where(self._in_cells(points), iy * (len(xs) - 1) + ix, -1)

    def _in_cells(self, points: np.ndarray) -> np.ndarray:
        """Whether each point is in a cell (not the outer margin), cheaper than `_cell_of`.
        A point on a cut belongs to the cell before it."""
        (xs, ys), x, y = self.cuts, points[:, 0], points[:, 1]
        return (x > xs[0]) & (x <= xs[-1]) & (y > ys[0]) & (y <= ys[-1])

    def _sample(self, plane: np.ndarray, channels: str = ALL) -> np.ndarray:
        """S and its derivatives (per mm) at plane points (N, 2): rows [S, Sx, Sy, Sxx, Sxy,
        Syy] (6, N) float64 for channels ALL, [S, |grad S|] (2, N) float32 for SLOPE (S not
        corrected for the interpolation's overshoot)."""
        count = len(plane)
        # remap wants maps shorter than 32767 on each side, and not empty: lay the points
        # out in rows, one at least.
        coords = np.empty((2, max(-(-count // REMAP_ROW), 1) * REMAP_ROW), np.float32)
        coords[:, count:] = 0.0
        np.multiply(plane.T, self.px_per_mm, out=coords[:, :count], casting="unsafe")
        coords[:, :count] += self.margin_mm * self.px_per_mm - 0.5
        u, v = (c.reshape(-1, REMAP_ROW) for c in coords)

        def remapped(table: np.ndarray) -> np.ndarray:
            sampled = cv2.remap(table, u, v, cv2.INTER_LINEAR, borderMode=cv2.BORDER_REPLICATE)
            return sampled.reshape(-1, 4)[:count].T

        first = remapped(self.tables[0])
        if channels == SLOPE:
            return first[[0, 3]]
        # one contiguous row per channel: the fit's arithmetic runs along them
        values = np.empty((6, count))
        values[:3] = first[:3]
        values[3:] = remapped(self.tables[1])[:3]
        # Bilinear interpolation overshoots a curved S by f(1 - f) h^2 S'' / 2 per axis; the
        # curvature is at hand, so take it off (the pose's fixed point hangs on S itself).
        overshoot = coords[:, :count] - np.floor(coords[:, :count])
        overshoot *= 1.0 - overshoot
        curvature = overshoot[0] * values[3] + overshoot[1] * values[5]
        values[0] -= (0.5 / self.px_per_mm**2) * curvature
        return values

    def _seen_cells(self, ids: np.ndarray, markers: np.ndarray) -> np.ndarray:
        """Per cell (plus a last False for the margin's -1): vouched for by the detection.

        A found corner vouches for its own cell and the cells its quadrant probes fall in
        (the square edges that meet at it), a decoded marker for the cell of its bits. Only
        these, not the hull between them: an occluder inside that hull (a mouse on the
        board, among the corners found round it) would be in the first fit's pixels, and
        a fit that starts from the corners' pose cannot tell its edges from the print's.
        The cell borders run through flat print, so no edge is cut in half by a border.
        """
        corners = self.corners[ids]
        probes = (corners[:, None, :] + self.probe_offsets).reshape(-1, 2)
        points = np.concatenate([corners, probes, self.marker_centres[markers]])
        seen = np.zeros(len(self.cells) + 1, bool)
        seen[self._cell_of(points)] = True  # the margin's -1 is the last entry
        seen[-1] = False
        return seen


def _no_markers(markers) -> np.ndarray:
    return np.zeros(0, int) if markers is None else np.asarray(markers, dtype=int)


def _texture(variant: Variant, px_per_mm: float, margin_mm: float) -> np.ndarray:
    """The print's reflectance on the template grid, integrated exactly (rows, cols)."""
    spec = variant.board
    shape = (int(round((spec.height_mm + 2 * margin_mm) * px_per_mm)),
             int(round((spec.width_mm + 2 * margin_mm) * px_per_mm)))  # fmt: skip
    return board_texture(spec, (-margin_mm, -margin_mm), shape, px_per_mm)


def _template_maps(
    variant: Variant, texture: np.ndarray, px_per_mm: float, image_blur_px: float
) -> np.ndarray:
    """The print as the camera sees it (grey 0..255 on the tag plane) and its derivatives
    per mm, (rows, cols, 7): S, Sx, Sy, Sxx, Sxy, Syy and the slope |grad S|.

    Blur: the optics' Gaussian plus the pixel's own box (variance 1/12 px^2), taken into mm
    at the nominal distance, less the box the area-sampled texture already has.
    """
    scale = px_per_mm / _image_px_per_mm(variant)
    sigma = np.sqrt(max((_total_blur_px(image_blur_px) * scale) ** 2 - 1.0 / 12.0, 1e-6))
    grey = cv2.GaussianBlur((255.0 * texture).astype(np.float64), (0, 0), sigma)
    step = 1.0 / px_per_mm
    gy, gx = np.gradient(grey, step)
    gxy, gxx = np.gradient(gx, step)
    gyy = np.gradient(gy, step, axis=0)
    slope = np.hypot(gx, gy)
    return np.stack([grey, gx, gy, gxx, gxy, gyy, slope], axis=2).astype(np.float32)


def _total_blur_px(image_blur_px: float) -> float:
    """The optics' Gaussian with the pixel's own box (variance 1/12 px^2), image px."""
    return float(np.sqrt(image_blur_px**2 + 1.0 / 12.0))


def _image_px_per_mm(variant: Variant) -> float:
    spec = variant.board
    ends = project(
        variant.camera, variant.camera_T_tag_rest, np.array([[0, 0, 0], [spec.width_mm, 0, 0]])
    )
    return float(np.linalg.norm(ends[1] - ends[0]) / spec.width_mm)


def _normalised_pixel_grid(camera) -> np.ndarray:
    """(height, width, 2) undistorted normalised image coordinates of every pixel centre."""
    cols, rows = np.meshgrid(np.arange(camera.width, dtype=float), np.arange(camera.height))
    normalised = normalise(camera, np.stack([cols.ravel(), rows.ravel()], axis=1))
    return normalised.reshape(camera.height, camera.width, 2)


def _rays_in_tag(camera_T_tag: np.ndarray, rays: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The camera centre (3,) and the ray directions (3, N: a contiguous row per axis) in
    the tag's frame."""
    rotation, translation = camera_T_tag[:3, :3], camera_T_tag[:3, 3]
    return -rotation.T @ translation, rotation.T @ rays.T


def _linearise(
    camera_T_tag: np.ndarray,
    rays: np.ndarray,
    sample: Callable[[np.ndarray], np.ndarray],
    values: np.ndarray,
    photometric: np.ndarray,
    light_xy: Callable[[np.ndarray], np.ndarray],
    unknowns: int = len(ORDER),
) -> tuple[np.ndarray, np.ndarray]:
    """The Jacobian's first `unknowns` rows (unknowns, N: ORDER's, of the predicted grey
    levels) and the residuals (N,).

    Unknowns: INITIAL_LIGHT's and the pose step (v mm, w rad) on the right,
    camera_T_tag @ exp(step). The step moves the tag point p a pixel's ray meets by
    q = v + w x p; sliding back along the ray (direction d) to the plane, the ray meets the
    plane at p - q + (q_z / d_z) d.
    """
    origin, d = _rays_in_tag(camera_T_tag, rays)
    inverse_z = 1.0 / d[2]
    a, b = d[0] * inverse_z, d[1] * inverse_z  # the ray's slope against the plane's normal
    # (N, 2) with each column contiguous, as everything per pixel here
    plane = np.empty((2, len(a)))
    np.subtract(origin[0], origin[2] * a, out=plane[0])
    np.subtract(origin[1], origin[2] * b, out=plane[1])
    x, y = plane
    samples = sample(plane.T)
    xy = light_xy(plane.T)
    shading = _shading(photometric, xy)
    predicted, blurred = _seen_print(samples, photometric, shading)
    residual = values - predicted
    _, sx, sy, sxx, sxy, syy = samples
    # Grey change per unit change of the blurred print, where the light and bend put it.
    slope = photometric[1] * shading + photometric[2] * (1.0 - (2.0 / 255.0) * blurred)
    slope_x, slope_y = slope * sx, slope * sy
    along_ray = a * slope_x + b * slope_y  # grey change per unit q_z
    # Built row by row, each row contiguous.
    rows = np.empty((unknowns, len(x)))
    rows[0] = 1.0
    np.multiply(blurred, shading, out=rows[1])
    rows[2] = _bend(blurred)
    np.negative(slope_x, out=rows[3])
    np.negative(slope_y, out=rows[4])
    rows[5] = along_ray
    np.multiply(along_ray, y, out=rows[6])
    np.multiply(along_ray, -x, out=rows[7])
    rows[8] = slope_x * y - slope_y * x
    if unknowns > BLUR_HELD:
        np.multiply(0.5 * slope, sxx, out=rows[9])
        np.multiply(slope, sxy, out=rows[10])
        np.multiply(0.5 * slope, syy, out=rows[11])
    if unknowns > FREE:
        np.multiply(photometric[1] * blurred, xy, out=rows[12:14])
    return rows, residual


def _stepped(
    pose: np.ndarray, photometric: np.ndarray, stepped: np.ndarray, unknowns: int
) -> tuple[np.ndarray, np.ndarray]:
    """The pose after a Gauss-Newton step of the first `unknowns` of ORDER, and the step
    (light, pose); the light is stepped in place."""
    step = np.zeros(LIGHT + 6)
    step[ORDER[:unknowns]] = stepped
    photometric += step[:LIGHT]
    return pose @ _exp(step[LIGHT:]), step


def _shading(photometric: np.ndarray, xy: np.ndarray) -> np.ndarray:
    """The gain gradient's factor on the gain at light coordinates xy (2, N)."""
    return 1.0 + photometric[GRADIENT] @ xy


def _seen_print(
    samples: np.ndarray, photometric: np.ndarray, shading: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The grey levels the camera should see, and the print with the blur change applied,
    from S and its derivatives at the pixels' plane points (`_sample`'s rows) and the
    gradient's `_shading` there."""
    s, _, _, sxx, sxy, syy = samples
    offset, gain, bend, _, _, cxx, cxy, cyy = photometric
    blurred = s + 0.5 * (cxx * sxx + cyy * syy) + cxy * sxy
    return offset + (gain * shading) * blurred + bend * _bend(blurred), blurred


def _bend(blurred: np.ndarray) -> np.ndarray:
    """Zero at black and white (0 and 255), so it bends the mid-tones without trading with
    offset and gain: a gamma of 0.8 or 1.25 is mostly this."""
    return blurred * (255.0 - blurred) / 255.0


def _robust_step(
    rows: np.ndarray, residual: np.ndarray, robust: bool
) -> tuple[np.ndarray, np.ndarray, float, np.ndarray] | None:
    """Gauss-Newton step from the Jacobian's rows (unknowns, N), with Huber weights from the
    residuals if `robust`: the step, the inverse of the weighted normal matrix, the
    residuals' robust sigma and the square roots of the weights; None if the system is
    singular."""
    size = np.abs(residual)
    scale = max(1.4826 * _median(size), MIN_NOISE)
    root = np.ones(len(residual))
    if robust:  # Huber: 1 within HUBER_K sigmas, falling as 1 / |r| beyond
        root = np.sqrt(np.minimum((HUBER_K * scale) / np.maximum(size, 1e-300), 1.0))
        rows, residual = rows * root, residual * root  # sqrt(W): J^T W J is one A A^T
    try:
        inverse = np.linalg.inv(rows @ rows.T)
    except np.linalg.LinAlgError:
        return None
    step = inverse @ (rows @ residual)
    if not np.all(np.isfinite(step)):
        return None
    return step, inverse, scale, root


def _pose_covariance(
    rows: np.ndarray,
    residual: np.ndarray,
    root: np.ndarray,
    inverse: np.ndarray,
    order: np.ndarray,
    starts: np.ndarray,
) -> np.ndarray:
    """Covariance of the pose (its unknowns are POSE_ROWS) from the residuals themselves,
    tile by tile: the sandwich H^-1 (sum over tiles of g g^T) H^-1, g a tile's summed score
    J^T W r, of which only the pose's rows are formed (`rows` is J^T, unknowns x pixels;
    `order` puts the pixels tile by tile, each tile from its entry in `starts`).

    The textbook sigma^2 H^-1 holds for independent pixels. Neighbours are not: blur,
    demosaicing and JPEG correlate their noise, and the model's own error (print texture,
    sharpening halos, a blur of another shape) runs along whole edges. Pixels of different
    tiles are close to independent, so the spread of the tiles' scores measures what the
    pose really scatters by, model error included, with no factor tuned to one camera.
    """
    pull = (inverse[POSE_ROWS] @ rows) * (root * root * residual)  # each pixel's pull on the pose
    scores = np.add.reduceat(pull[:, order], starts, axis=1)
    held = len(starts)
    return scores @ scores.T * (held / max(held - 1, 1))


def _least_squares(
    design: np.ndarray, values: np.ndarray, weights: np.ndarray
) -> np.ndarray | None:
    """Coefficients of the design's rows (unknowns, N) that fit the values best with the
    residuals scaled by `weights`, by the normal equations (a few unknowns, well
    conditioned); None if singular."""
    weighted = design * (weights * weights)
    try:
        return np.linalg.solve(weighted @ design.T, weighted @ values)
    except np.linalg.LinAlgError:
        return None


def _median(values: np.ndarray) -> float:
    """np.median of a 1-D array, without its overhead (it runs on every fit step)."""
    count = len(values)
    middle = count // 2
    if count % 2:
        return float(np.partition(values, middle)[middle])
    low, high = np.partition(values, (middle - 1, middle))[middle - 1 : middle + 1]
    return float(0.5 * (low + high))


def _exp(step: np.ndarray) -> np.ndarray:
    rotation, _ = cv2.Rodrigues(step[3:].reshape(3, 1))
    return make_transform(rotation, step[:3])


def _flat_cuts(spec: BoardSpec) -> tuple[np.ndarray, np.ndarray]:
    """x and y lines (mm) cutting the board into cells whose borders run through flat print.

    Lines sit at k * square +- inset, with the inset reaching the middle of a marker's
    black border ring; inside a black square every line is flat.
    """
    border_cell = spec.marker_mm / (make_board(spec).getDictionary().markerSize + 2)
    inset = (spec.square_mm - spec.marker_mm) / 2.0 + border_cell / 2.0

    def cuts(squares: int) -> np.ndarray:
        grid = np.arange(squares + 1) * spec.square_mm
        return np.sort(np.concatenate([grid - inset, grid + inset]))

    return cuts(spec.squares_x), cuts(spec.squares_y)


def _cells(xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
    """(n, 4, 2) rectangles between consecutive cuts, row by row."""
    return np.array([
        [[x0, y0], [x1, y0], [x1, y1], [x0, y1]]
        for y0, y1 in zip(ys[:-1], ys[1:], strict=True)
        for x0, x1 in zip(xs[:-1], xs[1:], strict=True)
    ], dtype=float)  # fmt: skip
