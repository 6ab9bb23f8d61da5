#include "obscura/frame_renderer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "core/api_guard.h"
#include "core/parallel.h"
#include "core/portable_math.h"
#include "core/timing.h"
#include "mesh_levels.h"
#include "obscura/color.h"
#include "obscura/detail/large_alloc.h"

namespace obscura {
namespace {

uint32_t packAlbedo(const glm::vec4& linear) {
    uint32_t out = 0;
    for (int c = 0; c < 3; ++c)
        out |= uint32_t(std::lround(linearToSrgb(linear[c]) * 255.0f)) << (8 * c);
    return out | (uint32_t(std::lround(std::clamp(linear.a, 0.0f, 1.0f) * 255.0f)) << 24);
}

// The centre of the mesh's bounding box (object space).
glm::vec3 meshCentre(const Mesh& mesh) {
    if (mesh.positions.empty()) return glm::vec3(0.0f);
    glm::vec3 lo(mesh.positions[0], mesh.positions[1], mesh.positions[2]), hi = lo;
    for (size_t i = 0; i + 2 < mesh.positions.size(); i += 3) {
        const glm::vec3 p(mesh.positions[i], mesh.positions[i + 1], mesh.positions[i + 2]);
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    return 0.5f * (lo + hi);
}

// What the surface shading applies to the triangle range [first, first + count) of
// a draw with `material`, if anything (unlit or emissive).
std::optional<SurfaceShading> surfaceShadingOf(const Material& material, const DrawCall& d, uint32_t first, uint32_t count) {
    if (!material.unlit && material.emissive == glm::vec3(0.0f)) return std::nullopt;
    return SurfaceShading{first, first + count, material.unlit, material.emissive, d.emissiveTexture != nullptr};
}

// The metallic-roughness factors the composite gives that range, if it is shaded so.
std::optional<SurfaceMaterial> surfaceMaterialOf(const Material& material, const DrawCall& d, uint32_t first, uint32_t count) {
    if (!material.metallicRoughness || material.unlit || count == 0) return std::nullopt;
    return SurfaceMaterial{first, first + count, material.metallic, material.roughness, d.metallicRoughnessTexture != nullptr};
}

PunctualLight viewLight(const Light& l, const glm::mat4& view) {
    PunctualLight v;
    v.type = l.type == Light::Type::kDirectional ? PunctualLight::Type::kDirectional
             : l.type == Light::Type::kPoint     ? PunctualLight::Type::kPoint
                                                 : PunctualLight::Type::kSpot;
    v.color = l.color;
    v.intensity = l.intensity;
    v.range = l.range;
    v.position = glm::vec3(view * glm::vec4(l.position, 1.0f));
    v.direction = glm::normalize(glm::mat3(view) * l.direction);
    v.cosInner = portable::cos(l.innerConeAngle);
    v.cosOuter = portable::cos(l.outerConeAngle);
    return v;
}

}  // namespace

const char* cameraProblem(const Camera& c) {
    auto finite = [](const glm::vec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); };
    if (!finite(c.eye) || !finite(c.target) || !finite(c.up)) return "Camera: eye, target and up must be finite";
    // Relative to the coordinates' magnitude: glm::lookAt normalizes the view
    // direction and the cross product with up, which must not vanish in float.
    // The tests in double, so that coordinates beyond 1e19 (whose squares
    // overflow a float) get the message about their size below.
    const glm::dvec3 eye(c.eye), target(c.target), up(c.up), dir = target - eye;
    const double scale = std::max({1.0, glm::length(eye), glm::length(target)});
    if (!(glm::length(dir) > 1e-6 * scale)) return "Camera: eye and target are the same point (no view direction)";
    const double upLength = glm::length(up);
    if (!(upLength > 0.0) || !(glm::length(glm::cross(dir / glm::length(dir), up / upLength)) > 1e-6))
        return "Camera: up is zero or parallel to the view direction (target - eye)";
    if (!(c.nearPlane > 0.0f) || !(c.farPlane > c.nearPlane)) return "Camera: needs 0 < nearPlane < farPlane";
    if (!(c.fovYDegrees > 0.0f) || !(c.fovYDegrees < 180.0f)) return "Camera: needs 0 < fovYDegrees < 180";
    if (c.orthographic && !(c.orthoHalfHeight > 0.0f && c.orthoHalfHeight < 1e30f))
        return "Camera: an orthographic camera needs 0 < orthoHalfHeight < 1e30";
    if (!(std::fabs(c.principalShift.x) <= 16.0f) || !(std::fabs(c.principalShift.y) <= 16.0f))
        return "Camera: principalShift must be finite and within 16 (normalized device units)";
    const glm::mat4 view = viewMatrix(c);
    for (int i = 0; i < 4; ++i)
        if (!finite(glm::vec3(view[i])) || !std::isfinite(view[i][3]))
            return "Camera: eye or target too far out for a float view matrix (beyond ~1e19)";
    return nullptr;
}

glm::mat4 viewMatrix(const Camera& camera) { return glm::lookAt(camera.eye, camera.target, camera.up); }

glm::mat4 projectionMatrix(const Camera& camera, int width, int height) {
    if (camera.orthographic) {
        const float h = camera.orthoHalfHeight, w = h * float(width) / float(height);
        glm::mat4 p = glm::ortho(-w, w, -h, h, camera.nearPlane, camera.farPlane);
        // x_ndc = P00 x + P30: the shift moves the image by itself.
        p[3][0] = camera.principalShift.x;
        p[3][1] = camera.principalShift.y;
        return p;
    }
    // glm::perspective's matrix, with the tangent from portable::tan rather than libm's.
    const float aspect = float(width) / float(height), n = camera.nearPlane, f = camera.farPlane;
    const float tanHalfFov = portable::tan(glm::radians(camera.fovYDegrees) / 2.0f);
    glm::mat4 p(0.0f);
    p[0][0] = 1.0f / (aspect * tanHalfFov);
    p[1][1] = 1.0f / tanHalfFov;
    p[2][2] = -(f + n) / (f - n);
    p[2][3] = -1.0f;
    p[3][2] = -(2.0f * f * n) / (f - n);
    // x_ndc = P00 x / -z - P20: a shift s moves the image by s.
    p[2][0] = -camera.principalShift.x;
    p[2][1] = -camera.principalShift.y;
    return p;
}


struct FrameRenderer::Impl {
    explicit Impl(const FrameSettings& settings)
        : mSettings(settings), mRasterizer(RasterSettings{settings.simd}), mAo(settings.simd) {}

