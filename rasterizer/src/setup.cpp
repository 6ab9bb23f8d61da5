#include "setup.h"

#include <algorithm>
#include <cmath>

namespace obscura::detail {
namespace {

// Clip planes as signed distances over homogeneous positions; inside is >= 0.
// w >= kMinW keeps the divide away from w = 0 even for projections whose near
// plane does not already guarantee it.
constexpr float kMinW = 1e-6f;
constexpr int kNumClipPlanes = 7;

inline float planeDistance(int plane, const glm::vec4& p, const ViewportParams& vp) {
    switch (plane) {
        case 0: return p.w - kMinW;
        case 1: return p.z + p.w;            // near
        case 2: return p.w - p.z;            // far
        case 3: return vp.guardX * p.w - p.x;
        case 4: return vp.guardX * p.w + p.x;
        case 5: return vp.guardY * p.w - p.y;
        default: return vp.guardY * p.w + p.y;
    }
}

// Interpolates from the inside vertex towards the outside one, whatever the
// polygon's winding: two triangles sharing an edge then produce bit-identical
// clipped vertices, which keeps clipped meshes watertight.
inline ClipVertex intersect(const ClipVertex& in, float dIn, const ClipVertex& out, float dOut) {
    const float t = dIn / (dIn - dOut);
    ClipVertex r;
    r.pos = in.pos + t * (out.pos - in.pos);
    r.normal = in.normal + t * (out.normal - in.normal);
    r.uv = in.uv + t * (out.uv - in.uv);
    r.color = in.color + t * (out.color - in.color);
    r.tangent = in.tangent + t * (out.tangent - in.tangent);
    r.uv2 = in.uv2 + t * (out.uv2 - in.uv2);
    r.uv3 = in.uv3 + t * (out.uv3 - in.uv3);
    r.uv4 = in.uv4 + t * (out.uv4 - in.uv4);
    r.uv5 = in.uv5 + t * (out.uv5 - in.uv5);
    return r;
}

// Sutherland-Hodgman against all clip planes. Returns the vertex count (0 when
// nothing is left). A triangle gains at most one vertex per plane: <= 10.
int clipPolygon(ClipVertex* poly, int count, const ViewportParams& vp) {
    ClipVertex tmp[16];
    for (int plane = 0; plane < kNumClipPlanes && count > 0; ++plane) {
        float dist[16];
        bool anyOut = false;
        for (int i = 0; i < count; ++i) {
            dist[i] = planeDistance(plane, poly[i].pos, vp);
            if (!(dist[i] >= 0.0f)) anyOut = true;
        }
        if (!anyOut) continue;
        int n = 0;
        for (int i = 0; i < count; ++i) {
            const int j = (i + 1 == count) ? 0 : i + 1;
            const bool inI = dist[i] >= 0.0f, inJ = dist[j] >= 0.0f;
            if (inI) tmp[n++] = poly[i];
            if (inI && !inJ) tmp[n++] = intersect(poly[i], dist[i], poly[j], dist[j]);
            else if (!inI && inJ) tmp[n++] = intersect(poly[j], dist[j], poly[i], dist[i]);
        }
        count = n;
        std::copy(tmp, tmp + n, poly);
    }
    return count;
}

inline ScreenVertex project(const ClipVertex& v, const ViewportParams& vp) {
    ScreenVertex s;
    const float invW = 1.0f / v.pos.w;
    const float sx = (v.pos.x * invW * 0.5f + 0.5f) * float(vp.width);
    const float sy = (0.5f - v.pos.y * invW * 0.5f) * float(vp.height);
    s.X = int32_t(std::nearbyint(sx * float(kSubpixelScale)));
    s.Y = int32_t(std::nearbyint(sy * float(kSubpixelScale)));
    s.invW = vp.orthographic ? 1.5f - 0.5f * (v.pos.z * invW) : invW;
    s.nOverW = v.normal * invW;
    s.uvOverW = v.uv * invW;
    s.colorOverW = v.color * invW;
    s.tangentOverW = glm::vec3(v.tangent) * invW;
    s.uv2OverW = v.uv2 * invW;
    s.tangentW = v.tangent.w;
    s.uv3OverW = v.uv3 * invW;
    s.uv4OverW = v.uv4 * invW;
    s.uv5OverW = v.uv5 * invW;
    return s;
}

inline Plane makePlane(double f0, double f1, double f2, double dx1, double dy1, double dx2, double dy2,
                       double invArea) {
    Plane p{};
    p.a = float(((f1 - f0) * dy2 - (f2 - f0) * dy1) * invArea);
    p.b = float(((f2 - f0) * dx1 - (f1 - f0) * dx2) * invArea);
    p.c = float(f0);
    return p;
}

}  // namespace

void emitFacing(const ScreenVertex& a, const ScreenVertex& b, const ScreenVertex& c, bool backFacing, int64_t area, uint32_t primId,
                uint32_t albedo, const DrawShading* shading, const ViewportParams& vp, SetupSink& sink) {
    // 1 / (dx1 dy2 - dx2 dy1) in pixels, started first so its latency hides under
    // the integer work: that difference of products is exact in double (each
    // product < 2^48 units of 2^-16), so it equals area * 2^-16 and this quotient
    // is the same correctly rounded value.
    const double invArea = 65536.0 / double(area);
    // Bounding box in pixels whose centres can be covered: centre x+0.5 in [min, max].
    const int32_t minXf = std::min({a.X, b.X, c.X}), maxXf = std::max({a.X, b.X, c.X});
    const int32_t minYf = std::min({a.Y, b.Y, c.Y}), maxYf = std::max({a.Y, b.Y, c.Y});
    constexpr int32_t kHalf = kSubpixelScale / 2;
    int32_t minX = std::max(firstCentre(minXf), 0), maxX = std::min(lastCentre(maxXf), vp.width - 1);
    int32_t minY = std::max(firstCentre(minYf), 0), maxY = std::min(lastCentre(maxYf), vp.height - 1);
    // The pixels the triangle overlaps, for one between pixel centres.
    if (vp.keepCentreless && minX > maxX) {
        minX = std::max(minXf >> kSubpixelBits, 0);
        maxX = std::min(maxXf >> kSubpixelBits, vp.width - 1);
    }
    if (vp.keepCentreless && minY > maxY) {
        minY = std::max(minYf >> kSubpixelBits, 0);
        maxY = std::min(maxYf >> kSubpixelBits, vp.height - 1);
    }
    if (minX > maxX || minY > maxY) return;
    const ScreenVertex* v[3] = {&a, &b, &c};
    int64_t edgeA[3], edgeB[3], edgeQ[3];
    for (int e = 0; e < 3; ++e) {
        // Edge e runs from vertex e+1 to e+2 and faces vertex e.
        const ScreenVertex& p = *v[(e + 1) % 3];
        const ScreenVertex& q = *v[(e + 2) % 3];
        const int64_t A = int64_t(p.Y) - q.Y;
        const int64_t B = int64_t(q.X) - p.X;
        const int64_t C = -(A * p.X + B * p.Y);
        // Top-left rule: the gradient (A, B) points inside; a left edge has A > 0,
        // a top edge (y down) has A == 0 and B > 0. Others exclude their centres.
        const bool topLeft = A > 0 || (A == 0 && B > 0);
        const int64_t K = A * kHalf + B * kHalf + C + (topLeft ? 0 : -1);
        edgeA[e] = A;
        edgeB[e] = B;
        edgeQ[e] = K >> kSubpixelBits;  // arithmetic shift = floor division
    }
    if (!vp.keepCentreless && !coversACentreOfSmallBox(edgeA, edgeB, edgeQ, minX, minY, maxX, maxY)) return;
    // Written in place (SetupTri's constructor initializes nothing). Filling a local
    // and copying it in stalled on store forwarding (the copy's wide loads read the
    // local's narrow stores): a quarter of set-up on the tiny-triangles scene.
    SetupTri& t = sink.push();
    for (int e = 0; e < 3; ++e) {
        t.edgeA[e] = int32_t(edgeA[e]);
        t.edgeB[e] = int32_t(edgeB[e]);
        t.edgeQ[e] = edgeQ[e];
    }
    t.minX = int16_t(minX); t.minY = int16_t(minY); t.maxX = int16_t(maxX); t.maxY = int16_t(maxY);

    const double s = 1.0 / kSubpixelScale;
    const double x0 = a.X * s, y0 = a.Y * s;
    const double dx1 = b.X * s - x0, dy1 = b.Y * s - y0, dx2 = c.X * s - x0, dy2 = c.Y * s - y0;
    t.x0 = float(x0);
    t.y0 = float(y0);
    t.invW = makePlane(a.invW, b.invW, c.invW, dx1, dy1, dx2, dy2, invArea);
    t.nx = makePlane(a.nOverW.x, b.nOverW.x, c.nOverW.x, dx1, dy1, dx2, dy2, invArea);
    t.ny = makePlane(a.nOverW.y, b.nOverW.y, c.nOverW.y, dx1, dy1, dx2, dy2, invArea);
    t.nz = makePlane(a.nOverW.z, b.nOverW.z, c.nOverW.z, dx1, dy1, dx2, dy2, invArea);
    if (backFacing) {  // double-sided back faces get the flipped normal
        for (Plane* p : {&t.nx, &t.ny, &t.nz}) *p = {-p->a, -p->b, -p->c};
    }
    t.tex = kNoTexture;
    if (shading) {
        SetupTex x;
        x.shading = shading;
        x.u = makePlane(a.uvOverW.x, b.uvOverW.x, c.uvOverW.x, dx1, dy1, dx2, dy2, invArea);
        x.v = makePlane(a.uvOverW.y, b.uvOverW.y, c.uvOverW.y, dx1, dy1, dx2, dy2, invArea);
        // One mip level per triangle and texture: half log2 of texels per pixel, from
        // the uv and screen areas (perspective variation inside a triangle ignored).
        auto lodOf = [&](glm::vec2 ta, glm::vec2 tb, glm::vec2 tc, const TextureView& tex) {
            const float wa = vp.orthographic ? 1.0f : a.invW, wb = vp.orthographic ? 1.0f : b.invW, wc = vp.orthographic ? 1.0f : c.invW;
            const double u0 = ta.x / wa, v0 = ta.y / wa;
            const double du1 = tb.x / wb - u0, dv1 = tb.y / wb - v0;
            const double du2 = tc.x / wc - u0, dv2 = tc.y / wc - v0;
            const double texArea = std::fabs(du1 * dv2 - du2 * dv1) * tex.levelWidth[0] * tex.levelHeight[0];
            return mipLevel(texArea, std::fabs(dx1 * dy2 - dx2 * dy1), tex);
        };
        x.lod = shading->texture ? lodOf(a.uvOverW, b.uvOverW, c.uvOverW, *shading->texture) : 0.0f;
        if (shading->vertexColors)
            for (int k = 0; k < 4; ++k)
                x.color[k] = makePlane(a.colorOverW[k], b.colorOverW[k], c.colorOverW[k], dx1, dy1, dx2, dy2, invArea);
        if (shading->occlusionTexture) {
            x.u3 = makePlane(a.uv3OverW.x, b.uv3OverW.x, c.uv3OverW.x, dx1, dy1, dx2, dy2, invArea);
            x.v3 = makePlane(a.uv3OverW.y, b.uv3OverW.y, c.uv3OverW.y, dx1, dy1, dx2, dy2, invArea);
            x.lod3 = lodOf(a.uv3OverW, b.uv3OverW, c.uv3OverW, *shading->occlusionTexture);
        }
        if (shading->emissiveTexture) {
            x.u4 = makePlane(a.uv4OverW.x, b.uv4OverW.x, c.uv4OverW.x, dx1, dy1, dx2, dy2, invArea);
            x.v4 = makePlane(a.uv4OverW.y, b.uv4OverW.y, c.uv4OverW.y, dx1, dy1, dx2, dy2, invArea);
            x.lod4 = lodOf(a.uv4OverW, b.uv4OverW, c.uv4OverW, *shading->emissiveTexture);
        }
        if (shading->metallicRoughnessTexture) {
            x.u5 = makePlane(a.uv5OverW.x, b.uv5OverW.x, c.uv5OverW.x, dx1, dy1, dx2, dy2, invArea);
            x.v5 = makePlane(a.uv5OverW.y, b.uv5OverW.y, c.uv5OverW.y, dx1, dy1, dx2, dy2, invArea);
            x.lod5 = lodOf(a.uv5OverW, b.uv5OverW, c.uv5OverW, *shading->metallicRoughnessTexture);
        }
        if (shading->normalTexture) {
            for (int k = 0; k < 3; ++k) {
                x.tangent[k] = makePlane(a.tangentOverW[k], b.tangentOverW[k], c.tangentOverW[k], dx1, dy1, dx2, dy2, invArea);
                if (backFacing) x.tangent[k] = {-x.tangent[k].a, -x.tangent[k].b, -x.tangent[k].c};
            }
            x.u2 = makePlane(a.uv2OverW.x, b.uv2OverW.x, c.uv2OverW.x, dx1, dy1, dx2, dy2, invArea);
            x.v2 = makePlane(a.uv2OverW.y, b.uv2OverW.y, c.uv2OverW.y, dx1, dy1, dx2, dy2, invArea);
            x.tangentSign = (a.tangentW < 0.0f ? -1.0f : 1.0f) * (backFacing ? -1.0f : 1.0f);
            x.lod2 = lodOf(a.uv2OverW, b.uv2OverW, c.uv2OverW, *shading->normalTexture);
        }
        t.tex = uint32_t(sink.texs->size());
        sink.texs->push_back(x);
    }
    t.primId = primId;
    t.albedo = albedo;
    auto under = [&](int pixels) { return maxXf - minXf < pixels * kSubpixelScale && maxYf - minYf < pixels * kSubpixelScale; };
    t.flags = (under(kSmallTrianglePixels) ? kSmallTriangle : 0u) | (under(kDirectShadingPixels) ? kDirectShading : 0u);
    sink.binCodes->push_back(binCode(minX, minY, maxX, maxY, t.flags, vp.tilesX));
}

ViewportParams makeViewport(int width, int height, bool keepCentreless) {
    ViewportParams vp;
    vp.keepCentreless = keepCentreless;
    vp.orthographic = false;
    vp.width = width;
    vp.height = height;
    vp.tilesX = (width + kTile - 1) / kTile;
    vp.guardX = 1.0f + 2.0f * float(kGuardBandPixels) / float(width);
    vp.guardY = 1.0f + 2.0f * float(kGuardBandPixels) / float(height);
    return vp;
}

void setFlatNormal(PostVertex* v, const glm::vec3& viewNormal) {
    if (!v->needsClip) v->nOverW = viewNormal * v->invW;
}

void setupClippedTriangle(const ClipVertex& v0, const ClipVertex& v1, const ClipVertex& v2, CullMode cull, uint32_t primId,
                          uint32_t albedo, const DrawShading* shading, const ViewportParams& vp, SetupSink& sink) {
    ClipVertex poly[16] = {v0, v1, v2};
    const int n = clipPolygon(poly, 3, vp);
    if (n < 3) return;
    // A vertex beyond float range makes the clipped ones NaN, and a later plane's
    // intersection can round w back below kMinW (to 0, at the eye): nothing
    // sensible to draw there, and no integer to snap to.
    for (int i = 0; i < n; ++i)
        if (!(poly[i].pos.w >= kMinW) || !std::isfinite(poly[i].pos.x) || !std::isfinite(poly[i].pos.y) || !std::isfinite(poly[i].pos.z) ||
            !std::isfinite(poly[i].pos.w))
            return;
    ScreenVertex s[16];
    for (int i = 0; i < n; ++i) s[i] = project(poly[i], vp);
    for (int i = 1; i + 1 < n; ++i) emitTriangle(s[0], s[i], s[i + 1], cull, primId, albedo, shading, vp, sink);
}

}  // namespace obscura::detail
