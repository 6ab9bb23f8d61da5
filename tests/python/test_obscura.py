"""The Python package against independent computations: the CLI's pixel hashes, the
projection's geometry in numpy, camera round trips, and the errors a caller gets."""
import hashlib
import math
import os
import subprocess
import threading

import numpy as np
import pytest

import obscura

CLI = os.environ.get("OBSCURA_CLI", "obscura")
W, H = 160, 96


@pytest.fixture(scope="module")
def room():
    return obscura.load("default", detail=0.25)


def render(scene, camera, **kw):
    return obscura.Renderer(width=W, height=H, threads=2, **kw).render(scene, camera)


def cli_image_hash(*lens):
    """The CLI's hash of the room at W x H from (7.5, 2.6, 7.5) towards (-2, 1.6, -4), near 0.1, far 60."""
    out = subprocess.run([CLI, "render", "default", "--detail", "0.25", "--width", str(W), "--height", str(H),
                          "--eye", "7.5,2.6,7.5", "--target", "-2,1.6,-4", *lens, "--near", "0.1", "--far", "60",
                          "--hash-only"], capture_output=True, text=True, check=True).stdout
    return next(l for l in out.splitlines() if l.startswith("hash image ")).split()[-1]


def image_hash(frame):
    # The CLI hashes "WxH FORMAT\n" and then the pixels' bytes.
    return hashlib.sha256(f"{W}x{H} rgba8-srgb\n".encode() + frame.color.tobytes()).hexdigest()


def test_color_matches_the_cli_bit_for_bit(room):
    cam = obscura.Camera.look_at((7.5, 2.6, 7.5), (-2, 1.6, -4), fov=60, near=0.1, far=60)
    frame = render(room, cam)
    assert cli_image_hash("--fov", "60") == image_hash(frame)


def test_arrays_have_the_documented_shapes_and_types(room):
    f = render(room, room.default_camera)
    assert f.color.shape == (H, W, 4) and f.color.dtype == np.uint8
    assert f.depth.shape == (H, W) and f.depth.dtype == np.float32
    assert f.distance.shape == (H, W) and f.normal.shape == (H, W, 3) and f.ao.shape == (H, W)
    assert f.primitive_id.dtype == np.uint32


def test_depth_distance_and_normals_follow_the_projection(room):
    cam = room.default_camera
    f = render(room, cam)
    covered = f.primitive_id != 0xFFFFFFFF
    assert covered.any()
    assert np.all(f.depth[~covered] == 0) and np.all(f.depth[covered] > 0)
    # The ray of each pixel at unit depth, from the projection matrix (numpy, in double).
    P = np.asarray(cam.projection_matrix(W, H), dtype=np.float64)
    x = (2 * (np.arange(W) + 0.5) / W - 1) / P[0, 0]
    y = (1 - 2 * (np.arange(H) + 0.5) / H) / P[1, 1]
    ray = np.sqrt(x[None, :] ** 2 + y[:, None] ** 2 + 1)
    np.testing.assert_allclose(f.distance[covered], (f.depth * ray)[covered], rtol=1e-5)
    n = np.linalg.norm(f.normal[covered], axis=1)
    np.testing.assert_allclose(n, 1.0, atol=2e-3)
    # Visible surfaces face the camera: the normal points against the view ray.
    view_dir = np.stack([np.broadcast_to(x[None, :], (H, W)), np.broadcast_to(y[:, None], (H, W)), -np.ones((H, W))], -1)
    facing = np.einsum("hwc,hwc->hw", f.normal, view_dir)[covered]
    assert np.mean(facing < 0) > 0.99


def test_world_points_from_depth_agree_with_the_view_matrix(room):
    cam = obscura.Camera.look_at((3, 1.5, 4), (0, 0.5, 0), fov=55, near=0.1, far=60)
    f = render(room, cam)
    V = np.asarray(f.view_matrix, dtype=np.float64)
    np.testing.assert_allclose(V, np.asarray(cam.view_matrix()), atol=0)
    eye = np.linalg.inv(V)[:3, 3]
    np.testing.assert_allclose(eye, (3, 1.5, 4), atol=1e-5)


def test_from_pose_reproduces_look_at_in_both_conventions():
    cam = obscura.Camera.look_at((1, 2, 3), (0, 0.5, -1), fov=40)
    pose_gl = np.linalg.inv(np.asarray(cam.view_matrix(), dtype=np.float64))
    again = obscura.Camera.from_pose(pose_gl, fov=40)
    np.testing.assert_allclose(again.view_matrix(), cam.view_matrix(), atol=1e-5)
    pose_cv = pose_gl @ np.diag([1.0, -1.0, -1.0, 1.0])  # OpenCV: +Z forward, +Y down
    np.testing.assert_allclose(obscura.Camera.from_pose(pose_cv, fov=40, convention="opencv").view_matrix(),
                               cam.view_matrix(), atol=1e-5)
    with pytest.raises(ValueError):
        obscura.Camera.from_pose(np.eye(3))


