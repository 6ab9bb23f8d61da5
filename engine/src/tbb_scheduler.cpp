#include "obscura/tbb_scheduler.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace obscura {

struct TbbScheduler::Impl {
    explicit Impl(unsigned n) : arena(n == 0 ? tbb::task_arena::automatic : int(n)) {}
    tbb::task_arena arena;
};

TbbScheduler::TbbScheduler(unsigned numThreads) : mImpl(std::make_unique<Impl>(numThreads)) {}
TbbScheduler::~TbbScheduler() = default;

// The auto partitioner splits the range into contiguous pieces, so neighbouring
// bands of a pass run on one core, and the next pass finds its neighbours'
// rows in that core's cache. Measured against it (1080p on 2
// threads, frames alternated in one process): both workers taking the next
// index from an atomic counter (bands interleaved between the cores) made the
// AO, blur and upsample passes 10-20% slower; the static partitioner the frame
// 13% slower (uneven passes); an affinity partitioner per task count, level.
// What the joins cost: per pass 0.01-0.04 ms of one worker idle at the end,
// about 0.25 ms per frame over its ten passes. The worker joins each pass 4-8 us
// after the caller, the downsample 67 us (it idled at the end of the raster
// and slept; task timestamps per thread). A keep-alive task after
// each pass, spinning with pause until the next one began (at most 500 us),
// made every join 1-5 us, but measured level (1080p frame 14.32 -> 14.18 ms,
// 720p 8.61 -> 8.78, builds alternated): not kept.
void TbbScheduler::parallelFor(uint32_t count, TaskFn fn, void* context) {
    if (count == 0) return;
    if (count == 1 || mImpl->arena.max_concurrency() == 1) {
        for (uint32_t i = 0; i < count; ++i) fn(context, i);
        return;
    }
    mImpl->arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<uint32_t>(0, count, 1), [&](const tbb::blocked_range<uint32_t>& r) {
            for (uint32_t i = r.begin(); i != r.end(); ++i) fn(context, i);
        });
    });
}

uint32_t TbbScheduler::concurrency() const { return uint32_t(mImpl->arena.max_concurrency()); }

}  // namespace obscura
