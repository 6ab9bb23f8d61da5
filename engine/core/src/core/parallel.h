#pragma once
// parallelFor for tasks that may throw (they grow scratch vectors): no
// exception leaves a task, since a game's job system need not carry one. The
// first to throw is kept, the remaining tasks return at once, and it is
// rethrown on the calling thread after every task has returned, where the API
// boundary (api_guard.h) turns it into a Status.
#include <atomic>
#include <exception>
#include <mutex>

#include "obscura/scheduler.h"

namespace obscura::detail {

template <class Fn>
void parallelForRethrow(Scheduler& scheduler, uint32_t count, Fn&& fn) {
    struct Context {
        explicit Context(Fn* f) : fn(f) {}
        Fn* fn;
        std::atomic<bool> failed{false};
        std::mutex mutex;
        std::exception_ptr error;
    } context(&fn);
    scheduler.parallelFor(
        count,
        [](void* ctx, uint32_t i) {
            Context& c = *static_cast<Context*>(ctx);
            if (c.failed.load(std::memory_order_relaxed)) return;
            try {
                (*c.fn)(i);
            } catch (...) {
                std::lock_guard<std::mutex> lock(c.mutex);
                if (!c.error) c.error = std::current_exception();
                c.failed.store(true, std::memory_order_relaxed);
            }
        },
        &context);
    if (context.error) std::rethrow_exception(context.error);
}

}  // namespace obscura::detail
