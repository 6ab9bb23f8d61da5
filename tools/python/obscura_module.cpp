// The Python package's native part (`obscura._obscura`): scenes, cameras, the
// renderer and its frames as numpy arrays. The Python side (obscura/__init__.py)
// adds the camera constructors.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <map>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <cstring>
#include <optional>
#include <string>

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include "obscura/builtin_scenes.h"
#include "obscura/frame_renderer.h"
#include "obscura/gltf_loader.h"
#include "obscura/tbb_scheduler.h"

namespace py = pybind11;

namespace obscura::python {
namespace {

// A Status as the Python exception a caller would expect for its code.
void throwIfFailed(const Status& s) {
    if (s.ok()) return;
    switch (s.code) {
        case StatusCode::kInvalidArgument: throw py::value_error(s.message);
        case StatusCode::kOutOfMemory: throw std::bad_alloc();  // pybind11 raises MemoryError
        case StatusCode::kIoError: throw std::ios_base::failure(s.message);
        default: throw std::runtime_error(s.message);
    }
}

// A loaded scene; renderers borrow its meshes and textures, so Python keeps it
// alive while a renderer holds it.
struct PyScene {
    Scene scene;
    std::vector<GltfCamera> cameras;
    std::vector<std::string> warnings;
    std::vector<GltfInstanceInfo> instances;  // empty for built-in scenes
};

std::shared_ptr<PyScene> load(const std::string& nameOrPath, float detail, int sceneIndex, const std::map<std::string, int>& classes) {
    auto out = std::make_shared<PyScene>();
    if (isGltfPath(nameOrPath) || std::filesystem::is_regular_file(nameOrPath)) {
        if (!std::filesystem::is_regular_file(nameOrPath)) {
            PyErr_SetString(PyExc_FileNotFoundError, (nameOrPath + ": no such file").c_str());
            throw py::error_already_set();
        }
        GltfLoadOptions options;
        options.sceneIndex = sceneIndex;
        GltfLoadResult result;
        const Status s = loadGltf(nameOrPath, options, &result);
        throwIfFailed(s);
        out->scene = std::move(result.scene);
        out->cameras = std::move(result.cameras);
        out->warnings = std::move(result.warnings);
        out->instances = std::move(result.instances);
        // The caller's classes by node name, else by mesh name, over the file's extras.
        for (GltfInstanceInfo& info : out->instances) {
            auto it = classes.find(info.nodeName);
            if (it == classes.end() || info.nodeName.empty()) it = info.meshName.empty() ? classes.end() : classes.find(info.meshName);
            if (it != classes.end()) info.semanticId = it->second;
        }
        return out;
    }
    std::optional<Scene> builtin = makeBuiltinScene(nameOrPath, detail);
    if (!builtin) throw py::value_error(nameOrPath + ": not a file and not a built-in scene (obscura.builtin_scenes())");
    out->scene = std::move(*builtin);
    return out;
}

class BufferPool;

// One rendered frame: its own copies of the renderer's planes (the renderer
// reuses its buffers for the next frame), taken with one copy each. What is
// derived from them (distance, decoded normals, ids) is computed on first use.
struct PyFrame {
    int width = 0, height = 0;
    py::array_t<uint8_t> color, albedo;  // HxWx4, views of RGBA8 words
    py::array_t<float> depth, ao;
    py::array_t<uint32_t> primitiveId;
    py::array_t<uint32_t> packedNormal;  // octahedral, as the G-buffer holds it (not exposed)
    std::shared_ptr<const PyScene> scene;
    std::shared_ptr<BufferPool> pool;
    Camera camera;
    FrameTimings timings;
    glm::mat4 view{1.0f}, projection{1.0f};
    // Computed on first use.
    std::optional<py::array_t<float>> distance, normal;
    std::optional<py::array_t<uint32_t>> instanceId, meshId, materialId, nodeId;
    std::optional<py::array_t<int32_t>> semanticId;
};

// Buffers of frames Python has let go, kept for the next frames: a fresh
// megabyte-sized allocation is a fresh mapping, and faulting its pages in cost
// more than rendering a small frame. One pool per renderer, shared with the
// arrays it handed out (they may outlive it). Used with the GIL held.
class BufferPool {
public:
    ~BufferPool() {
        for (auto& [bytes, list] : mFree)
            for (void* p : list) std::free(p);
    }
    void* take(size_t bytes) {
        auto& list = mFree[bytes];
        if (list.empty()) return std::malloc(std::max<size_t>(bytes, 1));
        void* p = list.back();
        list.pop_back();
        return p;
    }
    void give(size_t bytes, void* p) {
        auto& list = mFree[bytes];
        if (list.size() < kKeptPerSize) list.push_back(p);
        else std::free(p);
    }

private:
    static constexpr size_t kKeptPerSize = 32;  // frames alive at once, per plane kind, beyond which memory is returned
    std::map<size_t, std::vector<void*>> mFree;
};

template <class T>
py::array_t<T> planeArray(const std::shared_ptr<BufferPool>& pool, int height, int width, int channels) {
    const size_t bytes = size_t(height) * size_t(width) * size_t(channels) * sizeof(T);
    void* data = pool->take(bytes);
    if (!data) throw std::bad_alloc();
    struct Lease {
        std::shared_ptr<BufferPool> pool;
        size_t bytes;
        void* data;
    };
    py::capsule base(new Lease{pool, bytes, data}, [](void* lease) {
        auto* l = static_cast<Lease*>(lease);
        l->pool->give(l->bytes, l->data);
        delete l;
    });
    std::vector<py::ssize_t> shape{height, width};
    if (channels > 1) shape.push_back(channels);
    return py::array_t<T>(shape, static_cast<T*>(data), base);
}

// Rows of a strided plane into a packed HxW(xC) array.
template <class T, class U>
void copyRows(const U* src, int stride, int width, int height, py::array_t<T>& dst) {
    char* out = reinterpret_cast<char*>(dst.mutable_data());
    const size_t rowBytes = size_t(width) * sizeof(U);
    for (int y = 0; y < height; ++y) std::memcpy(out + size_t(y) * rowBytes, src + size_t(y) * size_t(stride), rowBytes);
}

PyFrame collect(const FrameRenderer& r, const std::shared_ptr<PyScene>& source, const Camera& camera,
                const std::shared_ptr<BufferPool>& pool) {
    const FrameSettings& fs = r.settings();
    const int W = fs.width, H = fs.height;
    const GBufferConstView g = r.gbuffer().view();
    PyFrame f;
    f.width = W;
    f.height = H;
    f.scene = source;
    f.pool = pool;
    f.camera = camera;
    f.view = viewMatrix(camera);
    f.projection = projectionMatrix(camera, W, H);
    f.color = planeArray<uint8_t>(pool, H, W, 4);
    copyRows(r.image().data(), W, W, H, f.color);
    f.depth = planeArray<float>(pool, H, W, 1);
    copyRows(g.depth, g.stride, W, H, f.depth);
    f.albedo = planeArray<uint8_t>(pool, H, W, 4);
    copyRows(g.albedo, g.stride, W, H, f.albedo);
    f.primitiveId = planeArray<uint32_t>(pool, H, W, 1);
    copyRows(g.primId, g.stride, W, H, f.primitiveId);
    const PlaneView ao = r.ao().ao();
    f.ao = planeArray<float>(pool, H, W, 1);
    copyRows(ao.data, ao.stride, W, H, f.ao);
    f.packedNormal = planeArray<uint32_t>(pool, H, W, 1);
    copyRows(g.normal, g.stride, W, H, f.packedNormal);
    return f;
}

const py::array_t<float>& frameDistance(PyFrame& f) {
    if (f.distance) return *f.distance;
    const int W = f.width, H = f.height;
    py::array_t<float> out = planeArray<float>(f.pool, H, W, 1);
    auto distance = out.mutable_unchecked<2>();
    auto depth = f.depth.unchecked<2>();
    const float invFx = 1.0f / f.projection[0][0], invFy = 1.0f / f.projection[1][1];
    for (int y = 0; y < H; ++y)
        for (int x = 0; x < W; ++x) {
            const float d = depth(y, x);
            // Ray length to the surface: depth times the pixel's ray at unit depth
            // (relative to where the view axis meets the image); parallel rays: the depth.
            const float rx = (2.0f * (float(x) + 0.5f) / float(W) - 1.0f - f.camera.principalShift.x) * invFx;
            const float ry = (1.0f - 2.0f * (float(y) + 0.5f) / float(H) - f.camera.principalShift.y) * invFy;
            distance(y, x) = !(d > 0.0f) ? 0.0f : f.camera.orthographic ? d : d * std::sqrt(rx * rx + ry * ry + 1.0f);
        }
    f.distance = std::move(out);
    return *f.distance;
}

const py::array_t<float>& frameNormal(PyFrame& f) {
    if (f.normal) return *f.normal;
    py::array_t<float> out = planeArray<float>(f.pool, f.height, f.width, 3);
    auto normal = out.mutable_unchecked<3>();
    auto depth = f.depth.unchecked<2>();
    for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) {
            const glm::vec3 n = depth(y, x) > 0.0f ? decodeOctahedral(f.packedNormal.data()[size_t(y) * size_t(f.width) + size_t(x)]) : glm::vec3(0.0f);
            for (int c = 0; c < 3; ++c) normal(y, x, c) = n[c];
        }
    f.normal = std::move(out);
    return *f.normal;
}

// The five id planes at once (one instance lookup per pixel serves them all).
void frameIds(PyFrame& f) {
    if (f.instanceId) return;
    const int W = f.width, H = f.height;
    const PyScene& source = *f.scene;
    const Scene& scene = source.scene;
    py::array_t<uint32_t> instanceId = planeArray<uint32_t>(f.pool, H, W, 1), meshId = planeArray<uint32_t>(f.pool, H, W, 1),
                          materialId = planeArray<uint32_t>(f.pool, H, W, 1), nodeId = planeArray<uint32_t>(f.pool, H, W, 1);
    py::array_t<int32_t> semanticId = planeArray<int32_t>(f.pool, H, W, 1);
    uint32_t* inst = instanceId.mutable_data();
    uint32_t* mesh = meshId.mutable_data();
    uint32_t* material = materialId.mutable_data();
    uint32_t* node = nodeId.mutable_data();
    int32_t* semantic = semanticId.mutable_data();
    const uint32_t* prim = f.primitiveId.data();
    const InstanceIds ids(scene);
    uint32_t last = kNoPrimitive;
    for (size_t i = 0; i < size_t(W) * size_t(H); ++i) {
        inst[i] = mesh[i] = material[i] = node[i] = kNoPrimitive;
        semantic[i] = -1;
        const uint32_t k = ids.instanceOf(prim[i], last);
        if (k == kNoPrimitive) continue;
        last = k;
        inst[i] = k;
        mesh[i] = scene.instances[k].mesh;
        material[i] = scene.instances[k].material;
        if (k < source.instances.size()) {
            node[i] = uint32_t(source.instances[k].node);
            semantic[i] = source.instances[k].semanticId;
        }
    }
    f.instanceId = std::move(instanceId);
    f.meshId = std::move(meshId);
    f.materialId = std::move(materialId);
    f.nodeId = std::move(nodeId);
    f.semanticId = std::move(semanticId);
}

// The renderer with its scheduler, and the scene it last uploaded.
class PyRenderer {
public:
    PyRenderer(int width, int height, unsigned threads, const FrameSettings& settings)
        : mScheduler(threads), mSettings(settings) {
        mSettings.width = width;
        mSettings.height = height;
        mRenderer = std::make_unique<FrameRenderer>(mSettings);
    }