    Status setScene(const Scene& scene);
    Status updateMesh(uint32_t mesh);
    Status resize(int width, int height);
    Status setAoSettings(const AoSettings& ao);
    Status render(const Camera& camera, Scheduler& scheduler, FrameTimings* timings);
    Status renderDraws(const Camera& camera, const Instance* draws, uint32_t numDraws, Scheduler& scheduler,
                       FrameTimings* timings, const RgbaTarget* target);
    Status buildDraws(const Instance* draws, uint32_t numDraws, uint32_t* rejected);
    DrawCall drawOf(const Instance& inst, const Mesh& mesh, const Material& material) const;
    //! Lights the frame's G-buffer with `ao` (null: none) into `image`: composite, surface shading,
    //! the edge resolve and the blended layers.
    Status composeImage(const GBufferView& gbuffer, const RasterFrame& frame, const Camera& camera, const float* ao, int aoStride,
                        uint32_t* image, int imageStride, Scheduler& scheduler, FrameTimings& t);
    Status composeWithAo(const PlaneView& ao, Scheduler& scheduler);
    //! Rasterizes, shades and blends the frame's alpha-blended draws over `image`, farthest first.
    Status blendLayers(const RasterFrame& opaque, const CompositeSettings& lighting, uint32_t* image, int imageStride,
                       Scheduler& scheduler);
    //! Points each draw at the coarsest level of its mesh that lodPixelError allows.
    void chooseLevels(const Camera& camera, const glm::mat4& projection, Scheduler& scheduler);
    float aoRadius() const { return resolveAoRadius(mSettings.ao, mSceneRadius); }

