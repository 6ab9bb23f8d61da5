#include "obscura/reference_ao.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>

#include "core/hash.h"
#include "obscura/frame_renderer.h"

#ifdef OBSCURA_HAVE_EMBREE
#include <embree3/rtcore.h>
#endif

namespace obscura {
namespace {

#ifdef OBSCURA_HAVE_EMBREE  // the tracer's helpers (without Embree it only says it is unavailable)
using detail::hash32;

float unit(uint32_t h) { return float(h >> 8) * (1.0f / 16777216.0f); }

void basis(const glm::vec3& n, glm::vec3* t, glm::vec3* b) {
    // Duff et al. 2017, "Building an Orthonormal Basis, Revisited".
    const float sign = n.z >= 0.0f ? 1.0f : -1.0f;
    const float a = -1.0f / (sign + n.z);
    const float c = n.x * n.y * a;
    *t = glm::vec3(1.0f + sign * n.x * n.x * a, sign * c, -sign * n.x);
    *b = glm::vec3(c, sign + n.y * n.y * a, -n.y);
}
#endif

}  // namespace

struct ReferenceAoTracer::Impl {
    std::vector<glm::vec3> triNormals;  // per global triangle, world space (unnormalized face normal)
#ifdef OBSCURA_HAVE_EMBREE
    RTCDevice device = nullptr;
    RTCScene scene = nullptr;
    ~Impl() {
        if (scene) rtcReleaseScene(scene);
        if (device) rtcReleaseDevice(device);
    }
#endif
};

bool referenceAoAvailable() {
#ifdef OBSCURA_HAVE_EMBREE
    return true;
#else
    return false;
#endif
}

ReferenceAoTracer::ReferenceAoTracer() : mImpl(std::make_unique<Impl>()) {}
ReferenceAoTracer::~ReferenceAoTracer() = default;

Status ReferenceAoTracer::build(const Scene& scene) {
#ifndef OBSCURA_HAVE_EMBREE
    (void)scene;
    return Status::error(StatusCode::kUnsupported, "reference AO needs Embree 3 (libembree-dev), which this build lacks");
#else
    Impl& m = *mImpl;
    m.device = rtcNewDevice("threads=1");  // the caller's scheduler provides parallelism
    if (!m.device) return Status::error(StatusCode::kUnsupported, "Embree: cannot create a device");
    m.scene = rtcNewScene(m.device);
    rtcSetSceneBuildQuality(m.scene, RTC_BUILD_QUALITY_HIGH);
    m.triNormals.clear();
    for (const Instance& inst : scene.instances) {
        if (inst.mesh >= scene.meshes.size()) continue;
        const Mesh& mesh = scene.meshes[inst.mesh];
        RTCGeometry g = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
        auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                              3 * sizeof(float), mesh.numVertices()));
        for (uint32_t i = 0; i < mesh.numVertices(); ++i) {
            const glm::vec4 p = inst.world * glm::vec4(mesh.positions[3 * i], mesh.positions[3 * i + 1], mesh.positions[3 * i + 2], 1.0f);
            v[3 * i] = p.x; v[3 * i + 1] = p.y; v[3 * i + 2] = p.z;
        }
        auto* idx = static_cast<uint32_t*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                                                   3 * sizeof(uint32_t), mesh.numTriangles()));
        std::copy(mesh.indices.begin(), mesh.indices.begin() + ptrdiff_t(mesh.numTriangles()) * 3, idx);
        for (uint32_t t = 0; t < mesh.numTriangles(); ++t) {
            const uint32_t a = idx[3 * t], b = idx[3 * t + 1], c = idx[3 * t + 2];
            const glm::vec3 pa(v[3 * a], v[3 * a + 1], v[3 * a + 2]), pb(v[3 * b], v[3 * b + 1], v[3 * b + 2]),
                pc(v[3 * c], v[3 * c + 1], v[3 * c + 2]);
            m.triNormals.push_back(glm::cross(pb - pa, pc - pa));
        }
        rtcCommitGeometry(g);
        rtcAttachGeometry(m.scene, g);
        rtcReleaseGeometry(g);
    }
    rtcCommitScene(m.scene);
    return Status::success();
#endif
}

glm::vec3 ReferenceAoTracer::faceNormal(uint32_t primId, const glm::vec3& towards) const {
    if (primId >= mImpl->triNormals.size()) return glm::vec3(0, 0, 1);
    glm::vec3 n = mImpl->triNormals[primId];
    const float len = glm::length(n);
    n = len > 0.0f ? n / len : glm::vec3(0, 0, 1);
    return glm::dot(n, towards) < 0.0f ? -n : n;
}

