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
// rows in that core's cache (alternatives: docs/performance.md).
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