def test_from_intrinsics_gives_the_field_of_view_of_fy():
    cam = obscura.Camera.from_intrinsics(fx=500, fy=500, cx=320, cy=240, width=640, height=480)
    assert cam.fov == pytest.approx(math.degrees(2 * math.atan(240 / 500)), rel=1e-6)
    P = np.asarray(cam.projection_matrix(640, 480))
    assert P[1, 1] == pytest.approx(500 / 240, rel=1e-5) and P[0, 0] == pytest.approx(500 / 320, rel=1e-5)
    with pytest.raises(ValueError, match="fx"):
        obscura.Camera.from_intrinsics(fx=500, fy=400, cx=320, cy=240, width=640, height=480)


def test_an_off_centre_principal_point_moves_the_image_by_its_offset(room):
    # With cx 12 px right of the centre and cy 8 px above it, the image moves 12 px right and
    # 8 px up: every pixel shows what the centred camera shows 12 px to its left and 8 px below.
    pose = np.linalg.inv(np.asarray(room.default_camera.view_matrix()))
    centred = obscura.Camera.from_intrinsics(fx=200, fy=200, cx=W / 2, cy=H / 2, width=W, height=H, pose=pose,
                                             convention="opengl")
    shifted = obscura.Camera.from_intrinsics(fx=200, fy=200, cx=W / 2 + 12, cy=H / 2 - 8, width=W, height=H, pose=pose,
                                             convention="opengl")
    s = obscura.FrameSettings()
    s.ao.enabled = False
    a = render(room, centred, settings=s).primitive_id
    b = render(room, shifted, settings=s).primitive_id
    same = np.mean(b[:-8, 12:] == a[8:, :-12])
    assert same > 0.995, same
    assert np.mean(b == a) < 0.9  # it did move
    info = render(room, shifted, settings=s).camera_info()
    assert info["K"][0][2] == pytest.approx(W / 2 + 12, abs=1e-3) and info["K"][1][2] == pytest.approx(H / 2 - 8, abs=1e-3)


def test_settings_use_the_cpp_names(room):
    s = obscura.FrameSettings()
    s.ao.enabled = False
    f = render(room, room.default_camera, settings=s)
    assert np.all(f.ao == 1.0)
    s.ao.enabled = True
    s.ao.method = obscura.AoMethod.kHemisphere
    s.ao.sampleCount = 16
    assert render(room, room.default_camera, settings=s).ao.min() < 1.0


def test_errors_raise_with_the_library_message(room, tmp_path):
    with pytest.raises(FileNotFoundError):
        obscura.load(str(tmp_path / "missing.glb"))
    with pytest.raises(ValueError, match="not a file and not a built-in scene"):
        obscura.load("no-such-scene")
    bad = tmp_path / "bad.gltf"
    bad.write_text('{"asset": {"version": "2.0"}, "buffers": [{"byteLength": 4, "uri": "missing.bin"}]')
    with pytest.raises(RuntimeError, match="bad.gltf"):
        obscura.load(str(bad))
    with pytest.raises(ValueError, match="camera"):
        render(room, obscura.Camera.look_at((0, 0, 0), (0, 0, 0)))
    s = obscura.FrameSettings()
    s.ao.sampleCount = 5
    with pytest.raises(ValueError, match="sampleCount"):
        render(room, room.default_camera, settings=s)


