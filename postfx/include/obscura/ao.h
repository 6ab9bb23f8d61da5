#pragma once
// Screen-space ambient occlusion, after Aras Pranckevičius, "Strided blur and
// other tips for SSAO" (2009), and the comments on it:
//   downsample -> AO with a flipped hemisphere kernel -> strided, depth- and
//   normal-aware separable blur -> joint bilateral upsample.
// Reads the G-buffer planes and the projection's focal lengths only.
#include <cstdint>
#include <memory>

#include "obscura/gbuffer.h"
#include "obscura/scheduler.h"
#include "obscura/simd.h"
#include "obscura/status.h"

namespace obscura {

//! The values AoSettings::sampleCount accepts (each has a built-in kernel).
inline constexpr int kAoKernelSizes[] = {4, 8, 12, 16, 24, 32, 64};

enum class AoResolution : uint8_t { kFull = 1, kHalf = 2, kQuarter = 4 };
enum class AoNoise : uint8_t {
    kTile4,  //!< 4x4 tiled pattern of 16 kernel rotations (a stride-4 blur averages one full set)
    kIgn,    //!< interleaved gradient noise (Jimenez 2014) picks one of 64 rotations per pixel
    kNone,   //!< the same kernel everywhere (banding; for comparison)
};
enum class AoMethod : uint8_t {
    kHemisphere,  //!< the article's: points in a ball around the pixel, flipped into the normal's hemisphere, tested against the depth buffer
    kHorizon,     //!< horizon-based (GTAO, Jimenez et al. 2016): per screen-space slice, the highest occluder on each side, integrated as cosine-weighted visibility
};
enum class AoBlurMode : uint8_t {
    kBilateral,  //!< Gaussian x depth similarity (to the local depth plane) x normal similarity
    kDiscard,    //!< the article's: Gaussian, with taps failing a depth/normal test dropped
    kOff,
};
enum class AoUpsample : uint8_t {
    kJoint,     //!< bilinear x depth x normal weights, nearest-depth fallback (Kopf et al. 2007)
    kBilinear,
    kNearest,
};

//! Switches that take a part of the technique away to show what it does (the
//! gallery's figure sequence, docs/ao-sweep.md). The defaults are the technique;
//! nothing a user tunes lives here.
struct AoDebugSettings {
    bool flipKernel = true;  //!< false: offsets pointing away from the normal stay unflipped (the article's tip, undone)
};

struct AoSettings {
    bool enabled = true;                           //!< false: AO = 1 everywhere, passes skipped
    AoMethod method = AoMethod::kHorizon;          //!< the estimator (the blur and upsample are the same for both; docs/ao-quality.md compares them)
    AoResolution resolution = AoResolution::kHalf; //!< AO buffer size relative to the G-buffer
    int sampleCount = 8;        //!< 4, 8, 12, 16, 24, 32 or 64: hemisphere kernel points; horizon depth taps (up to 4 each side of a slice, then more slices)
    float radius = 0.5f;        //!< world units: the kernel ball's radius around each point; 0 = kAoSceneRadiusFraction x the scene's bounding radius
    float intensity = 1.0f;     //!< AO = 1 - intensity * occlusion, >= 0; 1 is calibrated to ray-traced AO for either method (docs/ao-quality.md)
    float power = 1.5f;         //!< contrast: AO^power, > 0 (1.5, computed as AO * sqrt(AO), fits ray-traced AO best)
    float bias = 0.0f;          //!< fraction of radius a surface must be in front of a sample to occlude it (on top of the slope-scaled part)
    AoNoise noise = AoNoise::kTile4;
    AoBlurMode blurMode = AoBlurMode::kBilateral;
    int blurTaps = 5;           //!< taps per direction, odd, [1, 31]; at stride 2, 5 already average a pixel's four ranks of the 4x4 pattern
    int blurStride = 2;         //!< pixels between taps: 1 = ordinary blur; footprint (taps-1)*stride+1
    bool blurJitter = false;    //!< offset the tap comb by a function of the pixel position (breaks the interleave)
    bool blurImportance = false;//!< taps denser near the centre (weights readjusted to their spacing)
    float blurDepthSigma = 0.04f; //!< relative depth difference (to the local plane) at which a tap's weight halves
    float blurNormalPower = 8.0f; //!< normal weight = max(0, dot)^power (rounded to 1, 2, 4, 8 or 16)
    AoUpsample upsample = AoUpsample::kJoint;
    bool temporal = false;      //!< accumulate over frames: rotate the kernel per frame, reproject the history
    int temporalMaxFrames = 16; //!< history length cap: a static pixel averages up to this many frames
    float temporalDepthTolerance = 0.02f;  //!< relative depth mismatch that rejects the history (disocclusion)
    AoDebugSettings debug;      //!< comparison switches; leave at their defaults
};

//! Presets from the evaluation corpus's tuning half (docs/ao-quality.md; they set
//! resolution, samples and blur taps; everything else keeps its default):
//!   kQuality:  half resolution, 16 taps (two slices), 5 blur taps (~1.5x the post-fx)
//!   kBalanced: half resolution,  8 taps (one slice), 5 blur taps (the defaults)
//!   kLow:      half resolution,  4 taps, 5 blur taps
enum class AoPreset : uint8_t { kQuality, kBalanced, kLow };
AoSettings aoPreset(AoPreset preset);

//! AoSettings::radius 0 means this fraction of the scene's bounding radius: the
//! median ratio of the evaluation corpus's tuning views (docs/ao-quality.md).
inline constexpr float kAoSceneRadiusFraction = 0.03f;
//! The radius in world units: settings.radius, or for 0 the scene-scaled one
//! (a sceneRadius <= 0, unknown, counts as 1).
float resolveAoRadius(const AoSettings& settings, float sceneRadius);

//! What post-fx knows of the view: the projection's focal lengths (P[0][0] and
//! P[1][1] of an OpenGL perspective or orthographic matrix) and the scene's size.
struct AoCamera {
    float focalX = 1.0f;
    float focalY = 1.0f;
    float sceneRadius = 0.0f;  //!< bounding radius of the scene, for AoSettings::radius 0
    //! Lens shift (Camera::principalShift, normalized device units, x right, y
    //! up): where the view axis meets the image. 0: the centre.
    float shiftX = 0.0f, shiftY = 0.0f;
    //! For temporal accumulation only: world -> view and view -> clip of this
    //! frame (column-major 4x4, glm layout). Null: no reprojection possible.
    const float* view = nullptr;
    const float* projection = nullptr;
    //! Parallel rays: focalX, focalY are then 1 / the half width and height of
    //! the view in world units, and the horizon estimator runs whatever
    //! AoSettings::method says (the hemisphere kernel's projection is perspective's).
    bool orthographic = false;
};

//! Wall time per pass, milliseconds.
struct AoTimings {
    double downsampleMs = 0, aoMs = 0, blurMs = 0, upsampleMs = 0, temporalMs = 0;
    double totalMs() const { return downsampleMs + aoMs + blurMs + upsampleMs + temporalMs; }
};

//! Read-only view of one float plane.
struct PlaneView {
    const float* data = nullptr;
    int width = 0, height = 0, stride = 0;
};

//! Checks ranges (radius 0 is allowed: see resolveAoRadius); returns
//! kInvalidArgument naming the field.
Status validateAoSettings(const AoSettings& settings);

class AoPipeline {
public:
    explicit AoPipeline(SimdTarget simd = SimdTarget::kBest);
    ~AoPipeline();
    AoPipeline(const AoPipeline&) = delete;
    AoPipeline& operator=(const AoPipeline&) = delete;

    //! Runs every pass. Scratch is sized to the G-buffer and reused (no
    //! allocation for a frame of the same size and settings as the last).
    Status run(const GBufferConstView& gbuffer, const AoCamera& camera, const AoSettings& settings,
               Scheduler& scheduler, AoTimings* timings = nullptr);

    PlaneView aoRaw() const;   //!< before blur, at AO resolution (1 = open)
    PlaneView aoHalf() const;  //!< blurred, at AO resolution
    PlaneView ao() const;      //!< final, G-buffer resolution (accumulated when settings.temporal)
    //! Forgets the temporal history (e.g. after a camera cut).
    void resetHistory();

private:
    void accumulate(const GBufferConstView& gbuffer, const AoCamera& camera, const AoSettings& settings, Scheduler& scheduler);
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

}  // namespace obscura
