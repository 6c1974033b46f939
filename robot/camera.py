"""The fixed overhead camera: TinyRenderer images (headless) and the board calibration.

The calibration is computed from the same camera model that renders, exactly as one would
calibrate a real camera once against the board's known pose; perception then works on pixels
only, so a real camera frame could replace the render.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pybullet as p
from numpy.typing import NDArray

from cognition.perception.board import BoardCalibration
from robot.scene import SceneLayout

Vec3 = tuple[float, float, float]
ROI_MARGIN_PX = 6
ERR_OUT_OF_VIEW = "the camera does not see the board: check the camera pose against the table layout"


@dataclass(frozen=True)
class OverheadCamera:
    """Pinhole camera above the board; image up = the robot side (row 0 of the board)."""

    eye: Vec3 = (0.0, -0.42, 0.95)
    target: Vec3 = (0.0, -0.42, 0.0)
    up: Vec3 = (0.0, 1.0, 0.0)
    fov_deg: float = 30.0
    width: int = 320
    height: int = 240
    near: float = 0.05
    far: float = 2.0
    #: region of interest (u0, v0, w, h) of the full frame that is rendered, as a real camera's ROI
    #: readout: the same pinhole and pixels, fewer of them (None: the whole frame)
    roi: tuple[int, int, int, int] | None = None

    @property
    def image_size(self) -> tuple[int, int]:
        """(width, height) of the rendered image: the ROI's, else the full frame's."""
        return (self.roi[2], self.roi[3]) if self.roi is not None else (self.width, self.height)

    def view(self) -> NDArray[np.float64]:
        """World→camera matrix (OpenGL convention, camera looks along −z)."""
        eye, target, up = (np.asarray(v, dtype=float) for v in (self.eye, self.target, self.up))
        f = target - eye
        f /= np.linalg.norm(f)
        s = np.cross(f, up)
        s /= np.linalg.norm(s)
        u = np.cross(s, f)
        m = np.eye(4)
        m[0, :3], m[1, :3], m[2, :3] = s, u, -f
        m[:3, 3] = -m[:3, :3] @ eye
        return m

    def projection(self) -> NDArray[np.float64]:
        """Perspective matrix with the vertical field of view `fov_deg` (OpenGL convention)."""
        t = 1.0 / math.tan(math.radians(self.fov_deg) / 2)
        aspect = self.width / self.height
        n, f = self.near, self.far
        m = np.array([
            [t / aspect, 0, 0, 0],
            [0, t, 0, 0],
            [0, 0, (f + n) / (n - f), 2 * f * n / (n - f)],
            [0, 0, -1, 0],
        ])
        if self.roi is not None:  # off-axis: the window's NDC is an affine map of the frame's
            u0, v0, w, h = self.roi
            sx, sy = self.width / w, self.height / h
            m[0, 0] *= sx
            m[1, 1] *= sy
            m[0, 2] = -((self.width - 2 * u0) / w - 1)
            m[1, 2] = -(1 - sy + 2 * v0 / h)
        return m

    def project(self, points: Sequence[Sequence[float]]) -> NDArray[np.float64]:
        """World points → pixel coordinates (x right, y down)."""
        pts = np.hstack([np.asarray(points, dtype=float), np.ones((len(points), 1))])
        clip = (self.projection() @ self.view() @ pts.T).T
        ndc = clip[:, :2] / clip[:, 3:4]
        width, height = self.image_size
        return np.column_stack([(ndc[:, 0] + 1) / 2 * width,
                                (1 - ndc[:, 1]) / 2 * height])

    def window(self, points: Sequence[Sequence[float]], margin_px: int) -> OverheadCamera:
        """This camera reading out only the pixels around where `points` appear (plus a margin)."""
        full = dataclasses.replace(self, roi=None).project(points)
        u0 = max(0, int(math.floor(full[:, 0].min())) - margin_px)
        v0 = max(0, int(math.floor(full[:, 1].min())) - margin_px)
        u1 = min(self.width, int(math.ceil(full[:, 0].max())) + margin_px)
        v1 = min(self.height, int(math.ceil(full[:, 1].max())) + margin_px)
        if u1 - u0 < 1 or v1 - v0 < 1:
            raise ValueError(ERR_OUT_OF_VIEW)
        return dataclasses.replace(self, roi=(u0, v0, u1 - u0, v1 - v0))


@dataclass(frozen=True)
class Lighting:
    """TinyRenderer light; randomised in tests to check perception is robust to it."""

    direction: Vec3 = (0.3, 0.4, 1.0)
    colour: Vec3 = (1.0, 1.0, 1.0)
    distance: float = 2.0
    ambient: float = 0.6
    diffuse: float = 0.4
    specular: float = 0.05
    shadow: bool = False


def render(client: int, camera: OverheadCamera, lighting: Lighting | None = None
           ) -> NDArray[np.uint8]:
    """RGB image (H×W×3 uint8) with the software TinyRenderer: works headless, no GPU."""
    light = lighting or Lighting()
    view = camera.view().T.flatten().tolist()  # column-major, as PyBullet expects
    proj = camera.projection().T.flatten().tolist()
    width, height = camera.image_size
    _, _, rgba, _, _ = p.getCameraImage(
        width, height, viewMatrix=view, projectionMatrix=proj,
        renderer=p.ER_TINY_RENDERER, lightDirection=list(light.direction),
        lightColor=list(light.colour), lightDistance=light.distance,
        lightAmbientCoeff=light.ambient, lightDiffuseCoeff=light.diffuse,
        lightSpecularCoeff=light.specular, shadow=int(light.shadow),
        flags=p.ER_NO_SEGMENTATION_MASK, physicsClientId=client,
    )
    image = np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)
    return np.ascontiguousarray(image[:, :, :3])


def calibrate(camera: OverheadCamera, layout: SceneLayout) -> BoardCalibration:
    """Where the board's outer corners appear, from the nominal board pose (a one-off calibration).

    Corners are ordered as the board's own frame: the row-0/col-0 corner first, then along row 0,
    so cell indices follow the contract whatever the camera's orientation.
    """
    half = layout.board_size / 2
    c, s = math.cos(layout.board_yaw), math.sin(layout.board_yaw)
    cx, cy = layout.board_centre
    local = [(-half, half), (half, half), (half, -half), (-half, -half)]  # row 0 is +y
    world = [(cx + c * x - s * y, cy + s * x + c * y, layout.board_top) for x, y in local]
    corners = camera.project(world)
    nadir_local = np.array([camera.eye[0] - cx, camera.eye[1] - cy])
    rot = np.array([[c, s], [-s, c]])
    nx, ny = rot @ nadir_local
    return BoardCalibration(
        corners_px=tuple((float(u), float(v)) for u, v in corners),
        board_size_m=layout.board_size,
        cell_size_m=layout.cell_size,
        block_size_m=layout.block_size,
        block_height_m=layout.block_size,
        camera_height_m=camera.eye[2] - layout.board_top,
        nadir_m=(float(nx), float(-ny)),
    )


def board_camera(camera: OverheadCamera, layout: SceneLayout, search_margin: float) -> OverheadCamera:
    """The camera as board perception uses it: only the window perception searches the board in.

    The window is where the board may appear if it moved by `search_margin` of its size (the
    search window of `find_board`), with block tops included and a few pixels to spare; outside it
    perception looks at nothing, so rendering it would only cost time.
    """
    c, s = math.cos(layout.board_yaw), math.sin(layout.board_yaw)
    cx, cy = layout.board_centre

    def square(half: float, z: float) -> list[tuple[float, float, float]]:
        return [(cx + c * x - s * y, cy + s * x + c * y, z) for x in (-half, half) for y in (-half, half)]

    search = square(layout.board_size / 2 * (1.0 + 2 * search_margin), layout.board_top)
    tops = square(layout.board_size / 2 + layout.block_size, layout.board_top + layout.block_size)  # overhangs
    return camera.window(search + tops, margin_px=ROI_MARGIN_PX)