float ReferenceAoTracer::ambientOcclusion(const glm::vec3& p, const glm::vec3& n, const ReferenceAoSettings& s,
                                          uint32_t pixel) const {
#ifndef OBSCURA_HAVE_EMBREE
    (void)p; (void)n; (void)s; (void)pixel;
    return 1.0f;
#else
    const int side = std::max(1, int(std::ceil(std::sqrt(double(std::max(s.rays, 1))))));
    glm::vec3 t, b;
    basis(n, &t, &b);
    // Offset the origin off the surface, relative to its distance from the origin (float precision).
    const float eps = 1e-4f * std::max(1.0f, std::max(std::fabs(p.x), std::max(std::fabs(p.y), std::fabs(p.z))));
    const glm::vec3 o = p + n * eps;
    const float tfar = std::isfinite(s.radius) ? s.radius : std::numeric_limits<float>::infinity();
    const uint32_t h = hash32(pixel * 0x9E3779B9u ^ hash32(s.seed));
    const float jx = unit(h), jy = unit(hash32(h));  // one Cranley-Patterson shift per pixel
    int open = 0;
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    for (int i = 0; i < side; ++i)
        for (int j = 0; j < side; ++j) {
            float u = (float(i) + 0.5f) / float(side) + jx, v = (float(j) + 0.5f) / float(side) + jy;
            u -= std::floor(u);
            v -= std::floor(v);
            // Cosine-weighted hemisphere (Malley): uniform disc point lifted onto the hemisphere.
            const float r = std::sqrt(u), phi = 6.28318530718f * v;
            const float x = r * std::cos(phi), y = r * std::sin(phi), z = std::sqrt(std::max(0.0f, 1.0f - u));
            const glm::vec3 d = t * x + b * y + n * z;
            RTCRay ray;
            ray.org_x = o.x; ray.org_y = o.y; ray.org_z = o.z;
            ray.dir_x = d.x; ray.dir_y = d.y; ray.dir_z = d.z;
            ray.tnear = 0.0f;
            ray.tfar = tfar;
            ray.mask = 0xFFFFFFFFu;
            ray.flags = 0;
            ray.time = 0.0f;
            rtcOccluded1(mImpl->scene, &ctx, &ray);
            if (ray.tfar >= 0.0f) ++open;  // Embree sets tfar to -inf when occluded
        }
    return float(open) / float(side * side);
#endif
}

Status ReferenceAoTracer::renderImage(const GBufferConstView& gb, const Camera& camera, const ReferenceAoSettings& s,
                                      float* out, Scheduler& scheduler) const {
    if (!referenceAoAvailable())
        return Status::error(StatusCode::kUnsupported, "reference AO needs Embree 3 (libembree-dev), which this build lacks");
    struct Job {
        const ReferenceAoTracer* self;
        const GBufferConstView* gb;
        const ReferenceAoSettings* s;
        float* out;
        glm::mat4 worldFromView;
        float invFx, invFy;
        glm::vec2 shift;
        glm::vec3 eye;
        bool orthographic;
        glm::vec3 backward;  // towards the camera, for parallel rays
    };
    const glm::mat4 view = viewMatrix(camera), proj = projectionMatrix(camera, gb.width, gb.height);
    Job job{this,         &gb, &s, out, glm::inverse(view), 1.0f / proj[0][0], 1.0f / proj[1][1], camera.principalShift, camera.eye,
            camera.orthographic, glm::normalize(camera.eye - camera.target)};
    scheduler.parallelFor(
        uint32_t(gb.height),
        [](void* ctx, uint32_t y) {
            const Job& j = *static_cast<const Job*>(ctx);
            const GBufferConstView& g = *j.gb;
            for (int x = 0; x < g.width; ++x) {
                const size_t i = size_t(y) * size_t(g.stride) + size_t(x);
                float& o = j.out[size_t(y) * size_t(g.width) + size_t(x)];
                if (g.primId[i] == kNoPrimitive || !(g.depth[i] > 0.0f)) {
                    o = 1.0f;
                    continue;
                }
                // Relative to where the view axis meets the image (a lens shift).
                const float ndcX = 2.0f * (float(x) + 0.5f) / float(g.width) - 1.0f - j.shift.x;
                const float ndcY = 1.0f - 2.0f * (float(y) + 0.5f) / float(g.height) - j.shift.y;
                const float d = g.depth[i], scale = j.orthographic ? 1.0f : d;
                const glm::vec4 pv(ndcX * scale * j.invFx, ndcY * scale * j.invFy, -d, 1.0f);
                const glm::vec3 p(j.worldFromView * pv);
                const glm::vec3 n = j.self->faceNormal(g.primId[i], j.orthographic ? j.backward : j.eye - p);
                o = j.self->ambientOcclusion(p, n, *j.s, uint32_t(y) * uint32_t(g.width) + uint32_t(x));
            }
        },
        &job);
    return Status::success();
}

}  // namespace obscura
