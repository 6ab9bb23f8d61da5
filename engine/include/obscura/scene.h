#pragma once
// Scene description: meshes, materials and instances, in world units.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "obscura/texture.h"

namespace obscura {

struct Mesh {
    std::vector<float> positions;   //!< xyz per vertex
    std::vector<float> normals;     //!< xyz per vertex, or empty (flat shading)
    std::vector<float> texcoords;   //!< uv per vertex for the material's texture (transform applied), or empty
    std::vector<float> colors;      //!< linear RGBA per vertex (glTF COLOR_0), multiplying the base colour, or empty
    //! For the material's normal texture: uv per vertex (its transform applied)
    //! and tangents, xyz plus the bitangent's sign w = +-1 (glTF TANGENT), or empty.
    std::vector<float> normalTexcoords;
    std::vector<float> tangents;
    std::vector<float> occlusionTexcoords;  //!< uv per vertex for the material's occlusion texture, or empty
    std::vector<float> emissiveTexcoords;   //!< uv per vertex for the material's emissive texture, or empty
    std::vector<float> metallicRoughnessTexcoords;  //!< uv per vertex for its metallic-roughness texture, or empty
    std::vector<uint32_t> indices;  //!< three per triangle
    uint32_t numVertices() const { return uint32_t(positions.size() / 3); }
    uint32_t numTriangles() const { return uint32_t(indices.size() / 3); }
};

struct Material {
    glm::vec4 baseColor{0.8f, 0.8f, 0.8f, 1.0f};  //!< linear RGB, alpha
    bool doubleSided = false;                     //!< no culling; back faces get flipped normals
    int baseColorTexture = -1;                    //!< index into Scene::textures, -1 = none
    float alphaCutoff = -1.0f;                    //!< alphaMode MASK: discard below it; < 0 = opaque
    //! alphaMode BLEND: drawn after the opaque surfaces, blended over them by its
    //! alpha (base colour x texture x vertex colour), farthest draw first;
    //! within a draw, its nearest surface. Not in the data AOVs.
    bool alphaBlend = false;
    //! Linear radiance added after lighting (glTF emissiveFactor times
    //! KHR_materials_emissive_strength), not darkened by AO.
    glm::vec3 emissive{0.0f};
    int emissiveTexture = -1;  //!< sRGB texture (index into Scene::textures) multiplying emissive; -1 = none
    bool unlit = false;  //!< KHR_materials_unlit: the base colour as it is, without light or AO
    //! Shaded with glTF's metallic-roughness BRDF (the factors below); false:
    //! Lambert (the built-in scenes' materials).
    bool metallicRoughness = false;
    float metallic = 1.0f;   //!< metallicFactor, [0, 1]
    float roughness = 1.0f;  //!< roughnessFactor, [0, 1]
    //! Linear texture whose B and G channels multiply metallic and roughness
    //! (glTF's metallicRoughnessTexture); -1 = none.
    int metallicRoughnessTexture = -1;
    //! Tangent-space normal map (index into Scene::textures, -1 = none; a linear
    //! texture) and its scale, which multiplies the map's x and y.
    int normalTexture = -1;
    float normalScale = 1.0f;
    //! Baked ambient occlusion (its R channel; a linear texture, -1 = none) and
    //! its strength: 1 + strength (R - 1) darkens the ambient light with SSAO.
    int occlusionTexture = -1;
    float occlusionStrength = 1.0f;
};

//! RGBA8 texture (RGB sRGB-encoded, A linear, R in the low byte) with its mip chain.
struct Texture {
    std::vector<uint32_t> texels;       //!< all levels, level 0 first
    std::vector<uint32_t> levelOffset;  //!< first texel of each level
    std::vector<int> levelWidth, levelHeight;
    TextureWrap wrapS = TextureWrap::kRepeat, wrapT = TextureWrap::kRepeat;
    bool magNearest = false, minNearest = false, mipmapped = true;
    bool linear = false;  //!< data, not colour (a normal map): RGB not sRGB-encoded
};

//! Builds the mip chain of a level-0 image (box filter in linear space; a
//! `linear` texture's values are averaged as they are).
Texture makeTexture(std::vector<uint32_t> level0, int width, int height, bool linear = false);

struct Instance {
    uint32_t mesh = 0;
    uint32_t material = 0;
    glm::mat4 world{1.0f};
};

//! A perspective camera, as the CLI flags spell it.
struct Camera {
    glm::vec3 eye{0.0f, 0.0f, 5.0f};
    glm::vec3 target{0.0f};
    glm::vec3 up{0.0f, 1.0f, 0.0f};
    float fovYDegrees = 50.0f;  //!< vertical field of view
    float nearPlane = 0.1f;     //!< world units, > 0
    float farPlane = 100.0f;    //!< world units, > nearPlane
    //! Lens shift, in normalized device units (x right, y up): the projection of
    //! the view axis lands here instead of the image centre. Pinhole intrinsics
    //! cx, cy (pixels, origin at the top-left corner) give (2 cx / W - 1, 1 - 2 cy / H).
    glm::vec2 principalShift{0.0f};
    //! Parallel projection instead of perspective (fovYDegrees unused): the
    //! image spans orthoHalfHeight world units above and below the view axis
    //! (glTF's ymag), and the width follows the image's aspect ratio.
    bool orthographic = false;
    float orthoHalfHeight = 1.0f;
};

//! A light of glTF's KHR_lights_punctual, in world space (see
//! PunctualLight in obscura/composite.h for how it lights a surface).
struct Light {
    enum class Type : uint8_t { kDirectional, kPoint, kSpot };
    Type type = Type::kDirectional;
    glm::vec3 color{1.0f};            //!< linear
    float intensity = 1.0f;           //!< directional: lux; point and spot: candela
    float range = 0.0f;               //!< 0 = unlimited
    glm::vec3 position{0.0f};         //!< point and spot
    glm::vec3 direction{0, 0, -1};    //!< directional and spot: where it points (unit)
    float innerConeAngle = 0.0f;      //!< spot, radians
    float outerConeAngle = 0.7853982f;  //!< spot, radians, > innerConeAngle
};

struct BoundingSphere {
    glm::vec3 center{0.0f};
    float radius = 0.0f;
};

struct Scene {
    std::string name;
    std::vector<Mesh> meshes;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    std::vector<Instance> instances;
    std::optional<Camera> defaultCamera;  //!< the scene's preferred view, if it has one
    //! Lights; empty: the renderer's own light rig (CompositeSettings).
    std::vector<Light> lights;

