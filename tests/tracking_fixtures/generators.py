"""Images of the tag made without the tracker's template model, and the real photographs.

`warp_frame` draws the board with OpenCV's own `generateImage`, maps it into a camera
`FINE` times finer than the real one through the lens model (undistort + homography, so
radial distortion is exact), blurs there and area-averages down: the plain supersampled
homography warp of a board picture. Image conditions (contrast, light gradient, gamma,
noise, JPEG, motion blur, occlusion) are applied as a camera would, in `Condition`.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, replace
from pathlib import Path

import cv2
import numpy as np

from tracking.board import BoardSpec, make_board
from tracking.camera import CameraModel
from tracking.geometry import make_transform
from tracking.variant import Variant

FINE = 8  # fine pixels per camera pixel, each way
# Gaussian sigma (fine px) the board picture is smoothed by before the fine camera samples
# it at pixel centres; the optics' blur is lessened to match. Point samples of the sharp
# picture alias: edges near a pixel row or column snap to the fine grid, which put the pose
# of some frames 0.03 mm off (0.004 mm at 16x; smoothed at 8x, the same).
ANTI_ALIAS_FINE_PX = 0.5
MIN_SOURCE_PX_PER_MM = 100.0  # the board picture: finer than the fine camera at 90 mm
PLATE_GREY = 110.0  # the tag plate around the printed margin
_REPO = Path(__file__).resolve().parents[2]
# `<repo>/../shared/photos`; a worktree one level further down (`wt/<name>`) looks one up.
PHOTOS = next(
    (d / "shared" / "photos" / "opencv_tutorial" for d in (_REPO.parent, _REPO.parent.parent)
     if (d / "shared" / "photos" / "opencv_tutorial").is_dir()),
    _REPO.parent / "shared" / "photos" / "opencv_tutorial",
)  # fmt: skip


@dataclass(frozen=True)
class Condition:
    """One row of the condition matrix. Grey levels, image px, fractions."""

    name: str = "nominal"
    noise: float = 1.5
    blur_px: float = 0.8
    black: float = 30.0
    white: float = 230.0
    gradient: float = 0.0  # relative fall-off of the light from left to right
    gamma: float = 1.0
    jpeg: int = 0  # quality, 0: none
    k1: float = 0.0  # radial distortion of the camera (also given to the tracker)
    motion_px: float = 0.0
    occlusion: float = 0.0  # share of the tag covered by a straight-edged grey occluder
    occluded_side: str = "right"  # where it comes from: right, left, top (y = 0) or bottom


def condition_camera(camera: CameraModel, condition: Condition) -> CameraModel:
    dist = np.zeros(5)
    dist[0] = condition.k1
    return CameraModel(camera.name, camera.width, camera.height, camera.camera_matrix, dist)


def source_px_per_mm(
    spec: BoardSpec, margin_mm: float, minimum: float = MIN_SOURCE_PX_PER_MM
) -> float:
    """A resolution, at least `minimum`, at which every square, bit cell and margin is a
    whole number of pixels: OpenCV rounds them otherwise, shifting edges by up to half a
    picture pixel (a false tilt of 0.01-0.02 deg on a 3 x 3 board)."""
    lengths = [spec.square_mm, spec.bit_cell_mm, (spec.square_mm - spec.marker_mm) / 2, margin_mm]
    for k in range(int(minimum), 2000):
        if all(abs(v * k - round(v * k)) < 1e-6 for v in lengths):
            return float(k)
    return 4 * minimum


def _board_picture(
    spec: BoardSpec, margin_mm: float, minimum_px_per_mm: float
) -> tuple[np.ndarray, float]:
    px_per_mm = source_px_per_mm(spec, margin_mm, minimum_px_per_mm)
    size = (
        int(round((spec.width_mm + 2 * margin_mm) * px_per_mm)),
        int(round((spec.height_mm + 2 * margin_mm) * px_per_mm)),
    )
    margin_px = int(round(margin_mm * px_per_mm))
    board = make_board(spec).generateImage(size, marginSize=margin_px)
    return board.astype(np.float32) / 255.0, px_per_mm


_PICTURES: dict = {}


def warp_frame(
    variant: Variant, camera_T_tag: np.ndarray, condition: Condition, rng: np.random.Generator
) -> np.ndarray:
    """8-bit grey frame of the variant's board at `camera_T_tag` under `condition`."""
    spec = variant.board
    margin = 0.5 * spec.square_mm
    camera = condition_camera(variant.camera, condition)
    fine_px_per_mm = FINE * camera.camera_matrix[0, 0] / camera_T_tag[2, 3]
    picture, px_per_mm = _smoothed_picture(spec, margin, fine_px_per_mm, MIN_SOURCE_PX_PER_MM)
    scene = np.full((camera.height * FINE, camera.width * FINE), PLATE_GREY, np.float32)
    box = _fine_box(camera, camera_T_tag, spec, margin, condition)
    if box is not None:
        c0, c1, r0, r1 = box
        k = camera.camera_matrix.copy()
        k[:2] *= FINE
        k[:2, 2] += (FINE - 1) / 2.0
        cols, rows = np.meshgrid(np.arange(c0, c1, dtype=np.float32),
                                 np.arange(r0, r1, dtype=np.float32))  # fmt: skip
        points = np.stack([cols.ravel(), rows.ravel()], axis=1).reshape(-1, 1, 2)
        normalised = cv2.undistortPoints(points, k, camera.dist_coeffs).reshape(-1, 2)
        image_to_plane = np.linalg.inv(camera_T_tag[:3][:, [0, 1, 3]])
        h = image_to_plane @ np.c_[normalised, np.ones(len(normalised))].T
        shape = (r1 - r0, c1 - c0)
        x_mm, y_mm = (h[0] / h[2]).reshape(shape), (h[1] / h[2]).reshape(shape)
        # picture pixel c covers [c, c + 1] / px_per_mm - margin: its centre is at c + 0.5
        map_x = ((x_mm + margin) * px_per_mm - 0.5).astype(np.float32)
        map_y = ((y_mm + margin) * px_per_mm - 0.5).astype(np.float32)
        reflectance = cv2.remap(picture, map_x, map_y, cv2.INTER_LINEAR,
                                borderMode=cv2.BORDER_CONSTANT, borderValue=-1.0)  # fmt: skip
        if condition.occlusion > 0:
            # a straight-edged occluder from one side, covering that share of the board
            share, side = condition.occlusion, condition.occluded_side
            covered = {
                "right": x_mm > spec.width_mm * (1.0 - share),
                "left": x_mm < spec.width_mm * share,
                "bottom": y_mm > spec.height_mm * (1.0 - share),
                "top": y_mm < spec.height_mm * share,
            }[side]
            reflectance[covered & (reflectance >= 0)] = 0.6
        contrast = condition.white - condition.black
        scene[r0:r1, c0:c1] = np.where(
            reflectance < 0, PLATE_GREY, condition.black + contrast * reflectance
        )
    scene *= 1.0 - condition.gradient * np.linspace(0.0, 1.0, scene.shape[1])[None, :]
    return finish(scene, _less_blur(condition, FINE), rng, FINE)