    FrameSettings mSettings;
    Rasterizer mRasterizer;
    AoPipeline mAo;
    EdgeResolver mEdgeResolver;
    GBuffer mGBuffer;
    std::vector<uint32_t> mImage;
    const Scene* mScene = nullptr;
    float mSceneRadius = 0.0f;  // bounding radius of the uploaded scene
    std::vector<DrawCall> mDraws;
    std::vector<std::vector<TriangleCluster>> mClusters;  // per scene mesh, built by setScene
    std::vector<detail::MeshLevels> mLevels;  // per scene mesh, built on first use (lodPixelError > 0)
    std::vector<uint8_t> mLevelsBuilt;
    std::vector<uint32_t> mDrawMesh;          // per draw of mDraws, its scene mesh
    std::vector<uint32_t> mLevelsToBuild;
    std::vector<TextureView> mTextureViews;  // one per scene texture; DrawCalls point into it
    std::vector<SurfaceShading> mSurfaces;   // the frame's unlit and emissive draws, by primitive range
    std::vector<PunctualLight> mViewLights;  // the scene's lights in the frame's view space
    std::vector<SurfaceMaterial> mSurfaceMaterials;  // the frame's metallic-roughness draws, by primitive range
    uint32_t mLastRejectedDraws = 0;
    bool mMaterialOcclusion = false;  // a draw has an occlusion texture
    bool mMaterialTexels = false;     // a draw has an emissive or a metallic-roughness texture
    // An alpha-blended draw, drawn after the opaque ones into a G-buffer of its own.
    struct BlendLayer {
        DrawCall draw;
        std::optional<SurfaceShading> surface;
        std::optional<SurfaceMaterial> material;
        glm::vec3 centre{0.0f};  // of its mesh's box, object space: the sort key's point
        float viewDepth = 0.0f;  // sorted by, farthest first; a stable sort keeps the draws' order on ties
    };
    std::vector<BlendLayer> mLayers;
    std::vector<glm::vec3> mMeshCentres;  // per scene mesh, its box's centre (blended draws' sort key), built by updateMesh
    GBuffer mLayerGBuffer;
    std::vector<uint32_t> mLayerImage;
    // The last frame's view of mGBuffer, matrices and camera: what composeWithAo lights again.
    GBufferView mLastView;
    RasterFrame mLastFrame;
    Camera mLastCamera;
    bool mHaveFrame = false;
};

Status FrameRenderer::Impl::setScene(const Scene& scene) {
    mScene = &scene;
    mHaveFrame = false;
    const float sceneRadius = scene.bounds().radius;  // one pass over the vertices, at upload
    mSceneRadius = sceneRadius;
    mDraws.reserve(scene.instances.size());
    mTextureViews.assign(scene.textures.size(), TextureView{});
    for (size_t i = 0; i < scene.textures.size(); ++i) {
        const Texture& t = scene.textures[i];
        TextureView& v = mTextureViews[i];
        v.texels = t.texels.data();
        v.numLevels = int(std::min<size_t>(t.levelWidth.size(), TextureView::kMaxLevels));
        for (int l = 0; l < v.numLevels; ++l) {
            v.levelWidth[l] = t.levelWidth[size_t(l)];
            v.levelHeight[l] = t.levelHeight[size_t(l)];
            v.levelOffset[l] = t.levelOffset[size_t(l)];
        }
        v.wrapS = t.wrapS;
        v.wrapT = t.wrapT;
        v.magNearest = t.magNearest;
        v.minNearest = t.minNearest;
        v.mipmapped = t.mipmapped;
        v.linear = t.linear;
    }
    mClusters.assign(scene.meshes.size(), {});
    mMeshCentres.assign(scene.meshes.size(), glm::vec3(0.0f));
    mLevels.assign(scene.meshes.size(), {});
    mLevelsBuilt.assign(scene.meshes.size(), 0);
    for (uint32_t i = 0; i < scene.meshes.size(); ++i) (void)updateMesh(i);
    uint32_t rejected = 0;
    if (Status s = buildDraws(scene.instances.data(), uint32_t(scene.instances.size()), &rejected); !s.ok()) return s;
    if (rejected) return Status::error(StatusCode::kBadInput, std::to_string(rejected) + " instance(s) name a missing mesh");
    return Status::success();
}

Status FrameRenderer::Impl::updateMesh(uint32_t meshIndex) {
    if (!mScene) return Status::error(StatusCode::kInvalidArgument, "no scene: call setScene first");
    if (meshIndex >= mScene->meshes.size())
        return Status::error(StatusCode::kInvalidArgument, "updateMesh: mesh " + std::to_string(meshIndex) + " is not in the scene");
    if (mClusters.size() < mScene->meshes.size()) mClusters.resize(mScene->meshes.size());
    if (mMeshCentres.size() < mScene->meshes.size()) mMeshCentres.resize(mScene->meshes.size());
    if (mLevelsBuilt.size() < mScene->meshes.size()) {
        mLevels.resize(mScene->meshes.size());
        mLevelsBuilt.resize(mScene->meshes.size(), 0);
    }
    mLevelsBuilt[meshIndex] = 0;
    const Mesh& mesh = mScene->meshes[meshIndex];
    mMeshCentres[meshIndex] = meshCentre(mesh);
    mClusters[meshIndex] = mSettings.clusterCulling ? buildTriangleClusters(mesh.positions.data(), mesh.numVertices(), mesh.indices.data(),
                                                                           uint32_t(mesh.indices.size()))
                                                    : std::vector<TriangleCluster>{};
    return Status::success();
}

Status FrameRenderer::Impl::buildDraws(const Instance* draws, uint32_t numDraws, uint32_t* rejected) {
    mDraws.clear();
    mDrawMesh.clear();
    mSurfaces.clear();
    mSurfaceMaterials.clear();
    mLayers.clear();
    mMaterialOcclusion = false;
    mMaterialTexels = false;
    *rejected = 0;
    uint32_t firstPrim = 0;  // the rasterizer's primitive ids: draws in order, triangles in order
    if (!mScene) return Status::error(StatusCode::kInvalidArgument, "no scene: call setScene first");
    const Scene& scene = *mScene;
    for (uint32_t i = 0; i < numDraws; ++i) {
        const Instance& inst = draws[i];
        if (inst.mesh >= scene.meshes.size()) {
            ++*rejected;
            continue;
        }
        const Mesh& mesh = scene.meshes[inst.mesh];
        const Material material = inst.material < scene.materials.size() ? scene.materials[inst.material] : Material{};
        const uint32_t numTriangles = uint32_t(mesh.indices.size() / 3);
        DrawCall d = drawOf(inst, mesh, material);
        if (material.alphaBlend) {
            // Drawn after the opaque pass as a layer of its own (primitive ids from 0);
            // in the opaque pass an empty draw keeps the ids of the draws after it.
            BlendLayer layer;
            layer.draw = d;
            layer.draw.alphaToAlbedo = true;
            layer.surface = surfaceShadingOf(material, d, 0, numTriangles);
            layer.material = surfaceMaterialOf(material, d, 0, numTriangles);
            layer.centre = inst.mesh < mMeshCentres.size() ? mMeshCentres[inst.mesh] : meshCentre(mesh);  // a mesh added since setScene
            mLayers.push_back(layer);
            d = DrawCall{};
            d.positions = mesh.positions.data();
            d.indices = mesh.indices.data();
            d.idCount = numTriangles;
        } else {
            mMaterialTexels = mMaterialTexels || d.emissiveTexture || d.metallicRoughnessTexture;
            mMaterialOcclusion = mMaterialOcclusion || d.occlusionTexture;
            if (const auto surface = surfaceShadingOf(material, d, firstPrim, numTriangles)) mSurfaces.push_back(*surface);
            if (const auto pbr = surfaceMaterialOf(material, d, firstPrim, numTriangles)) mSurfaceMaterials.push_back(*pbr);
        }
        firstPrim += numTriangles;
        mDraws.push_back(d);
        mDrawMesh.push_back(inst.mesh);
    }
    return Status::success();
}

DrawCall FrameRenderer::Impl::drawOf(const Instance& inst, const Mesh& mesh, const Material& material) const {
    DrawCall d;
    d.positions = mesh.positions.data();
    d.normals = mesh.normals.empty() ? nullptr : mesh.normals.data();
    d.indices = mesh.indices.data();
    d.numVertices = mesh.numVertices();
    d.numIndices = uint32_t(mesh.indices.size());
    d.idCount = d.numIndices / 3;
    d.world = inst.world;
    d.cull = material.doubleSided ? CullMode::kNone : CullMode::kBack;
    d.albedo = packAlbedo(material.baseColor);
    d.alphaCutoff = material.alphaCutoff;
    // A material's texture with the mesh's coordinates for it, or none.
    const size_t numVertices = mesh.numVertices();
    auto texture = [&](int index, const std::vector<float>& uv) -> const TextureView* {
        return index >= 0 && size_t(index) < mTextureViews.size() && uv.size() == numVertices * 2 ? &mTextureViews[size_t(index)] : nullptr;
    };
    if ((d.emissiveTexture = texture(material.emissiveTexture, mesh.emissiveTexcoords))) d.emissiveTexcoords = mesh.emissiveTexcoords.data();
    if ((d.metallicRoughnessTexture = texture(material.metallicRoughnessTexture, mesh.metallicRoughnessTexcoords)))
        d.metallicRoughnessTexcoords = mesh.metallicRoughnessTexcoords.data();
    if ((d.baseColorTexture = texture(material.baseColorTexture, mesh.texcoords))) d.texcoords = mesh.texcoords.data();
    if (mesh.colors.size() == numVertices * 4) d.colors = mesh.colors.data();
    if (mesh.tangents.size() == numVertices * 4 && (d.normalTexture = texture(material.normalTexture, mesh.normalTexcoords))) {
        d.normalTexcoords = mesh.normalTexcoords.data();
        d.tangents = mesh.tangents.data();
        d.normalScale = material.normalScale;
    }
    if ((d.occlusionTexture = texture(material.occlusionTexture, mesh.occlusionTexcoords))) {
        d.occlusionTexcoords = mesh.occlusionTexcoords.data();
        d.occlusionStrength = material.occlusionStrength;
    }
    if (inst.mesh < mClusters.size() && !mClusters[inst.mesh].empty()) {
        d.clusters = mClusters[inst.mesh].data();
        d.numClusters = uint32_t(mClusters[inst.mesh].size());
    }
    return d;
}

void FrameRenderer::Impl::chooseLevels(const Camera& camera, const glm::mat4& projection, Scheduler& scheduler) {
    // The levels of meshes drawn for the first time, a mesh per task.
    mLevelsToBuild.clear();
    for (const uint32_t m : mDrawMesh)
        if (!mLevelsBuilt[m]) {
            mLevelsBuilt[m] = 1;
            mLevelsToBuild.push_back(m);
        }
    if (!mLevelsToBuild.empty()) {
        try {
            detail::parallelForRethrow(scheduler, uint32_t(mLevelsToBuild.size()), [&](uint32_t i) {
                const uint32_t m = mLevelsToBuild[i];
                mLevels[m] = detail::buildMeshLevels(mScene->meshes[m], mClusters[m], mSettings.clusterCulling);
            });
        } catch (...) {
            for (const uint32_t m : mLevelsToBuild) mLevelsBuilt[m] = 0;  // built again by a later frame
            throw;
        }
    }
    const float pixelsPerUnit = projection[1][1] * 0.5f * float(mSettings.height);
    for (size_t i = 0; i < mDraws.size(); ++i) {
        if (mDraws[i].numIndices == 0) continue;  // nothing to simplify (or a blended draw's place)
        const uint32_t m = mDrawMesh[i];
        const int k = detail::chooseMeshLevel(mLevels[m], mDraws[i].world, camera, pixelsPerUnit, mSettings.lodPixelError);
        if (k < 0) continue;
        const detail::MeshLevel& level = mLevels[m].levels[size_t(k)];
        const Mesh& lm = level.mesh;
        DrawCall& d = mDraws[i];
        // The draw's streams, each only where the full mesh's was used.
        d.positions = lm.positions.data();
        if (d.normals) d.normals = lm.normals.data();
        if (d.texcoords) d.texcoords = lm.texcoords.data();
        if (d.colors) d.colors = lm.colors.data();
        if (d.normalTexcoords) d.normalTexcoords = lm.normalTexcoords.data();
        if (d.tangents) d.tangents = lm.tangents.data();
        if (d.occlusionTexcoords) d.occlusionTexcoords = lm.occlusionTexcoords.data();
        if (d.emissiveTexcoords) d.emissiveTexcoords = lm.emissiveTexcoords.data();
        if (d.metallicRoughnessTexcoords) d.metallicRoughnessTexcoords = lm.metallicRoughnessTexcoords.data();
        d.numVertices = lm.numVertices();
        d.indices = lm.indices.data();
        d.numIndices = uint32_t(lm.indices.size());
        d.triangleIds = level.triangleIds.data();
        d.clusters = level.clusters.empty() ? nullptr : level.clusters.data();
        d.numClusters = uint32_t(level.clusters.size());
    }
}

Status FrameRenderer::Impl::resize(int width, int height) {
    if (width < 1 || height < 1 || width > kMaxImageSize || height > kMaxImageSize)
        return Status::error(StatusCode::kInvalidArgument, "resize: size must be within 1..16384");
    mSettings.width = width;
    mSettings.height = height;
    return Status::success();
}


Status FrameRenderer::Impl::setAoSettings(const AoSettings& ao) {
    if (Status s = validateAoSettings(ao); !s.ok()) return s;
    mSettings.ao = ao;
    return Status::success();
}

Status FrameRenderer::Impl::render(const Camera& camera, Scheduler& scheduler, FrameTimings* timingsOut) {
    if (!mScene) return Status::error(StatusCode::kInvalidArgument, "no scene: call setScene first");
    return renderDraws(camera, mScene->instances.data(), uint32_t(mScene->instances.size()), scheduler, timingsOut, nullptr);
}

Status FrameRenderer::Impl::renderDraws(const Camera& camera, const Instance* draws, uint32_t numDraws, Scheduler& scheduler,
                                        FrameTimings* timingsOut, const RgbaTarget* target) {
    const int w = mSettings.width, h = mSettings.height;
    if (target && (!target->pixels || target->stride < w))
        return Status::error(StatusCode::kInvalidArgument, "RgbaTarget: null pixels or stride < width");
    mHaveFrame = false;  // until this frame completes: its draws replace the last one's
    uint32_t rejected = 0;
    if (Status b = buildDraws(draws, numDraws, &rejected); !b.ok()) return b;
    if (const char* problem = cameraProblem(camera)) return Status::error(StatusCode::kInvalidArgument, problem);
    const auto frameStart = std::chrono::steady_clock::now();
    FrameTimings t;
    if (mGBuffer.width() != w || mGBuffer.height() != h) mGBuffer.resize(w, h);
    if (mSettings.antialias && !mGBuffer.hasCoverage()) mGBuffer.withCoverage();
    if (mMaterialTexels && !mGBuffer.hasMaterialTexels()) mGBuffer.withMaterialTexels();
    GBufferView gbuffer = mGBuffer.view();
    if (!mSettings.antialias) gbuffer.coverage = nullptr;
    if (!mMaterialTexels) gbuffer.emissive = gbuffer.metallicRoughness = nullptr;
    if (!target) detail::resizeWithHugePages(mImage, size_t(w) * h);

    RasterFrame frame;
    frame.view = viewMatrix(camera);
    frame.projection = projectionMatrix(camera, w, h);
    if (mSettings.lodPixelError > 0.0f) chooseLevels(camera, frame.projection, scheduler);
    frame.draws = mDraws.data();
    frame.numDraws = uint32_t(mDraws.size());
    Status s = mRasterizer.render(frame, gbuffer, scheduler, &t.raster);
    if (!s.ok()) return s;
    t.vertexMs = t.raster.vertexMs;
    t.setupMs = t.raster.setupMs;
    t.rasterMs = t.raster.rasterMs;
    t.gbufferMs = detail::msSince(frameStart);

    const AoSettings& ao = mSettings.ao;
    const auto postStart = std::chrono::steady_clock::now();
    const AoCamera aoCamera{frame.projection[0][0], frame.projection[1][1], mSceneRadius, camera.principalShift.x,
                            camera.principalShift.y, &frame.view[0][0], &frame.projection[0][0], camera.orthographic};
    s = mAo.run(gbuffer, aoCamera, ao, scheduler, &t.ao);
    if (!s.ok()) return s;
    t.postfxMs = detail::msSince(postStart);

    // A pass of its own: the passes are bound by their arithmetic, not by
    // reading the planes, so fusing it into the upsample gains nothing.
    const PlaneView aoPlane = mAo.ao();
    uint32_t* const image = target ? target->pixels : mImage.data();
    const int imageStride = target ? target->stride : w;
    if (Status c = composeImage(gbuffer, frame, camera, ao.enabled ? aoPlane.data : nullptr, aoPlane.stride, image, imageStride,
                                scheduler, t);
        !c.ok())
        return c;
    mLastView = gbuffer;
    mLastFrame = frame;
    mLastCamera = camera;
    mHaveFrame = true;
    t.frameMs = detail::msSince(frameStart);
    t.rejectedDraws = rejected + t.raster.rejectedDraws;
    // Said when the count changes, not every frame: a game's per-frame log stays quiet.
    if (t.rejectedDraws != mLastRejectedDraws && t.rejectedDraws > 0 && mSettings.log.fn) {
        const std::string m = std::to_string(t.rejectedDraws) + " of " + std::to_string(numDraws) +
                              " draws rejected (missing mesh, non-finite transform or null buffers)";
        mSettings.log(LogLevel::kWarning, m.c_str());
    }
    mLastRejectedDraws = t.rejectedDraws;
    if (timingsOut) *timingsOut = t;
    return Status::success();
}

Status FrameRenderer::Impl::composeImage(const GBufferView& gbuffer, const RasterFrame& frame, const Camera& camera, const float* ao,
                                         int aoStride, uint32_t* image, int imageStride, Scheduler& scheduler, FrameTimings& t) {
    const int w = mSettings.width, h = mSettings.height;
    const auto compositeStart = std::chrono::steady_clock::now();
    CompositeSettings lighting = mSettings.composite;
    lighting.projX = frame.projection[0][0];
    lighting.projY = frame.projection[1][1];
    lighting.projShiftX = -camera.principalShift.x;
    lighting.projShiftY = -camera.principalShift.y;
    lighting.orthographic = camera.orthographic;
    lighting.materialOcclusion = mMaterialOcclusion;
    lighting.upView = glm::normalize(glm::mat3(frame.view) * glm::vec3(0.0f, 1.0f, 0.0f));
    lighting.materials = mSurfaceMaterials.data();
    lighting.numMaterials = uint32_t(mSurfaceMaterials.size());
    if (!mScene->lights.empty()) {
        mViewLights.resize(mScene->lights.size());
        for (size_t i = 0; i < mScene->lights.size(); ++i) mViewLights[i] = viewLight(mScene->lights[i], frame.view);
        lighting.lights = mViewLights.data();
        lighting.numLights = uint32_t(mViewLights.size());
    }
    composite(gbuffer, ao, aoStride, lighting, image, imageStride, scheduler, mSettings.simd);
    if (!mSettings.composite.aoOnly) applySurfaceShading(gbuffer, mSurfaces.data(), uint32_t(mSurfaces.size()), image, imageStride, scheduler);
    t.compositeMs = detail::msSince(compositeStart);
    if (gbuffer.coverage) {
        const auto resolveStart = std::chrono::steady_clock::now();
        mEdgeResolver.resolve(gbuffer.coverage, gbuffer.stride, w, h, image, imageStride, scheduler);
        t.antialiasMs = t.raster.coverageMs + detail::msSince(resolveStart);
    }
    if (!mLayers.empty() && !mSettings.composite.aoOnly) {
        const auto blendStart = std::chrono::steady_clock::now();
        if (Status b = blendLayers(frame, lighting, image, imageStride, scheduler); !b.ok()) return b;
        t.blendMs = detail::msSince(blendStart);
    }
    return Status::success();
}

Status FrameRenderer::Impl::composeWithAo(const PlaneView& ao, Scheduler& scheduler) {
    const int w = mSettings.width, h = mSettings.height;
    if (!mHaveFrame || mGBuffer.width() != w || mGBuffer.height() != h)
        return Status::error(StatusCode::kInvalidArgument, "composeWithAo: no frame of this size rendered before");
    if (!ao.data || ao.width != w || ao.height != h || ao.stride < w)
        return Status::error(StatusCode::kInvalidArgument, "composeWithAo: ao must be a width x height plane");
    detail::resizeWithHugePages(mImage, size_t(w) * h);
    FrameTimings t;
    return composeImage(mLastView, mLastFrame, mLastCamera, ao.data, ao.stride, mImage.data(), w, scheduler, t);
}

Status FrameRenderer::Impl::blendLayers(const RasterFrame& opaque, const CompositeSettings& lighting, uint32_t* image, int imageStride,
                                        Scheduler& scheduler) {
    const int w = mSettings.width, h = mSettings.height;
    for (BlendLayer& layer : mLayers) layer.viewDepth = -(opaque.view * (layer.draw.world * glm::vec4(layer.centre, 1.0f))).z;
    std::stable_sort(mLayers.begin(), mLayers.end(), [](const BlendLayer& a, const BlendLayer& b) { return a.viewDepth > b.viewDepth; });
    if (mLayerGBuffer.width() != w || mLayerGBuffer.height() != h) mLayerGBuffer.resize(w, h);
    const bool texels = std::any_of(mLayers.begin(), mLayers.end(),
                                    [](const BlendLayer& l) { return l.draw.emissiveTexture || l.draw.metallicRoughnessTexture; });
    if (texels && !mLayerGBuffer.hasMaterialTexels()) mLayerGBuffer.withMaterialTexels();
    if (mSettings.antialias && !mLayerGBuffer.hasCoverage()) mLayerGBuffer.withCoverage();
    detail::resizeWithHugePages(mLayerImage, size_t(w) * h);
    GBufferView layerView = mLayerGBuffer.view();
    if (!mSettings.antialias) layerView.coverage = nullptr;
    const GBufferConstView opaqueView = mGBuffer.view();
    for (const BlendLayer& layer : mLayers) {
        RasterFrame frame = opaque;
        frame.draws = &layer.draw;
        frame.numDraws = 1;
        if (Status s = mRasterizer.render(frame, layerView, scheduler, nullptr); !s.ok()) return s;
        CompositeSettings shading = lighting;
        shading.materials = layer.material ? &*layer.material : nullptr;
        shading.numMaterials = layer.material ? 1 : 0;
        shading.materialOcclusion = false;  // the albedo's alpha is the layer's alpha
        composite(layerView, nullptr, 0, shading, mLayerImage.data(), w, scheduler, mSettings.simd);
        if (layer.surface) applySurfaceShading(layerView, &*layer.surface, 1, mLayerImage.data(), w, scheduler);
        blendLayer(layerView, mLayerImage.data(), opaqueView.depth, image, imageStride, scheduler, layerView.coverage);
        // The layer's silhouettes, from its own edge coverage over the blended image.
        if (layerView.coverage) mEdgeResolver.resolve(layerView.coverage, layerView.stride, w, h, image, imageStride, scheduler);
    }
    return Status::success();
}

FrameRenderer::FrameRenderer(const FrameSettings& settings) : mImpl(std::make_unique<Impl>(settings)) {}
FrameRenderer::~FrameRenderer() = default;

Status FrameRenderer::setScene(const Scene& scene) {
    return detail::guardStatus("setScene", mImpl->mSettings.log, [&] { return mImpl->setScene(scene); });
}
Status FrameRenderer::updateMesh(uint32_t mesh) {
    return detail::guardStatus("updateMesh", mImpl->mSettings.log, [&] { return mImpl->updateMesh(mesh); });
}
Status FrameRenderer::resize(int width, int height) {
    return detail::guardStatus("resize", mImpl->mSettings.log, [&] { return mImpl->resize(width, height); });
}
Status FrameRenderer::setAoSettings(const AoSettings& ao) {
    return detail::guardStatus("setAoSettings", mImpl->mSettings.log, [&] { return mImpl->setAoSettings(ao); });
}
void FrameRenderer::setCompositeSettings(const CompositeSettings& composite) { mImpl->mSettings.composite = composite; }
void FrameRenderer::setAntialias(bool on) { mImpl->mSettings.antialias = on; }
void FrameRenderer::resetTemporalHistory() { mImpl->mAo.resetHistory(); }
Status FrameRenderer::render(const Camera& camera, Scheduler& scheduler, FrameTimings* timings) {
    return detail::guardStatus("render", mImpl->mSettings.log, [&] { return mImpl->render(camera, scheduler, timings); });
}
Status FrameRenderer::renderDraws(const Camera& camera, const Instance* draws, uint32_t numDraws, Scheduler& scheduler,
                                  FrameTimings* timings, const RgbaTarget* target) {
    return detail::guardStatus("renderDraws", mImpl->mSettings.log,
                               [&] { return mImpl->renderDraws(camera, draws, numDraws, scheduler, timings, target); });
}
const GBuffer& FrameRenderer::gbuffer() const { return mImpl->mGBuffer; }
const std::vector<uint32_t>& FrameRenderer::image() const { return mImpl->mImage; }
Status FrameRenderer::composeWithAo(const PlaneView& ao, Scheduler& scheduler) {
    return detail::guardStatus("composeWithAo", mImpl->mSettings.log, [&] { return mImpl->composeWithAo(ao, scheduler); });
}
const AoPipeline& FrameRenderer::ao() const { return mImpl->mAo; }
float FrameRenderer::aoRadius() const { return mImpl->aoRadius(); }
const FrameSettings& FrameRenderer::settings() const { return mImpl->mSettings; }

}  // namespace obscura
