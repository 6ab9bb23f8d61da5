"""Obscura: 3D scenes rendered on the CPU, with screen-space ambient occlusion.

    import obscura
    scene = obscura.load("model.glb")            # or a built-in scene: "default"
    cam = obscura.Camera.look_at((4, 2, 6), (0, 0.5, 0), fov=45)
    frame = obscura.Renderer(width=640, height=480).render(scene, cam)
    frame.color, frame.depth, frame.normal, frame.ao   # numpy arrays
"""
import math

import numpy as np

from ._obscura import (AoBlurMode, AoMethod, AoNoise, AoResolution, AoSettings, AoUpsample, Camera,
                       CompositeSettings, Frame, FrameSettings, Renderer, Scene, SimdTarget, _fov_from_focal, builtin_scenes,
                       load)

__all__ = ["AoBlurMode", "AoMethod", "AoNoise", "AoResolution", "AoSettings", "AoUpsample", "Camera",
           "CompositeSettings", "Frame", "FrameSettings", "Renderer", "Scene", "SimdTarget", "builtin_scenes", "load", "save"]


def save(path, array):
    """Writes an array to an image file (to a temporary name, then renamed: never half a file):
    uint8 HxWx4 or HxWx3 colour (.png, .jpg, .tif, .exr; alpha kept unless every pixel is opaque),
    float32 HxW or HxWxC (.exr, .tif; a depth map), uint32 or int32 HxW ids (.exr, .tif)."""
    from ._obscura_io import save as _save  # OpenImageIO, loaded on first use
    _save(str(path), array)


def _look_at(eye, target, up=(0.0, 1.0, 0.0), fov=50.0, near=0.1, far=100.0, ortho_half_height=None):
    """A camera at `eye` looking at `target`; `fov` is the vertical field of view in degrees. With
    `ortho_half_height`, an orthographic camera instead: parallel rays, the image spanning that many
    world units above and below the view axis (the width follows the image's aspect ratio)."""
    cam = Camera(tuple(map(float, eye)), tuple(map(float, target)), tuple(map(float, up)), float(fov), float(near), float(far))
    if ortho_half_height is not None:
        h = float(ortho_half_height)
        if not (h > 0 and math.isfinite(h)):
            raise ValueError("ortho_half_height: expected a positive number, got %r" % (ortho_half_height,))
        cam.orthographic = True
        cam.ortho_half_height = h
    return cam


def _from_pose(pose, fov=50.0, near=0.1, far=100.0, convention="opengl", ortho_half_height=None):
    """A camera from a 4x4 camera-to-world pose. convention "opengl": the camera looks down its -Z axis
    with +Y up; "opencv": down +Z with -Y up. ortho_half_height: as for look_at."""
    m = np.asarray(pose, dtype=np.float64)
    if m.shape != (4, 4) or not np.all(np.isfinite(m)):
        raise ValueError("pose: expected a finite 4x4 camera-to-world matrix")
    if convention not in ("opengl", "opencv"):
        raise ValueError("convention: expected 'opengl' or 'opencv', got %r" % (convention,))
    eye = m[:3, 3]
    forward = -m[:3, 2] if convention == "opengl" else m[:3, 2]
    up = m[:3, 1] if convention == "opengl" else -m[:3, 1]
    return _look_at(eye, eye + forward, up, fov, near, far, ortho_half_height)


def _from_intrinsics(fx, fy, cx, cy, width, height, pose=None, near=0.1, far=100.0, convention="opencv"):
    """A camera from pinhole intrinsics (pixels, origin at the image's top-left corner, so the centre
    is (width / 2, height / 2)) and a camera-to-world pose (identity when None). Pixels are square:
    fx must equal fy, else ValueError. The principal point (cx, cy) is honoured (a lens shift)."""
    if not (fx > 0 and fy > 0 and width > 0 and height > 0):
        raise ValueError("intrinsics: fx, fy, width and height must be positive")
    if abs(fx - fy) > 1e-3 * max(fx, fy):
        raise ValueError("intrinsics: fx %g != fy %g (non-square pixels are not supported)" % (fx, fy))
    if not (math.isfinite(cx) and math.isfinite(cy)):
        raise ValueError("intrinsics: cx and cy must be finite")
    fov = _fov_from_focal(height, fy)  # the engine's atan, not libm's: the same bits as a batch manifest's intrinsics
    cam = _from_pose(np.eye(4) if pose is None else pose, fov, near, far, convention)
    cam.principal_shift = (2.0 * cx / width - 1.0, 1.0 - 2.0 * cy / height)
    return cam


def _camera_info(frame):
    """The frame's camera as plain data (JSON-ready): image size, intrinsics K (pixels, OpenCV
    convention, y down, origin at the top-left corner), world-to-camera in the OpenGL
    convention (camera looks down -Z) and the OpenCV one (+Z forward, +Y down), near and far."""
    h, w = frame.depth.shape
    P = np.asarray(frame.projection_matrix, dtype=np.float64)
    V = np.asarray(frame.view_matrix, dtype=np.float64)
    fx, fy = P[0, 0] * w / 2.0, P[1, 1] * h / 2.0
    info = {
        "width": int(w), "height": int(h),
        "world_to_camera_opengl": V.tolist(),
        "world_to_camera_opencv": (np.diag([1.0, -1.0, -1.0, 1.0]) @ V).tolist(),
        "depth": "view-space z, world units; 0 = background",
    }
    if P[3, 3] == 1.0:
        # Orthographic: pixel (u, v) = (cx + sx x, cy - sy y) for camera-space (x, y) (OpenGL axes).
        info.update({"projection": "orthographic", "ortho_half_height": 1.0 / P[1, 1],
                     "pixels_per_unit": [fx, fy], "principal_point": [(1.0 + P[0, 3]) * w / 2.0, (1.0 - P[1, 3]) * h / 2.0],
                     "near": float((P[2, 3] + 1.0) / P[2, 2]), "far": float((P[2, 3] - 1.0) / P[2, 2])})
    else:
        cx, cy = (1.0 - P[0, 2]) * w / 2.0, (1.0 + P[1, 2]) * h / 2.0
        info.update({"projection": "perspective", "K": [[fx, 0.0, cx], [0.0, fy, cy], [0.0, 0.0, 1.0]],
                     "near": float(P[2, 3] / (P[2, 2] - 1.0)), "far": float(P[2, 3] / (P[2, 2] + 1.0))})
    return info


def _world_normal(frame):
    """HxWx3 float32, the unit normal in world space (frame.normal is in camera space); 0 = background."""
    rotation = np.asarray(frame.view_matrix, dtype=np.float32)[:3, :3]  # world -> camera
    return frame.normal @ rotation  # n_world = R^T n_camera, per pixel as a row vector


Frame.camera_info = _camera_info
Frame.world_normal = property(_world_normal)
Camera.look_at = staticmethod(_look_at)
Camera.from_pose = staticmethod(_from_pose)
Camera.from_intrinsics = staticmethod(_from_intrinsics)