    PyFrame render(const std::shared_ptr<PyScene>& scene, const Camera& camera) {
        if (!scene) throw py::value_error("render: scene is None");
        if (const char* problem = cameraProblem(camera)) throw py::value_error(std::string("camera: ") + problem);
        FrameTimings timings;
        Status s;
        {
            py::gil_scoped_release release;
            if (scene != mScene) {
                s = mRenderer->setScene(scene->scene);
                if (s.ok()) mScene = scene;
            }
            if (s.ok()) s = mRenderer->render(camera, mScheduler, &timings);
        }
        throwIfFailed(s);
        PyFrame f = collect(*mRenderer, scene, camera, mPool);
        f.timings = timings;
        return f;
    }

    void setAo(const AoSettings& ao) {
        throwIfFailed(mRenderer->setAoSettings(ao));
        mSettings.ao = ao;
    }
    void resize(int width, int height) {
        throwIfFailed(mRenderer->resize(width, height));
        mSettings.width = width;
        mSettings.height = height;
    }
    const FrameSettings& settings() const { return mRenderer->settings(); }
    float aoRadius() const { return mRenderer->aoRadius(); }

private:
    TbbScheduler mScheduler;
    FrameSettings mSettings;
    std::unique_ptr<FrameRenderer> mRenderer;
    std::shared_ptr<PyScene> mScene;  // keeps the borrowed scene alive
    std::shared_ptr<BufferPool> mPool = std::make_shared<BufferPool>();
};

py::array_t<float> matrixArray(const glm::mat4& m) {
    py::array_t<float> out({4, 4});
    auto o = out.mutable_unchecked<2>();
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) o(r, c) = m[c][r];  // glm is column-major
    return out;
}