def _smoothed_picture(
    spec: BoardSpec, margin_mm: float, fine_px_per_mm: float, minimum_px_per_mm: float
) -> tuple[np.ndarray, float]:
    """The board picture (reflectance 0..1, at least `minimum_px_per_mm`) smoothed by
    ANTI_ALIAS_FINE_PX at the fine camera's scale (fine px per mm at the tag), and its px
    per mm."""
    key = (spec, margin_mm, minimum_px_per_mm)
    if key not in _PICTURES:
        _PICTURES[key] = _board_picture(spec, margin_mm, minimum_px_per_mm)
    picture, px_per_mm = _PICTURES[key]
    sigma = round(ANTI_ALIAS_FINE_PX * px_per_mm / fine_px_per_mm, 2)
    smoothed = (*key, sigma)
    if smoothed not in _PICTURES:
        _PICTURES[smoothed] = cv2.GaussianBlur(picture, (0, 0), sigma)
    return _PICTURES[smoothed], px_per_mm


def _less_blur(condition: Condition, fine: int) -> Condition:
    """The condition with its optics' blur lessened by the picture's smoothing."""
    optics = np.sqrt(max(condition.blur_px**2 - (ANTI_ALIAS_FINE_PX / fine) ** 2, 0.0))
    return replace(condition, blur_px=optics)


