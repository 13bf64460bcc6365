"""Dense refinement: the tag pose that best explains the image pixels themselves.

Corners give a pose to a few hundredths of a pixel; the tag's tilt, which the lever from
the tag to the connector turns into millimetres, needs better. This stage fits the 6D pose
by Gauss-Newton directly on the camera's pixels: each pixel near an edge of the print is
predicted as `gain * S(x) + offset`, where x is where the pixel's ray meets the tag plane
and S is the print blurred as the camera blurs it, stored finely enough (16 px/mm) that
interpolating S is exact to a fraction of a grey level. Nothing is resampled from the
camera image, so no interpolation blur or aliasing enters the fit.

Three more unknowns absorb a blur other than the expected one (motion blur, defocus): a
change dC of the blur's covariance changes S by (dC : grad grad S) / 2, to first order.
Residuals get Huber weights, so a glint or an occluder's blurred edge cannot pull the
pose, and saturated pixels are left out, since clipping breaks the linear light model.
Only cells known to be unoccluded take part: the whole tag when every corner was found,
otherwise the cells inside the hull of the found corners' quadrant probes.
"""

from __future__ import annotations

import cv2
import numpy as np

from tracking.board import board_pattern, chessboard_corners, make_board
from tracking.geometry import make_transform
from tracking.render import project, sample_pattern
from tracking.variant import BoardSpec, Variant

HUBER_K = 1.5  # in robust sigmas: the usual 95 %-efficiency point
MIN_PIXELS = 200
MIN_NOISE = 1.0  # grey levels: below it the residuals are model error, not noise to weigh
SATURATED = (1, 254)  # grey levels outside which a pixel is clipped