AoSettings sceneScaledAo() {
    AoSettings s;
    s.radius = 0.0f;
    return s;
}

FrameSettings defaultFrameSettings() {
    FrameSettings s;
    s.ao = sceneScaledAo();
    return s;
}

py::list builtinNames() {
    py::list names;
    for (const BuiltinSceneInfo& info : builtinScenes()) names.append(info.name);
    return names;
}

}  // namespace

PYBIND11_MODULE(_obscura, m) {
    m.doc() = "Obscura: a CPU rasterizer with screen-space ambient occlusion";

    py::enum_<AoMethod>(m, "AoMethod").value("kHorizon", AoMethod::kHorizon).value("kHemisphere", AoMethod::kHemisphere);
    py::enum_<AoResolution>(m, "AoResolution")
        .value("kFull", AoResolution::kFull).value("kHalf", AoResolution::kHalf).value("kQuarter", AoResolution::kQuarter);
    py::enum_<AoNoise>(m, "AoNoise").value("kTile4", AoNoise::kTile4).value("kIgn", AoNoise::kIgn).value("kNone", AoNoise::kNone);
    py::enum_<AoBlurMode>(m, "AoBlurMode")
        .value("kBilateral", AoBlurMode::kBilateral).value("kDiscard", AoBlurMode::kDiscard).value("kOff", AoBlurMode::kOff);
    py::enum_<AoUpsample>(m, "AoUpsample")
        .value("kJoint", AoUpsample::kJoint).value("kBilinear", AoUpsample::kBilinear).value("kNearest", AoUpsample::kNearest);
    py::enum_<SimdTarget>(m, "SimdTarget")
        .value("kScalar", SimdTarget::kScalar).value("kSse4", SimdTarget::kSse4).value("kAvx2", SimdTarget::kAvx2)
        .value("kAvx512", SimdTarget::kAvx512).value("kNeon", SimdTarget::kNeon).value("kBest", SimdTarget::kBest);

    // Settings keep the C++ field names (docs: obscura/ao.h, composite.h, frame_renderer.h);
    // as in the CLI, the AO radius defaults to 0: scaled to the scene.
    py::class_<AoSettings>(m, "AoSettings")
        .def(py::init([] { return sceneScaledAo(); }))
        .def_readwrite("enabled", &AoSettings::enabled)
        .def_readwrite("method", &AoSettings::method)
        .def_readwrite("resolution", &AoSettings::resolution)
        .def_readwrite("sampleCount", &AoSettings::sampleCount)
        .def_readwrite("radius", &AoSettings::radius)
        .def_readwrite("intensity", &AoSettings::intensity)
        .def_readwrite("power", &AoSettings::power)
        .def_readwrite("bias", &AoSettings::bias)
        .def_readwrite("noise", &AoSettings::noise)
        .def_readwrite("blurMode", &AoSettings::blurMode)
        .def_readwrite("blurTaps", &AoSettings::blurTaps)
        .def_readwrite("blurStride", &AoSettings::blurStride)
        .def_readwrite("blurJitter", &AoSettings::blurJitter)
        .def_readwrite("blurImportance", &AoSettings::blurImportance)
        .def_readwrite("blurDepthSigma", &AoSettings::blurDepthSigma)
        .def_readwrite("blurNormalPower", &AoSettings::blurNormalPower)
        .def_readwrite("upsample", &AoSettings::upsample)
        .def_readwrite("temporal", &AoSettings::temporal);
    py::class_<CompositeSettings>(m, "CompositeSettings")
        .def(py::init<>())
        .def_readwrite("aoOnly", &CompositeSettings::aoOnly);
    py::class_<FrameSettings>(m, "FrameSettings")
        .def(py::init([] { return defaultFrameSettings(); }))
        .def_readwrite("simd", &FrameSettings::simd)
        .def_readwrite("ao", &FrameSettings::ao)
        .def_readwrite("composite", &FrameSettings::composite)
        .def_readwrite("clusterCulling", &FrameSettings::clusterCulling)
        .def_readwrite("antialias", &FrameSettings::antialias)
        .def_readwrite("lodPixelError", &FrameSettings::lodPixelError);

    py::class_<Camera>(m, "Camera")
        .def(py::init([](std::array<float, 3> eye, std::array<float, 3> target, std::array<float, 3> up, float fov,
                         float near, float far) {
                 return Camera{{eye[0], eye[1], eye[2]}, {target[0], target[1], target[2]}, {up[0], up[1], up[2]}, fov, near, far};
             }),
             py::arg("eye"), py::arg("target"), py::arg("up") = std::array<float, 3>{0, 1, 0}, py::arg("fov") = 50.0f,
             py::arg("near") = 0.1f, py::arg("far") = 100.0f)
        .def_property_readonly("eye", [](const Camera& c) { return std::array<float, 3>{c.eye.x, c.eye.y, c.eye.z}; })
        .def_property_readonly("target", [](const Camera& c) { return std::array<float, 3>{c.target.x, c.target.y, c.target.z}; })
        .def_property_readonly("up", [](const Camera& c) { return std::array<float, 3>{c.up.x, c.up.y, c.up.z}; })
        .def_readonly("fov", &Camera::fovYDegrees)
        .def_readonly("near", &Camera::nearPlane)
        .def_readonly("far", &Camera::farPlane)
        .def_property(
            "principal_shift", [](const Camera& c) { return std::array<float, 2>{c.principalShift.x, c.principalShift.y}; },
            [](Camera& c, std::array<float, 2> s) { c.principalShift = {s[0], s[1]}; },
            "lens shift in normalized device units (x right, y up); intrinsics cx, cy give (2 cx / W - 1, 1 - 2 cy / H)")
        .def_readwrite("orthographic", &Camera::orthographic, "parallel projection instead of perspective (fov unused)")
        .def_readwrite("ortho_half_height", &Camera::orthoHalfHeight,
                       "orthographic: world units from the image centre to its top edge (glTF ymag)")
        .def("view_matrix", [](const Camera& c) { return matrixArray(viewMatrix(c)); }, "world -> camera, OpenGL convention")
        .def("projection_matrix", [](const Camera& c, int w, int h) { return matrixArray(projectionMatrix(c, w, h)); },
             py::arg("width"), py::arg("height"))
        .def("__repr__", [](const Camera& c) {
            char buf[256], lens[64];
            if (c.orthographic) std::snprintf(lens, sizeof lens, "ortho_half_height=%g", c.orthoHalfHeight);
            else std::snprintf(lens, sizeof lens, "fov=%g", c.fovYDegrees);
            std::snprintf(buf, sizeof buf, "Camera(eye=(%g, %g, %g), target=(%g, %g, %g), up=(%g, %g, %g), %s, near=%g, far=%g)",
                          c.eye.x, c.eye.y, c.eye.z, c.target.x, c.target.y, c.target.z, c.up.x, c.up.y, c.up.z, lens,
                          c.nearPlane, c.farPlane);
            return std::string(buf);
        });

    py::class_<PyScene, std::shared_ptr<PyScene>>(m, "Scene")
        .def_property_readonly("name", [](const PyScene& s) { return s.scene.name; })
        .def_property_readonly("warnings", [](const PyScene& s) { return s.warnings; })
        .def_property_readonly("num_instances", [](const PyScene& s) { return s.scene.instances.size(); })
        .def_property_readonly("num_meshes", [](const PyScene& s) { return s.scene.meshes.size(); })
        .def_property_readonly("default_camera", [](const PyScene& s) -> std::optional<Camera> {
            return s.scene.defaultCamera ? s.scene.defaultCamera : std::optional<Camera>(frameSphere(s.scene.bounds()));
        })
        .def_property_readonly("cameras", [](const PyScene& s) {
            std::vector<Camera> out;
            for (const GltfCamera& c : s.cameras) out.push_back(c.camera);
            return out;
        })
        .def_property_readonly("bounding_radius", [](const PyScene& s) { return s.scene.bounds().radius; })
        .def("id_map", [](const PyScene& s) {
            // What each instance id stands for (JSON-ready): node, names, mesh, material, class.
            py::list out;
            for (size_t i = 0; i < s.scene.instances.size(); ++i) {
                py::dict d;
                d["instance"] = i;
                d["mesh"] = s.scene.instances[i].mesh;
                d["material"] = s.scene.instances[i].material;
                const GltfInstanceInfo info = i < s.instances.size() ? s.instances[i] : GltfInstanceInfo{};
                d["node"] = info.node;
                d["node_name"] = info.nodeName;
                d["mesh_name"] = info.meshName;
                d["semantic_id"] = info.semanticId;
                out.append(d);
            }
            return out;
        });

    m.def("load", &load, py::arg("scene"), py::arg("detail") = 1.0f, py::arg("gltf_scene") = -1,
          py::arg("classes") = std::map<std::string, int>{},
          "A glTF 2.0 file (.gltf/.glb) or a built-in scene's name; raises ValueError for a missing file or an "
          "unknown name, RuntimeError for a malformed or unsupported file (warnings in Scene.warnings). "
          "classes: {name: class id}, the semantic_id of instances whose node (else mesh) has that name, "
          "over the file's extras.semantic_id");
    m.def("builtin_scenes", &builtinNames, "the built-in scenes' names, the default one first");
    m.def("_fov_from_focal", &fovYFromFocal, py::arg("height"), py::arg("fy"),
          "vertical field of view (degrees) of focal length fy pixels over `height` pixels, with the engine's own atan "
          "(the batch manifest's bits)");

    py::class_<PyFrame>(m, "Frame")
        .def_readonly("color", &PyFrame::color, "HxWx4 uint8, sRGB RGBA")
        .def_readonly("depth", &PyFrame::depth, "HxW float32, view-space z (distance along the view axis); 0 = background")
        .def_property_readonly("distance", &frameDistance,
                               "HxW float32, distance from the eye along the pixel's ray (computed on first use); 0 = background")
        .def_property_readonly("normal", &frameNormal,
                               "HxWx3 float32, unit normal in camera space (OpenGL axes; computed on first use); 0 = background")
        .def_readonly("ao", &PyFrame::ao, "HxW float32, ambient occlusion, 1 = open")
        .def_readonly("albedo", &PyFrame::albedo, "HxWx4 uint8, the surface's base colour (sRGB RGB), unlit; A its material's baked occlusion (255 = none)")
        .def_readonly("primitive_id", &PyFrame::primitiveId, "HxW uint32, triangle index in draw order; 0xFFFFFFFF = background")
        .def_property_readonly("instance_id", [](PyFrame& f) { frameIds(f); return *f.instanceId; },
                               "HxW uint32, index into the scene's instances (glTF: mesh nodes in traversal order); 0xFFFFFFFF = background")
        .def_property_readonly("mesh_id", [](PyFrame& f) { frameIds(f); return *f.meshId; },
                               "HxW uint32, the instance's mesh; 0xFFFFFFFF = background")
        .def_property_readonly("material_id", [](PyFrame& f) { frameIds(f); return *f.materialId; },
                               "HxW uint32, the instance's material; 0xFFFFFFFF = background")
        .def_property_readonly("node_id", [](PyFrame& f) { frameIds(f); return *f.nodeId; },
                               "HxW uint32, the glTF node; 0xFFFFFFFF = background or a built-in scene")
        .def_property_readonly("semantic_id", [](PyFrame& f) { frameIds(f); return *f.semanticId; },
                               "HxW int32, extras.semantic_id of the node, its mesh or an ancestor (or Scene classes); -1 = none or background")
        .def_property_readonly("view_matrix", [](const PyFrame& f) { return matrixArray(f.view); })
        .def_property_readonly("projection_matrix", [](const PyFrame& f) { return matrixArray(f.projection); })
        .def_property_readonly("frame_ms", [](const PyFrame& f) { return f.timings.frameMs; });

    py::class_<PyRenderer>(m, "Renderer")
        .def(py::init<int, int, unsigned, const FrameSettings&>(), py::arg("width") = 640, py::arg("height") = 480,
             py::arg("threads") = 0, py::arg("settings") = defaultFrameSettings(),
             "threads 0: one per hardware thread; settings: a FrameSettings (its width and height are replaced)")
        .def("render", &PyRenderer::render, py::arg("scene"), py::arg("camera"),
             "Renders a frame (the GIL is released meanwhile); raises ValueError for a bad camera")
        .def("set_ao", &PyRenderer::setAo, py::arg("ao"))
        .def("resize", &PyRenderer::resize, py::arg("width"), py::arg("height"))
        .def_property_readonly("settings", &PyRenderer::settings)
        .def_property_readonly("ao_radius", &PyRenderer::aoRadius);
}

}  // namespace obscura::python
