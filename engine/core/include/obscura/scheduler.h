#pragma once
// The threading facade. Obscura never creates threads itself: every parallel
// stage goes through a Scheduler, so a game can run Obscura on its own job system.
#include <cstdint>

namespace obscura {

//! One unit of parallel work: called once for each index in [0, count).
//! `context` is the pointer passed to parallelFor; no allocation is needed to
//! build a task, which keeps per-frame work allocation-free.
using TaskFn = void (*)(void* context, uint32_t index);

class Scheduler {
public:
    virtual ~Scheduler() = default;
    //! Runs fn(context, i) for every i in [0, count), in any order and on any
    //! threads, and returns when all calls have finished. Calls for distinct
    //! indices must be allowed to run concurrently. Obscura's results never
    //! depend on the order or the threads.
    virtual void parallelFor(uint32_t count, TaskFn fn, void* context) = 0;
    //! How many workers may run at once (>= 1); used only to size work chunks.
    virtual uint32_t concurrency() const = 0;
};

//! Runs everything on the calling thread, in index order.
class SerialScheduler final : public Scheduler {
public:
    void parallelFor(uint32_t count, TaskFn fn, void* context) override {
        for (uint32_t i = 0; i < count; ++i) fn(context, i);
    }
    uint32_t concurrency() const override { return 1; }
};

}  // namespace obscura