def _fine_box(camera, camera_T_tag, spec, margin, condition):
    """Fine-pixel box [c0, c1) x [r0, r1) round the tag, with room for the blur."""
    outline = np.array([[-margin, -margin, 0], [spec.width_mm + margin, -margin, 0],
                        [spec.width_mm + margin, spec.height_mm + margin, 0],
                        [-margin, spec.height_mm + margin, 0]])  # fmt: skip
    rvec, _ = cv2.Rodrigues(camera_T_tag[:3, :3])
    pixels, _ = cv2.projectPoints(outline, rvec, camera_T_tag[:3, 3], camera.camera_matrix,
                                  camera.dist_coeffs)  # fmt: skip
    pixels = pixels.reshape(-1, 2)
    pad = 4 + 4 * condition.blur_px + condition.motion_px
    c0, r0 = np.floor((pixels.min(axis=0) - pad) * FINE).astype(int)
    c1, r1 = np.ceil((pixels.max(axis=0) + pad) * FINE).astype(int)
    c0, r0 = max(c0, 0), max(r0, 0)
    c1, r1 = min(c1, camera.width * FINE), min(r1, camera.height * FINE)
    return (c0, c1, r0, r1) if c1 > c0 and r1 > r0 else None


def finish(
    grey: np.ndarray, condition: Condition, rng: np.random.Generator, fine: int
) -> np.ndarray:
    """Optics, pixels and sensor on a scene `fine` times finer than the camera's."""
    if condition.blur_px > 0:
        grey = cv2.GaussianBlur(grey, (0, 0), condition.blur_px * fine)
    if condition.motion_px > 0:
        # odd, so the smear is centred on the frame's pose (mid-exposure): an even kernel
        # shifts the image by half a fine pixel (0.01 mm at the tag)
        length = int(round(condition.motion_px * fine)) | 1
        kernel = np.full((1, length), 1.0 / length, np.float32)
        grey = cv2.filter2D(grey, -1, kernel)
    height, width = grey.shape
    grey = cv2.resize(grey, (width // fine, height // fine), interpolation=cv2.INTER_AREA)
    if condition.gamma != 1.0:
        grey = 255.0 * (np.clip(grey, 0, 255) / 255.0) ** condition.gamma
    grey = grey + rng.normal(0.0, condition.noise, grey.shape)
    image = np.clip(np.rint(grey), 0, 255).astype(np.uint8)
    if condition.jpeg:
        _, encoded = cv2.imencode(".jpg", image, [cv2.IMWRITE_JPEG_QUALITY, condition.jpeg])
        image = cv2.imdecode(encoded, cv2.IMREAD_GRAYSCALE)
    return image


# --- VTK ---------------------------------------------------------------------------------

# The window is this many times the camera's size, area-averaged down. VTK samples the
# decal's texture at window pixel centres, without mipmaps: at 3x the default tag's pose came
# out 0.02-0.09 mm / 0.02-0.04 deg off on noise-free frames, changing with the texture's
# resolution (aliasing). At 6x, with the texture smoothed as the warp generator's picture,
# 0.002-0.006 mm.
VTK_FINE = 6
VTK_MIN_PX_PER_MM = 60.0  # the decal's texture: above the window's ~48 px/mm at 90 mm


def vtk_frame(
    variant: Variant, camera_T_tag: np.ndarray, condition: Condition, rng: np.random.Generator
) -> np.ndarray:
    """The tag as a textured decal on a lit plate, rendered by VTK through the camera's K
    (the path of `shapeforce_cad.export.previews`, which renders exports' camera_view.png)."""
    import tempfile

    import cadquery  # noqa: F401 - OCP's VTK bindings must load before previews' vtk modules
    import trimesh

    from shapeforce_cad.export.previews import Decal, Scene, View, render_pngs

    spec = variant.board
    margin = 0.5 * spec.square_mm
    window_px_per_mm = VTK_FINE * variant.camera.camera_matrix[0, 0] / camera_T_tag[2, 3]
    picture, _ = _smoothed_picture(spec, margin, window_px_per_mm, VTK_MIN_PX_PER_MM)
    picture = np.rint(255.0 * picture).astype(np.uint8)
    flange_T_tag = variant.flange_T_camera @ camera_T_tag
    rotation, origin = flange_T_tag[:3, :3], flange_T_tag[:3, 3]
    top_left = origin + rotation @ [-margin, -margin, 0.0]  # the decal is the tag's plane
    width, height = spec.width_mm + 2 * margin, spec.height_mm + 2 * margin
    plate = trimesh.creation.box((width + 12.0, height + 12.0, 2.0))
    plate.apply_transform(
        # its face behind the decal: a decal 0.01 mm in front read as 0.01 mm of dz, and at
        # 0.01 mm behind the depth buffer let the plate through in places
        flange_T_tag @ _translation([width / 2 - margin, height / 2 - margin, 1.1])
    )
    k = variant.camera.camera_matrix.copy()
    k[:2] *= VTK_FINE
    k[:2, 2] += (VTK_FINE - 1) / 2.0
    size = (variant.camera.width * VTK_FINE, variant.camera.height * VTK_FINE)
    view = View(size_px=size, camera_pose=tuple(map(tuple, variant.flange_T_camera)),
                camera_matrix=tuple(map(tuple, k)))  # fmt: skip
    decal = Decal(picture, tuple(top_left), tuple(rotation[:, 0] * width),
                  tuple(rotation[:, 1] * height))  # fmt: skip
    meshes = [(plate, (0.55, 0.55, 0.6))]
    if condition.occlusion > 0:
        meshes.append((_occluder(spec, margin, condition, flange_T_tag), (0.6, 0.6, 0.6)))
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "frame.png"
        render_pngs([Scene(meshes, path, view, decals=[decal])])
        rendered = cv2.imread(str(path), cv2.IMREAD_GRAYSCALE).astype(np.float32)
    if np.any(variant.camera.dist_coeffs):
        map_x, map_y = _pinhole_maps(k, variant.camera.dist_coeffs, size)
        rendered = cv2.remap(rendered, map_x, map_y, cv2.INTER_LINEAR,
                             borderMode=cv2.BORDER_REPLICATE)  # fmt: skip
    grey = condition.black + (condition.white - condition.black) * rendered / 255.0
    grey *= 1.0 - condition.gradient * np.linspace(0.0, 1.0, grey.shape[1])[None, :]
    return finish(grey, _less_blur(condition, VTK_FINE), rng, VTK_FINE)


def _pinhole_maps(
    k: np.ndarray, dist_coeffs: np.ndarray, size: tuple[int, int]
) -> tuple[np.ndarray, np.ndarray]:
    """Where each pixel of the distorted fine camera sits in VTK's pinhole render: VTK has
    no lens distortion, so the distorted view is the pinhole one resampled along each
    pixel's undistorted ray (exact for any depth, like the warp generator's lens)."""
    key = ("pinhole", k.tobytes(), np.asarray(dist_coeffs, float).tobytes(), size)
    if key not in _PICTURES:
        cols, rows = np.meshgrid(np.arange(size[0], dtype=np.float32),
                                 np.arange(size[1], dtype=np.float32))  # fmt: skip
        points = np.stack([cols.ravel(), rows.ravel()], axis=1).reshape(-1, 1, 2)
        ideal = cv2.undistortPoints(points, k, dist_coeffs, P=k).reshape(size[1], size[0], 2)
        _PICTURES[key] = (ideal[..., 0].copy(), ideal[..., 1].copy())
    return _PICTURES[key]


def _occluder(spec: BoardSpec, margin: float, condition: Condition, flange_T_tag: np.ndarray):
    """A 0.2 mm grey sheet lying on the tag (0.05 mm in front of the decal, so the share it
    hides does not change with the view), over `condition.occlusion` of the board's width
    (or height) from `condition.occluded_side`, reaching 6 mm past the printed margin."""
    import trimesh

    share, reach = condition.occlusion, margin + 6.0
    x0, x1, y0, y1 = -reach, spec.width_mm + reach, -reach, spec.height_mm + reach
    if condition.occluded_side == "right":
        x0 = spec.width_mm * (1.0 - share)
    elif condition.occluded_side == "left":
        x1 = spec.width_mm * share
    elif condition.occluded_side == "bottom":
        y0 = spec.height_mm * (1.0 - share)
    else:
        y1 = spec.height_mm * share
    sheet = trimesh.creation.box((x1 - x0, y1 - y0, 0.2))
    sheet.apply_transform(flange_T_tag @ _translation([(x0 + x1) / 2, (y0 + y1) / 2, -0.15]))
    return sheet


def _translation(offset) -> np.ndarray:
    return make_transform(np.eye(3), np.asarray(offset, dtype=float))


# --- real photographs ----------------------------------------------------------------------

PHOTO_BOARD = BoardSpec("DICT_6X6_250", 5, 7, 40.0, 20.0)  # the tutorial's 0.04 / 0.02


def photo_camera() -> CameraModel:
    """The tutorial's intrinsics, without its over-fitted distortion (see the README)."""
    k = np.array([[452.51072219637672, 0.0, 317.70297317353277],
                  [0.0, 456.76707935146891, 277.75155919135995], [0.0, 0.0, 1.0]])  # fmt: skip
    return CameraModel("opencv-tutorial", 640, 480, k, np.zeros(5))


def photo_paths() -> list[Path]:
    return sorted(PHOTOS.glob("*.jpg")) if PHOTOS.is_dir() else []


@functools.cache
def _charuco(spec: BoardSpec) -> tuple[cv2.aruco.CharucoBoard, cv2.aruco.CharucoDetector]:
    board = make_board(spec)
    return board, cv2.aruco.CharucoDetector(board)


def opencv_pose(spec: BoardSpec, camera: CameraModel, gray: np.ndarray) -> np.ndarray | None:
    """Plain OpenCV: detectBoard + IPPE + LM, the baseline (board and detector made once)."""
    board, detector = _charuco(spec)
    corners, ids, _, _ = detector.detectBoard(gray)
    if ids is None or len(ids) < 4:
        return None
    objects, pixels = board.matchImagePoints(corners, ids)
    ok, rvec, tvec = cv2.solvePnP(
        objects, pixels, camera.camera_matrix, camera.dist_coeffs, flags=cv2.SOLVEPNP_IPPE
    )
    if not ok:
        return None
    rvec, tvec = cv2.solvePnPRefineLM(
        objects, pixels, camera.camera_matrix, camera.dist_coeffs, rvec, tvec
    )
    return make_transform(cv2.Rodrigues(rvec)[0], tvec.ravel())


def photo_variant(camera_T_tag: np.ndarray) -> Variant:
    """A variant whose rest is the photo's own tag pose (camera = flange = connector frame)."""
    return Variant("photo", PHOTO_BOARD, np.eye(4), camera_T_tag, np.eye(4), photo_camera())


def rotate_photo(gray: np.ndarray, camera: CameraModel, rotation: np.ndarray) -> np.ndarray:
    """The photo as the same camera turned by `rotation` sees it: K R K^-1, exact at any depth.

    Warped at 4x and area-averaged down: a plain interpolating warp blurs by an amount
    that depends on each pixel's sub-pixel phase, which no single blur explains.
    """
    up = 4
    k = camera.camera_matrix
    scale = np.diag([up, up, 1.0])
    scale[:2, 2] = (up - 1) / 2.0  # fine pixel c' is coarse (c' + 0.5) / up - 0.5
    fine_k = scale @ k
    size = (camera.width * up, camera.height * up)
    fine = cv2.resize(gray, size, interpolation=cv2.INTER_CUBIC)
    turned = cv2.warpPerspective(fine, fine_k @ rotation @ np.linalg.inv(fine_k), size,
                                 flags=cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT)  # fmt: skip
    return cv2.resize(turned, (camera.width, camera.height), interpolation=cv2.INTER_AREA)
