// Steady-state frames allocate nothing, and a failed allocation comes back as a
// Status: every allocation of the process goes through the counting functions
// below (operator new and the malloc family, forwarded to glibc's
// implementation), which can also be told to fail large requests. Its own
// executable: sanitizers replace malloc too, and the counters must not see
// other tests.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <new>

#include "obscura/builtin_scenes.h"
#include "obscura/frame_renderer.h"
#include "obscura/tbb_scheduler.h"
#include "camera_path.h"
#include "thread_pool.h"

extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
void __libc_free(void*);
}

namespace {
std::atomic<uint64_t> gAllocations{0};
std::atomic<bool> gCounting{false};
std::atomic<size_t> gFailFrom{SIZE_MAX};  // requests of at least this many bytes fail
std::atomic<uint64_t> gFailAt{0};         // while counting: the request with this number fails (1 = the first)
// Counts the request; false: pretend the memory is not there.
inline bool admit(size_t n) {
    if (gCounting.load(std::memory_order_relaxed)) {
        const uint64_t k = gAllocations.fetch_add(1, std::memory_order_relaxed) + 1;
        if (k == gFailAt.load(std::memory_order_relaxed)) return false;
    }
    return n < gFailFrom.load(std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* malloc(size_t n) { return admit(n) ? __libc_malloc(n) : nullptr; }
void* calloc(size_t a, size_t b) { return admit(a * b) ? __libc_calloc(a, b) : nullptr; }
void* realloc(void* p, size_t n) { return admit(n) ? __libc_realloc(p, n) : nullptr; }
void free(void* p) { __libc_free(p); }
void* memalign(size_t a, size_t n) { return admit(n) ? __libc_memalign(a, n) : nullptr; }
void* aligned_alloc(size_t a, size_t n) { return admit(n) ? __libc_memalign(a, n) : nullptr; }
int posix_memalign(void** out, size_t a, size_t n) {
    *out = admit(n) ? __libc_memalign(a, n) : nullptr;
    return *out ? 0 : ENOMEM;
}
}
void* operator new(size_t n) {
    if (void* p = admit(n) ? __libc_malloc(n ? n : 1) : nullptr) return p;
    throw std::bad_alloc();
}
void* operator new[](size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, size_t) noexcept { __libc_free(p); }

namespace obscura {
namespace {

// Allocations in 100 frames of a moving camera, after a first pass over the
// same path has grown the scratch to its largest size.
uint64_t steadyStateAllocations(const FrameSettings& settings, Scheduler& scheduler) {
    const Scene scene = *makeBuiltinScene("default", 0.25f);
    FrameRenderer renderer(settings);
    EXPECT_TRUE(renderer.setScene(scene).ok());
    for (int f = 0; f < 100; ++f) EXPECT_TRUE(renderer.render(test::orbit(*scene.defaultCamera, f, 0.02f), scheduler).ok());
    gAllocations = 0;
    gCounting = true;
    for (int f = 0; f < 100; ++f) (void)renderer.render(test::orbit(*scene.defaultCamera, f, 0.02f), scheduler);
    gCounting = false;
    return gAllocations.load();
}

FrameSettings smallFrames() {
    FrameSettings s;
    s.width = 320;
    s.height = 180;
    return s;
}

TEST(Alloc, SteadyStateFramesAllocateNothing) {
    test::ThreadPool pool(1);  // the caller plus one worker
    EXPECT_EQ(steadyStateAllocations(smallFrames(), pool), 0u) << "allocations in 100 steady-state frames of a moving camera";
    // The counter works: a vector that grows allocates.
    gCounting = true;
    std::vector<int> v(1000);
    gCounting = false;
    EXPECT_GT(gAllocations.load(), 0u);
}

// Cluster culling is on by default; the cull tasks' run and vertex-range lists
// keep their capacity (checked to fail when one drops it). Off, too.
TEST(Alloc, WithoutClusterCullingToo) {
    FrameSettings s = smallFrames();
    s.clusterCulling = false;
    test::ThreadPool pool(1);
    EXPECT_EQ(steadyStateAllocations(s, pool), 0u) << "allocations in 100 steady-state frames without cluster culling";
}

// The levels of detail are built on a mesh's first frame; then frames choose
// among them without allocating.
TEST(Alloc, WithLevelOfDetailToo) {
    FrameSettings s = smallFrames();
    s.lodPixelError = 1.0f;
    test::ThreadPool pool(1);
    EXPECT_EQ(steadyStateAllocations(s, pool), 0u) << "allocations in 100 steady-state frames with levels of detail";
}

TEST(Alloc, TbbSchedulerSteadyState) {
    TbbScheduler tbb(2);
    EXPECT_EQ(steadyStateAllocations(smallFrames(), tbb), 0u)
        << "oneTBB's task arena allocates nothing per parallel_for in steady state either";
}

// A frame whose buffers cannot be allocated returns kOutOfMemory (no exception
// reaches the caller), and the same renderer then renders, once memory is
// there, exactly what a fresh renderer does.
TEST(Alloc, FailedFrameAllocationIsAStatusAndTheRendererRecovers) {
    const Scene scene = *makeBuiltinScene("default", 0.25f);
    const Camera camera = *scene.defaultCamera;
    TbbScheduler tbb(2);
    FrameRenderer renderer(smallFrames());
    ASSERT_TRUE(renderer.setScene(scene).ok());
    ASSERT_TRUE(renderer.render(camera, tbb).ok());
    ASSERT_TRUE(renderer.resize(1280, 720).ok());
    // Each G-buffer plane is 3.7 MB at 1280x720; fail from 2 MB, then from 256 kB.
    for (size_t limit : {size_t(2) << 20, size_t(256) << 10}) {
        gFailFrom = limit;
        const Status s = renderer.render(camera, tbb);
        gFailFrom = SIZE_MAX;
        EXPECT_EQ(s.code, StatusCode::kOutOfMemory) << "limit " << limit << ": " << s.message;
    }
    ASSERT_TRUE(renderer.render(camera, tbb).ok());
    FrameSettings big = smallFrames();
    big.width = 1280;
    big.height = 720;
    FrameRenderer fresh(big);
    ASSERT_TRUE(fresh.setScene(scene).ok());
    ASSERT_TRUE(fresh.render(camera, tbb).ok());
    EXPECT_TRUE(renderer.image() == fresh.image()) << "the recovered renderer's image differs from a fresh one's";
}

// Every allocation of a first frame (and of the first frame after a resize)
// failed in turn: each call returns kOutOfMemory or succeeds (a failure some
// library absorbed), nothing escapes, and the same renderer's next frame, with
// memory there, is exactly a fresh renderer's.
void failEachAllocation(Scheduler& scheduler, bool afterResize, float lodPixels = 0.0f) {
    const Scene scene = *makeBuiltinScene("sphere-plane", 0.5f);
    const Camera camera = *scene.defaultCamera;
    FrameSettings settings = smallFrames();
    settings.width = 96;
    settings.height = 64;
    settings.lodPixelError = lodPixels;
    FrameRenderer reference(settings);
    ASSERT_TRUE(reference.setScene(scene).ok());
    ASSERT_TRUE(reference.render(camera, scheduler).ok());
    // Before the counted calls: nothing (a first frame, setScene included), or
    // a frame at a smaller size and the resize back.
    auto prepare = [&](FrameRenderer& r) {
        if (!afterResize) return true;
        return r.setScene(scene).ok() && r.resize(32, 24).ok() && r.render(camera, scheduler).ok() && r.resize(96, 64).ok();
    };
    auto counted = [&](FrameRenderer& r) {
        Status s = afterResize ? Status::success() : r.setScene(scene);
        if (s.ok()) s = r.render(camera, scheduler);
        return s;
    };
    uint64_t count = 0;
    {
        FrameRenderer r(settings);
        ASSERT_TRUE(prepare(r));
        gAllocations = 0;
        gCounting = true;
        const Status s = counted(r);
        gCounting = false;
        ASSERT_TRUE(s.ok()) << s.message;
        count = gAllocations.load();
    }
    ASSERT_GT(count, 10u);
    uint64_t failures = 0;
    for (uint64_t k = 1; k <= count; ++k) {
        FrameRenderer r(settings);
        ASSERT_TRUE(prepare(r));
        gAllocations = 0;
        gFailAt = k;
        gCounting = true;
        const Status s = counted(r);
        gCounting = false;
        gFailAt = 0;
        failures += !s.ok();
        ASSERT_TRUE(s.ok() || s.code == StatusCode::kOutOfMemory) << "allocation " << k << " of " << count << ": " << s.message;
        if (!afterResize && !s.ok()) {
            ASSERT_TRUE(r.setScene(scene).ok()) << "allocation " << k;
        }
        ASSERT_TRUE(r.render(camera, scheduler).ok()) << "allocation " << k;
        ASSERT_TRUE(r.image() == reference.image()) << "allocation " << k << " of " << count << ": the next frame differs";
    }
    EXPECT_GT(failures, count / 2) << failures << " of " << count << " failed allocations surfaced as kOutOfMemory";
    std::printf("%s%s%s: %llu allocations, %llu surfaced as kOutOfMemory\n", afterResize ? "after a resize" : "first frame",
                scheduler.concurrency() > 1 ? " (threads)" : "", lodPixels > 0.0f ? " (levels of detail)" : "", (unsigned long long)count,
                (unsigned long long)failures);
}

TEST(Alloc, EveryAllocationOfAFirstFrameFailedInTurn) {
    SerialScheduler serial;
    failEachAllocation(serial, false);
    test::ThreadPool pool(1);
    failEachAllocation(pool, false);
}

// The first frame builds the sphere's levels of detail: a failure there is a
// status too, and the next frame builds them again.
TEST(Alloc, EveryAllocationOfAFirstFrameWithLevelsOfDetailFailedInTurn) {
    test::ThreadPool pool(1);
    failEachAllocation(pool, false, 1.0f);
}

TEST(Alloc, EveryAllocationOfAFrameAfterAResizeFailedInTurn) {
    SerialScheduler serial;
    failEachAllocation(serial, true);
    TbbScheduler tbb(2);
    failEachAllocation(tbb, true);
}

}  // namespace
}  // namespace obscura