def test_two_renderers_in_two_threads_give_the_single_thread_pixels(room):
    cams = [room.default_camera, obscura.Camera.look_at((3, 1.5, 4), (0, 0.5, 0), fov=55, near=0.1, far=60)]
    expected = [obscura.Renderer(width=W, height=H, threads=1).render(room, c).color for c in cams]
    results = [None, None]

    def work(i):
        r = obscura.Renderer(width=W, height=H, threads=2)
        for _ in range(3):
            results[i] = r.render(room, cams[i]).color

    threads = [threading.Thread(target=work, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for got, want in zip(results, expected):
        assert np.array_equal(got, want)


def test_builtin_scenes_are_listed():
    names = obscura.builtin_scenes()
    assert names[0] == "default" and "sphere-plane" in names


def test_instance_ids_are_exact_and_never_blended(room):
    f = render(room, room.default_camera)
    covered = f.primitive_id != 0xFFFFFFFF
    assert np.all(f.instance_id[~covered] == 0xFFFFFFFF) and np.all(f.instance_id[covered] < room.num_instances)
    seen = np.unique(f.instance_id[covered])
    assert len(seen) >= 4
    # The room's instances are untextured, one material each: every pixel of an instance
    # has its material's albedo, and the same material id.
    for i in seen:
        mask = f.instance_id == i
        assert len(np.unique(f.albedo[mask].reshape(-1, 4), axis=0)) == 1
        assert len(np.unique(f.material_id[mask])) == 1 and len(np.unique(f.mesh_id[mask])) == 1


def test_camera_info_projects_world_points_onto_their_pixels(room):
    cam = obscura.Camera.look_at((3, 1.5, 4), (0, 0.5, 0), fov=55, near=0.1, far=60)
    f = render(room, cam)
    info = f.camera_info()
    assert info["near"] == pytest.approx(0.1, rel=1e-4) and info["far"] == pytest.approx(60, rel=1e-4)
    K, Rt = np.asarray(info["K"]), np.asarray(info["world_to_camera_opencv"])
    # Back-project covered pixels through the OpenGL pose and depth, re-project with K (OpenCV).
    inv = np.linalg.inv(np.asarray(info["world_to_camera_opengl"]))
    ys, xs = np.nonzero(f.depth > 0)
    pick = slice(None, None, max(1, len(xs) // 200))
    xs, ys = xs[pick], ys[pick]
    z = f.depth[ys, xs].astype(np.float64)
    P = np.asarray(f.projection_matrix, dtype=np.float64)
    cam_gl = np.stack([(2 * (xs + 0.5) / W - 1) / P[0, 0] * z, (1 - 2 * (ys + 0.5) / H) / P[1, 1] * z, -z, np.ones_like(z)])
    world = inv @ cam_gl
    cv = Rt @ world
    uv = (K @ cv[:3]) / cv[2]
    np.testing.assert_allclose(uv[0], xs + 0.5, atol=1e-3)
    np.testing.assert_allclose(uv[1], ys + 0.5, atol=1e-3)
    import json
    json.dumps(info)


def write_two_quads(path):
    """Two unit quads side by side (nodes "left" and "right"), facing +Z at z = 0; the left
    node says extras.semantic_id 7, the right one inherits 3 from its parent."""
    import base64
    import json
    pos = np.array([[-1, -1, 0], [1, -1, 0], [1, 1, 0], [-1, 1, 0]], dtype=np.float32)
    idx = np.array([0, 1, 2, 0, 2, 3], dtype=np.uint16)
    blob = pos.tobytes() + idx.tobytes()
    gltf = {
        "asset": {"version": "2.0"}, "scene": 0,
        "scenes": [{"nodes": [0, 2]}],
        "nodes": [{"name": "left", "mesh": 0, "translation": [-1.2, 0, 0], "extras": {"semantic_id": 7}},
                  {"name": "right", "mesh": 0},
                  {"name": "group", "children": [1], "translation": [1.2, 0, 0], "extras": {"semantic_id": 3}}],
        "meshes": [{"name": "quad", "primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
        "buffers": [{"byteLength": len(blob), "uri": "data:application/octet-stream;base64," + base64.b64encode(blob).decode()}],
        "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48}, {"buffer": 0, "byteOffset": 48, "byteLength": 12}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [-1, -1, 0], "max": [1, 1, 0]},
                      {"bufferView": 1, "componentType": 5123, "count": 6, "type": "SCALAR"}],
    }
    path.write_text(json.dumps(gltf))


def test_node_and_semantic_ids_come_from_the_file(tmp_path):
    path = tmp_path / "quads.gltf"
    write_two_quads(path)
    scene = obscura.load(str(path))
    ids = {d["node_name"]: d for d in scene.id_map()}
    assert ids["left"]["node"] == 0 and ids["left"]["semantic_id"] == 7
    assert ids["right"]["node"] == 1 and ids["right"]["semantic_id"] == 3 and ids["right"]["mesh_name"] == "quad"
    f = obscura.Renderer(width=120, height=60, threads=2).render(scene, obscura.Camera.look_at((0, 0, 4), (0, 0, 0), fov=60))
    # At z = 0 the image spans x in [-4.62, 4.62]: the quads' centres (x = -+1.2) fall on columns 44 and 75.
    row = f.semantic_id[30]
    assert row[44] == 7 and row[75] == 3 and row[60] == -1
    assert f.node_id[30, 44] == 0 and f.node_id[30, 75] == 1 and f.node_id[30, 60] == 0xFFFFFFFF


def test_ao_follows_the_principal_point_too(room):
    # The same shift by whole AO-noise tiles (16 and 8 px: 8 and 4 half-resolution pixels): the AO
    # moves with the image (its view rays come from the shifted projection), away from the borders.
    pose = np.linalg.inv(np.asarray(room.default_camera.view_matrix()))

    def cam(dx, dy):
        return obscura.Camera.from_intrinsics(fx=120, fy=120, cx=W / 2 + dx, cy=H / 2 - dy, width=W, height=H, pose=pose,
                                              convention="opengl")

    r = obscura.Renderer(width=W, height=H, threads=2)
    a = r.render(room, cam(0, 0)).ao
    b = r.render(room, cam(16, 8)).ao
    m = 16
    d = np.abs(b[m:-8 - m, 16 + m:-m] - a[8 + m:-m, m:-16 - m])
    assert np.percentile(d, 99) < 0.005, np.percentile(d, 99)


def test_an_orthographic_camera_has_parallel_rays_and_matches_the_cli(room):
    cam = obscura.Camera.look_at((7.5, 2.6, 7.5), (-2, 1.6, -4), near=0.1, far=60, ortho_half_height=4.0)
    assert cam.orthographic and cam.ortho_half_height == 4.0
    f = render(room, cam)
    covered = f.depth > 0
    assert covered.any()
    # Parallel rays: the distance along each ray is the depth.
    np.testing.assert_array_equal(f.distance, f.depth)
    info = f.camera_info()
    assert info["projection"] == "orthographic" and "K" not in info
    assert info["near"] == pytest.approx(0.1, rel=1e-4) and info["far"] == pytest.approx(60, rel=1e-4)
    # Each covered pixel, back-projected along the view axis, projects onto itself with the
    # documented pixels_per_unit and principal_point; the world point's depth is its view z.
    sx, sy = info["pixels_per_unit"]
    cx, cy = info["principal_point"]
    assert sy == pytest.approx(H / 2 / 4.0) and sx == pytest.approx(sy)
    ys, xs = np.nonzero(covered)
    pick = slice(None, None, max(1, len(xs) // 200))
    xs, ys = xs[pick], ys[pick]
    z = f.depth[ys, xs].astype(np.float64)
    cam_gl = np.stack([(xs + 0.5 - cx) / sx, (cy - (ys + 0.5)) / sy, -z, np.ones_like(z)])
    world = np.linalg.inv(np.asarray(info["world_to_camera_opengl"])) @ cam_gl
    back = np.asarray(info["world_to_camera_opengl"]) @ world
    np.testing.assert_allclose(back[2], -z, rtol=1e-6)
    # The world points lie along the view direction from the pixels' points on the eye plane.
    forward = np.array([-2 - 7.5, 1.6 - 2.6, -4 - 7.5])
    forward /= np.linalg.norm(forward)
    eye_plane = world[:3] - forward[:, None] * z
    np.testing.assert_allclose((eye_plane - np.array([[7.5], [2.6], [7.5]])).T @ forward, 0.0, atol=1e-3)
    assert cli_image_hash("--ortho", "4") == image_hash(f)
    with pytest.raises(ValueError, match="ortho_half_height"):
        obscura.Camera.look_at((0, 0, 1), (0, 0, 0), ortho_half_height=0)


def test_the_cli_id_passes_are_the_python_arrays(tmp_path):
    path = tmp_path / "quads.gltf"
    write_two_quads(path)
    scene = obscura.load(str(path))
    f = obscura.Renderer(width=120, height=60, threads=2).render(scene, obscura.Camera.look_at((0, 0, 4), (0, 0, 0), fov=60))
    passes = {"instance": f.instance_id, "semantic": f.semantic_id, "mesh": f.mesh_id, "material": f.material_id,
              "node": f.node_id, "primitive": f.primitive_id}
    out = subprocess.run([CLI, "render", str(path), "-o", str(tmp_path / "q.png"), "--width", "120", "--height", "60",
                          "--eye", "0,0,4", "--target", "0,0,0", "--fov", "60", "--aov", ",".join(passes), "--hash"],
                         capture_output=True, text=True, check=True).stdout
    hashes = {l.split()[1]: l.split()[-1] for l in out.splitlines() if l.startswith("hash ")}
    for name, array in passes.items():
        # The CLI hashes "WxH u32\n" and then the plane's 32-bit values (background 0xFFFFFFFF; -1 in semantic_id).
        digest = hashlib.sha256(b"120x60 u32\n" + np.ascontiguousarray(array).astype(np.uint32, copy=False).view(np.uint32).tobytes()).hexdigest()
        assert hashes[name] == digest, name
        assert (tmp_path / f"q.{name}.exr").is_file()
    import json
    ids = json.loads((tmp_path / "q.ids.json").read_text())
    assert ids["background"] == 0xFFFFFFFF
    assert [i["node_name"] for i in ids["instances"]] == ["left", "right"]
    assert [i["semantic_id"] for i in ids["instances"]] == [7, 3]


def test_a_name_to_class_map_overrides_the_files_classes(tmp_path):
    path = tmp_path / "quads.gltf"
    write_two_quads(path)
    # "left" names a node (class 7 in the file), "quad" the mesh both instances share.
    scene = obscura.load(str(path), classes={"left": 11, "quad": 5})
    f = obscura.Renderer(width=120, height=60, threads=2).render(scene, obscura.Camera.look_at((0, 0, 4), (0, 0, 0), fov=60))
    row = f.semantic_id[30]
    assert row[44] == 11 and row[75] == 5 and row[60] == -1
    assert [i["semantic_id"] for i in scene.id_map()] == [11, 5]


def test_saved_arrays_are_the_clis_files(room, tmp_path):
    cam = obscura.Camera.look_at((7.5, 2.6, 7.5), (-2, 1.6, -4), fov=60, near=0.1, far=60)
    frame = render(room, cam)
    obscura.save(str(tmp_path / "py.png"), frame.color)
    obscura.save(str(tmp_path / "py.depth.exr"), frame.depth)
    obscura.save(str(tmp_path / "py.instance.exr"), frame.instance_id)
    subprocess.run([CLI, "render", "default", "--detail", "0.25", "--width", str(W), "--height", str(H),
                    "--eye", "7.5,2.6,7.5", "--target", "-2,1.6,-4", "--fov", "60", "--near", "0.1", "--far", "60",
                    "-o", str(tmp_path / "cli.png"), "--aov", "depth,instance"], capture_output=True, check=True)
    import filecmp
    for name in ("depth.exr", "instance.exr"):
        assert filecmp.cmp(tmp_path / ("py." + name), tmp_path / ("cli." + name), shallow=False), name
    done = subprocess.run([CLI, "diff", str(tmp_path / "py.png"), str(tmp_path / "cli.png"), "--fail-above", "0"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr
    # An RGBA file against the CLI's RGB one: the RGB one counts as opaque, so only the pixel
    # whose alpha is not 1 differs, by that alpha's step.
    translucent = frame.color.copy()
    translucent[5, 7, 3] = 254
    obscura.save(str(tmp_path / "rgba.png"), translucent)
    out = subprocess.run([CLI, "diff", str(tmp_path / "rgba.png"), str(tmp_path / "cli.png")],
                         capture_output=True, text=True, check=True).stdout
    fields = dict(f.split("=") for f in out.splitlines()[-1].split()[1:])
    assert float(fields["max"]) == pytest.approx(1 / 255, rel=1e-4) and fields["differing"] == "1", out
    with pytest.raises(ValueError, match="save: expected"):
        obscura.save(str(tmp_path / "bad.exr"), np.zeros((4, 4), dtype=np.float64).astype(np.int8))


def test_world_normals_are_the_camera_normals_turned_back(room):
    cam = obscura.Camera.look_at((3, 1.5, 4), (0, 0.5, 0), fov=55, near=0.1, far=60)
    f = render(room, cam)
    world = f.world_normal
    assert world.shape == (H, W, 3) and world.dtype == np.float32
    covered = f.depth > 0
    np.testing.assert_array_equal(world[~covered], 0)
    # The view matrix's rotation takes them back to camera space.
    R = np.asarray(f.view_matrix, dtype=np.float64)[:3, :3]
    np.testing.assert_allclose(world[covered] @ R.T, f.normal[covered], atol=1e-5)
    # The floor, at the bottom of the image, faces up in the world.
    assert np.allclose(world[H - 2, W // 2], (0, 1, 0), atol=2e-3), world[H - 2, W // 2]


def test_level_of_detail_keeps_the_instance_ids(room):
    # The room's balls far away: simplified meshes, the same instances where they were.
    cam = obscura.Camera.look_at((24, 6, 30), (0, 0.5, 0), fov=30, near=0.5, far=200)
    s = obscura.FrameSettings()
    s.ao.enabled = False
    full = render(room, cam, settings=s)
    s.lodPixelError = 1.0
    lod = render(room, cam, settings=s)
    assert np.mean(lod.instance_id == full.instance_id) > 0.99
    assert np.mean(lod.color == full.color) < 1.0  # something was drawn simplified