    uint64_t numTriangles() const;
    //! World-space bounds of all instanced geometry (centre of the AABB, radius
    //! enclosing every vertex).
    BoundingSphere bounds() const;
};

//! The vertical field of view (degrees) of a pinhole camera with focal length
//! fy pixels over an image `height` pixels tall, with Obscura's own atan: the
//! same bits on every machine (the batch manifest's and Python's intrinsics).
float fovYFromFocal(float height, float fy);

//! The fallback view: look at the bounding sphere's centre from direction
//! normalize(1, 0.6, 1.4), at the distance that fits the sphere in a 50 degree
//! vertical field of view; near and far enclose the sphere.
Camera frameSphere(const BoundingSphere& sphere);

//! Which instance a G-buffer triangle id belongs to: FrameRenderer draws the
//! scene's instances in order and numbers their triangles on.
class InstanceIds {
public:
    explicit InstanceIds(const Scene& scene);
    //! The instance index, or 0xFFFFFFFF for the background (or an id beyond the
    //! scene). `hint`, the last answer, is tried first: neighbouring pixels mostly agree.
    uint32_t instanceOf(uint32_t primId, uint32_t hint = 0xFFFFFFFFu) const;

private:
    std::vector<uint32_t> mFirst;  // each instance's first triangle id, then the total
};

}  // namespace obscura