class DenseRefiner:
    """Photometric pose refinement for one variant and camera (pixels, mm, rad inside)."""

    def __init__(
        self,
        variant: Variant,
        px_per_mm: float,
        image_blur_px: float,
        iterations: int,
        probe_offsets: np.ndarray,
    ):
        spec = variant.board
        self.camera = variant.camera
        self.iterations = iterations
        self.probe_offsets = probe_offsets
        self.corners = chessboard_corners(spec)[:, :2]
        self.cells = _flat_bordered_cells(spec)
        self.margin_mm = 0.25 * spec.square_mm  # the printed white strip around the squares
        self.whole = _rectangle(-self.margin_mm, spec.width_mm + self.margin_mm,
                                -self.margin_mm, spec.height_mm + self.margin_mm)  # fmt: skip
        self.px_per_mm = px_per_mm
        self.maps = _template_maps(variant, px_per_mm, image_blur_px, self.margin_mm)
        self.normalised = _normalised_pixel_grid(self.camera)

    def refine(
        self, gray: np.ndarray, camera_T_tag: np.ndarray, ids: np.ndarray
    ) -> np.ndarray | None:
        """Refined camera_T_tag from the image, given the ids of the corners seen; None if
        too little of the tag can be used or the fit does not converge."""
        region = self.whole[None] if len(ids) == len(self.corners) else self._seen_cells(ids)
        if region is None:
            return None
        rows, cols = self._pixels_in(region, camera_T_tag)
        values = gray[rows, cols].astype(float)
        unclipped = (values > SATURATED[0]) & (values < SATURATED[1])
        rows, cols, values = rows[unclipped], cols[unclipped], values[unclipped]
        rays = self.normalised[rows, cols].astype(float)
        pose = camera_T_tag.copy()
        photometric = np.array([0.0, 1.0, 0.0, 0.0, 0.0])  # offset, gain, blur dC (mm^2)
        edges = None
        for _ in range(self.iterations):
            plane = _plane_points(pose, rays)
            samples = self._sample(plane)
            if edges is None:
                edges = _edge_pixels(samples)
                if edges.sum() < MIN_PIXELS:
                    return None
                rays, values, plane = rays[edges], values[edges], plane[edges]
                samples = samples[:, edges]
            jacobian, residual = _linearise(pose, plane, samples, values, photometric)
            step = _robust_step(jacobian, residual)
            if step is None:
                return None
            photometric += step[:5]
            pose = pose @ _exp(step[5:])
            if np.abs(step[5:8]).max() < 1e-5 and np.abs(step[8:]).max() < 1e-7:
                break
        return pose

    def _sample(self, plane: np.ndarray) -> np.ndarray:
        """S and its derivatives (per mm) at plane points: (6, N) for S, Sx, Sy, Sxx, Sxy, Syy.

        Bilinear in float: `cv2.remap` rounds positions to 1/32 px, a bias at this scale.
        """
        height, width = self.maps.shape[:2]
        u = np.clip((plane[:, 0] + self.margin_mm) * self.px_per_mm - 0.5, 0, width - 1.001)
        v = np.clip((plane[:, 1] + self.margin_mm) * self.px_per_mm - 0.5, 0, height - 1.001)
        u0, v0 = u.astype(int), v.astype(int)
        fu, fv = (u - u0)[:, None], (v - v0)[:, None]
        maps = self.maps
        top = maps[v0, u0] * (1 - fu) + maps[v0, u0 + 1] * fu
        bottom = maps[v0 + 1, u0] * (1 - fu) + maps[v0 + 1, u0 + 1] * fu
        values = (top * (1 - fv) + bottom * fv).T
        # Bilinear interpolation overshoots a curved S by f(1 - f) h^2 S'' / 2 per axis; the
        # curvature is at hand, so take it off (the pose's fixed point hangs on S itself).
        h2 = 0.5 / self.px_per_mm**2
        values[0] -= h2 * (
            fu[:, 0] * (1 - fu[:, 0]) * values[3] + fv[:, 0] * (1 - fv[:, 0]) * values[5]
        )
        return values

    def _seen_cells(self, ids: np.ndarray) -> np.ndarray | None:
        """(n, 4, 2) cells (mm) inside the hull of the seen corners' probes, or None.

        A straight-edged occluder that misses every probe misses their hull, and the cell
        borders run through flat print, so no edge is cut in half by the region's border.
        """
        probes = (self.corners[ids][:, None, :] + self.probe_offsets).reshape(-1, 2)
        hull = cv2.convexHull(probes.astype(np.float32)).reshape(-1, 2).astype(float)
        inside = np.all(_inside_convex(hull, self.cells.reshape(-1, 2)).reshape(-1, 4), axis=1)
        return self.cells[inside] if inside.any() else None

    def _pixels_in(
        self, polygons_mm: np.ndarray, camera_T_tag: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Row and column indices of the image pixels whose centres fall in the polygons."""
        flat = polygons_mm.reshape(-1, 2)
        image = project(self.camera, camera_T_tag, np.c_[flat, np.zeros(len(flat))])
        c0, r0 = np.maximum(np.floor(image.min(axis=0)).astype(int) - 1, 0)
        c1, r1 = np.minimum(
            np.ceil(image.max(axis=0)).astype(int) + 2, [self.camera.width, self.camera.height]
        )
        if c1 - c0 < 4 or r1 - r0 < 4:
            return np.zeros(0, int), np.zeros(0, int)
        mask = np.zeros((r1 - r0, c1 - c0), np.uint8)
        shifted = np.rint((image - [c0, r0]) * 16).astype(np.int32).reshape(-1, 4, 2)
        cv2.fillPoly(mask, list(shifted), 255, cv2.LINE_8, 4)
        rows, cols = np.nonzero(mask)
        return rows + r0, cols + c0


def _template_maps(
    variant: Variant, px_per_mm: float, image_blur_px: float, margin_mm: float
) -> np.ndarray:
    """The print as the camera sees it (grey 0..255 on the tag plane) and its derivatives
    per mm, (rows, cols, 6): S, Sx, Sy, Sxx, Sxy, Syy.

    Blur: the optics' Gaussian plus the pixel's own box (variance 1/12 px^2), taken into mm
    at the nominal distance, less the box the area-sampled texture already has.
    """
    spec = variant.board
    shape = (int(round((spec.height_mm + 2 * margin_mm) * px_per_mm)),
             int(round((spec.width_mm + 2 * margin_mm) * px_per_mm)))  # fmt: skip
    texture = sample_pattern(board_pattern(spec).reflectance, (-margin_mm, -margin_mm), shape,
                             px_per_mm, supersample=4, edge_supersample=16)  # fmt: skip
    scale = px_per_mm / _image_px_per_mm(variant)
    sigma = np.sqrt(max((image_blur_px**2 + 1.0 / 12.0) * scale**2 - 1.0 / 12.0, 1e-6))
    grey = cv2.GaussianBlur((255.0 * texture).astype(np.float64), (0, 0), sigma)
    step = 1.0 / px_per_mm
    gy, gx = np.gradient(grey, step)
    gxy, gxx = np.gradient(gx, step)
    gyy = np.gradient(gy, step, axis=0)
    return np.stack([grey, gx, gy, gxx, gxy, gyy], axis=2)


def _image_px_per_mm(variant: Variant) -> float:
    spec = variant.board
    ends = project(
        variant.camera, variant.camera_T_tag_rest, np.array([[0, 0, 0], [spec.width_mm, 0, 0]])
    )
    return float(np.linalg.norm(ends[1] - ends[0]) / spec.width_mm)


def _normalised_pixel_grid(camera) -> np.ndarray:
    """(height, width, 2) undistorted normalised image coordinates of every pixel centre."""
    cols, rows = np.meshgrid(np.arange(camera.width, dtype=float), np.arange(camera.height))
    pixels = np.stack([cols.ravel(), rows.ravel()], axis=1)
    if camera.has_distortion:
        normalised = cv2.undistortPoints(
            pixels.reshape(-1, 1, 2), camera.camera_matrix, camera.dist_coeffs, None, None, None,
            (cv2.TERM_CRITERIA_COUNT | cv2.TERM_CRITERIA_EPS, 50, 1e-12),
        ).reshape(-1, 2)  # fmt: skip
    else:
        k = camera.camera_matrix
        normalised = (pixels - [k[0, 2], k[1, 2]]) / [k[0, 0], k[1, 1]]
    return normalised.reshape(camera.height, camera.width, 2)


def _plane_points(camera_T_tag: np.ndarray, rays: np.ndarray) -> np.ndarray:
    """Where the rays (normalised image points, N x 2) meet the tag plane: (N, 2) mm."""
    plane_to_ray = camera_T_tag[:3][:, [0, 1, 3]]
    mapped = np.linalg.solve(plane_to_ray, np.c_[rays, np.ones(len(rays))].T)
    return (mapped[:2] / mapped[2]).T


def _edge_pixels(samples: np.ndarray) -> np.ndarray:
    """Pixels where the print has a gradient: flat print says nothing about the pose."""
    slope = np.hypot(samples[1], samples[2])  # grey levels per mm
    return slope > 0.02 * slope.max()


def _linearise(
    camera_T_tag: np.ndarray,
    plane: np.ndarray,
    samples: np.ndarray,
    values: np.ndarray,
    photometric: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """Jacobian (N, 11) of the predicted grey levels and the residuals (N,).

    Unknowns: offset, gain, blur dC (xx, xy, yy), then the pose step (v mm, w rad) on the
    right, camera_T_tag @ exp(step). A pixel's ray is fixed, so a pose step moves the
    point it sees on the plane by dx = -(dm/dx)^-1 (dm/dstep).
    """
    offset, gain, cxx, cxy, cyy = photometric
    s, sx, sy, sxx, sxy, syy = samples
    blur = 0.5 * (cxx * sxx + cyy * syy) + cxy * sxy
    residual = values - (offset + gain * (s + blur))

    rotation, translation = camera_T_tag[:3, :3], camera_T_tag[:3, 3]
    local = np.c_[plane, np.zeros(len(plane))]
    point = local @ rotation.T + translation
    inv_z = 1.0 / point[:, 2]
    # d(normalised image point) / d(camera point): (N, 2, 3)
    d_project = np.zeros((len(point), 2, 3))
    d_project[:, 0, 0] = d_project[:, 1, 1] = inv_z
    d_project[:, 0, 2] = -point[:, 0] * inv_z**2
    d_project[:, 1, 2] = -point[:, 1] * inv_z**2
    d_image_d_camera = d_project @ rotation  # (N, 2, 3), in the tag's axes
    d_image_d_plane = d_image_d_camera[:, :, :2]
    # d(tag point)/d(step) for exp(step) applied to a point p: [I | -[p]x]
    d_point = np.zeros((len(point), 3, 6))
    d_point[:, [0, 1, 2], [0, 1, 2]] = 1.0
    d_point[:, :, 3:] = -_skew(local)
    d_image_d_step = d_image_d_camera @ d_point  # (N, 2, 6)
    d_plane_d_step = -np.linalg.solve(d_image_d_plane, d_image_d_step)  # (N, 2, 6)
    d_grey_d_step = gain * (sx[:, None] * d_plane_d_step[:, 0] + sy[:, None] * d_plane_d_step[:, 1])

    jacobian = np.column_stack([
        np.ones_like(s), s + blur, 0.5 * gain * sxx, gain * sxy, 0.5 * gain * syy, d_grey_d_step,
    ])  # fmt: skip
    return jacobian, residual


def _robust_step(jacobian: np.ndarray, residual: np.ndarray) -> np.ndarray | None:
    """Gauss-Newton step with Huber weights; None if the system is singular."""
    scale = max(1.4826 * np.median(np.abs(residual - np.median(residual))), MIN_NOISE)
    ratio = np.abs(residual) / (HUBER_K * scale)
    weights = np.where(ratio <= 1.0, 1.0, 1.0 / np.maximum(ratio, 1e-12))
    weighted = jacobian * weights[:, None]
    normal = weighted.T @ jacobian
    try:
        step = np.linalg.solve(normal, weighted.T @ residual)
    except np.linalg.LinAlgError:
        return None
    return step if np.all(np.isfinite(step)) else None


def _exp(step: np.ndarray) -> np.ndarray:
    rotation, _ = cv2.Rodrigues(step[3:].reshape(3, 1))
    return make_transform(rotation, step[:3])


def _skew(points: np.ndarray) -> np.ndarray:
    skew = np.zeros((len(points), 3, 3))
    skew[:, 0, 1], skew[:, 0, 2] = -points[:, 2], points[:, 1]
    skew[:, 1, 0], skew[:, 1, 2] = points[:, 2], -points[:, 0]
    skew[:, 2, 0], skew[:, 2, 1] = -points[:, 1], points[:, 0]
    return skew


def _rectangle(x0: float, x1: float, y0: float, y1: float) -> np.ndarray:
    return np.array([[x0, y0], [x1, y0], [x1, y1], [x0, y1]], dtype=float)


def _flat_bordered_cells(spec: BoardSpec) -> np.ndarray:
    """(n, 4, 2) cells tiling the board whose borders all run through flat print.

    Borders sit at k * square +- inset, with the inset reaching the middle of a marker's
    black border ring; inside a black square every line is flat.
    """
    border_cell = spec.marker_mm / (make_board(spec).getDictionary().markerSize + 2)
    inset = (spec.square_mm - spec.marker_mm) / 2.0 + border_cell / 2.0

    def cuts(squares: int) -> np.ndarray:
        grid = np.arange(squares + 1) * spec.square_mm
        return np.sort(np.concatenate([grid - inset, grid + inset]))

    xs, ys = cuts(spec.squares_x), cuts(spec.squares_y)
    return np.array([
        _rectangle(x0, x1, y0, y1)
        for y0, y1 in zip(ys[:-1], ys[1:], strict=True)
        for x0, x1 in zip(xs[:-1], xs[1:], strict=True)
    ])  # fmt: skip


def _inside_convex(polygon: np.ndarray, points: np.ndarray) -> np.ndarray:
    """True for points inside or on a convex polygon (vertices in either winding order)."""
    edges = np.roll(polygon, -1, axis=0) - polygon
    offsets = points[:, None, :] - polygon[None, :, :]
    cross = edges[None, :, 0] * offsets[:, :, 1] - edges[None, :, 1] * offsets[:, :, 0]
    tolerance = 1e-9
    return np.all(cross >= -tolerance, axis=1) | np.all(cross <= tolerance, axis=1)
