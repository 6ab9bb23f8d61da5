#include "outputs.h"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "obscura/edge_coverage.h"
#include "obscura/image_io.h"

namespace obscura::cli {

using Json = nlohmann::json;

OutputFile imageOutput(const std::string& path, const FrameRenderer& renderer) {
    OutputFile f;
    f.path = path;
    f.width = renderer.settings().width;
    f.height = renderer.settings().height;
    f.channels = 4;
    f.rgba = renderer.image();
    f.opaque = true;
    return f;
}

bool isIdAov(const std::string& aov) {
    for (const char* n : {"instance", "semantic", "mesh", "material", "node", "primitive"})
        if (aov == n) return true;
    return false;
}

OutputFile aovOutput(const std::string& aov, const std::string& path, const FrameRenderer& renderer, const PlaneView* referenceAo,
                     const IdSource* idSource) {
    const GBufferConstView gb = renderer.gbuffer().view();
    OutputFile f;
    f.path = path;
    f.width = gb.width;
    f.height = gb.height;
    const size_t n = size_t(gb.width) * size_t(gb.height);
    if (isIdAov(aov)) {
        f.channels = 1;
        f.ids.assign(n, kNoId);
        const Scene* scene = idSource ? idSource->scene : nullptr;
        const InstanceIds instances = scene ? InstanceIds(*scene) : InstanceIds(Scene{});
        const std::vector<GltfInstanceInfo>* info = idSource ? idSource->instances : nullptr;
        uint32_t last = kNoId;
        for (int y = 0; y < gb.height; ++y)
            for (int x = 0; x < gb.width; ++x) {
                const uint32_t prim = gb.primId[size_t(y) * size_t(gb.stride) + size_t(x)];
                uint32_t& out = f.ids[size_t(y) * size_t(gb.width) + size_t(x)];
                if (aov == "primitive") {
                    out = prim;
                    continue;
                }
                const uint32_t i = instances.instanceOf(prim, last);
                if (i == kNoId || !scene) continue;
                last = i;
                const bool known = info && i < info->size();
                if (aov == "instance") out = i;
                else if (aov == "mesh") out = scene->instances[i].mesh;
                else if (aov == "material") out = scene->instances[i].material;
                else if (aov == "node") out = known ? uint32_t((*info)[i].node) : kNoId;
                else if (aov == "semantic") out = known && (*info)[i].semanticId >= 0 ? uint32_t((*info)[i].semanticId) : kNoId;
            }
        return f;
    }
    if (aov == "albedo") {
        f.channels = 4;
        for (int y = 0; y < gb.height; ++y)
            f.rgba.insert(f.rgba.end(), gb.albedo + size_t(y) * size_t(gb.stride), gb.albedo + size_t(y) * size_t(gb.stride) + size_t(gb.width));
        return f;
    }
    if (aov == "normal") {
        f.channels = 3;
        f.values.resize(n * 3);
        for (int y = 0; y < gb.height; ++y)
            for (int x = 0; x < gb.width; ++x) {
                const size_t gi = size_t(y) * size_t(gb.stride) + size_t(x), o = size_t(y) * size_t(gb.width) + size_t(x);
                const glm::vec3 v = gb.primId[gi] == kNoPrimitive ? glm::vec3(0.0f) : decodeOctahedral(gb.normal[gi]);
                f.values[3 * o] = v.x;
                f.values[3 * o + 1] = v.y;
                f.values[3 * o + 2] = v.z;
            }
        return f;
    }
    if (aov == "coverage") {  // the share of each pixel's samples that its neighbours' surfaces take
        f.channels = 1;
        f.values.assign(n, 0.0f);
        const bool antialiased = gb.coverage && renderer.settings().antialias;
        for (int y = 0; antialiased && y < gb.height; ++y)
            for (int x = 0; x < gb.width; ++x) {
                const uint32_t word = gb.coverage[size_t(y) * size_t(gb.stride) + size_t(x)];
                int others = 0;
                for (int k = 0; k < kCoverageEntries; ++k) others += coverageSamples(word, k);
                f.values[size_t(y) * size_t(gb.width) + size_t(x)] = float(others) / float(kCoverageSamples);
            }
        return f;
    }
    PlaneView p{gb.depth, gb.width, gb.height, gb.stride};
    if (aov != "depth") p = aov == "ao" ? renderer.ao().ao() : aov == "ao-raw" ? renderer.ao().aoRaw() : renderer.ao().aoHalf();
    if (aov == "ao" && referenceAo) p = *referenceAo;
    f.width = p.width;
    f.height = p.height;
    f.channels = 1;
    f.values.resize(size_t(p.width) * size_t(p.height));
    for (int y = 0; y < p.height; ++y)
        std::copy(p.data + size_t(y) * size_t(p.stride), p.data + size_t(y) * size_t(p.stride) + size_t(p.width),
                  f.values.begin() + ptrdiff_t(size_t(y) * size_t(p.width)));
    return f;
}

OutputFile idsOutput(const std::string& path, const IdSource& ids) {
    Json instances = Json::array();
    const size_t count = ids.scene ? ids.scene->instances.size() : 0;
    for (size_t i = 0; i < count; ++i) {
        const Instance& inst = ids.scene->instances[i];
        Json j{{"instance", i}, {"mesh", inst.mesh}, {"material", inst.material}};
        if (ids.instances && i < ids.instances->size()) {
            const GltfInstanceInfo& g = (*ids.instances)[i];
            j["node"] = g.node;
            j["node_name"] = g.nodeName;
            j["mesh_name"] = g.meshName;
            j["semantic_id"] = g.semanticId;  // -1: none (the pass's background value there)
        }
        instances.push_back(j);
    }
    OutputFile f;
    f.path = path;
    f.text = Json{{"background", kNoId},
                  {"passes", "32-bit unsigned EXR, one channel: instance (index into instances), mesh, material, node "
                             "(glTF node index), semantic (extras.semantic_id), primitive (triangle in draw order)"},
                  {"instances", instances}}
                 .dump(2) +
             "\n";
    return f;
}

std::string aovPath(const std::string& imagePath, const std::string& aov) {
    const std::filesystem::path base(imagePath);
    return (base.parent_path() / base.stem()).string() + "." + aov + (aov == "albedo" ? ".png" : aov == "ids" ? ".json" : ".exr");
}

// The view's camera as the Python package's Frame.camera_info gives it: size,
// intrinsics K in pixels, world-to-camera in OpenGL and OpenCV axes, near, far.
OutputFile cameraOutput(const std::string& path, const Camera& camera, int width, int height) {
    const glm::mat4 V = viewMatrix(camera), P = projectionMatrix(camera, width, height);
    const double fx = double(P[0][0]) * width / 2.0, fy = double(P[1][1]) * height / 2.0;
    const double cx = (1.0 - double(P[2][0])) * width / 2.0, cy = (1.0 + double(P[2][1])) * height / 2.0;
    auto rows = [](const glm::mat4& m, bool opencv) {
        Json out = Json::array();
        for (int r = 0; r < 4; ++r) {
            const double flip = opencv && (r == 1 || r == 2) ? -1.0 : 1.0;
            out.push_back({flip * m[0][r], flip * m[1][r], flip * m[2][r], flip * m[3][r]});
        }
        return out;
    };
    OutputFile f;
    f.path = path;
    Json j{{"width", width}, {"height", height}};
    if (camera.orthographic) {
        // Parallel rays: pixel (u, v) = (cx + sx x, cy - sy y) for camera-space (x, y) (OpenGL axes).
        j["projection"] = "orthographic";
        j["ortho_half_height"] = camera.orthoHalfHeight;
        j["pixels_per_unit"] = {fx, fy};
        j["principal_point"] = {(1.0 + double(P[3][0])) * width / 2.0, (1.0 - double(P[3][1])) * height / 2.0};
    } else {
        j["projection"] = "perspective";
        j["K"] = {{fx, 0.0, cx}, {0.0, fy, cy}, {0.0, 0.0, 1.0}};
        j["fov_y_degrees"] = camera.fovYDegrees;
    }
    j["world_to_camera_opengl"] = rows(V, false);
    j["world_to_camera_opencv"] = rows(V, true);
    j["near"] = camera.nearPlane;
    j["far"] = camera.farPlane;
    j["depth"] = "view-space z, world units; 0 = background";
    f.text = j.dump(2) + "\n";
    return f;
}

Status writeOutput(const OutputFile& f) {
    if (!f.text.empty()) {
        // Through a temporary file and a rename, as the images: never half a file.
        const std::string tmp = f.path + ".tmp";
        {
            std::ofstream out(tmp, std::ios::binary);
            out << f.text;
            if (!out) return Status::error(StatusCode::kIoError, f.path + ": cannot write");
        }
        std::error_code ec;
        std::filesystem::rename(tmp, f.path, ec);
        if (ec) return Status::error(StatusCode::kIoError, f.path + ": " + ec.message());
        return Status::success();
    }
    if (!f.rgba.empty()) return writeRgba8(f.path, f.width, f.height, f.rgba.data(), f.width, f.opaque);
    if (!f.ids.empty()) return writeUint32(f.path, f.width, f.height, f.ids.data());
    return writeFloat(f.path, f.width, f.height, f.channels, f.values.data());
}

}  // namespace obscura::cli
