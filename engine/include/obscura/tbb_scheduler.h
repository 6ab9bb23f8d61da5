#pragma once
// The default Scheduler: a oneTBB task arena with a fixed number of threads.
#include <memory>

#include "obscura/scheduler.h"

namespace obscura {

class TbbScheduler final : public Scheduler {
public:
    //! numThreads = 0: one per hardware thread. 1 runs on the caller's thread only.
    explicit TbbScheduler(unsigned numThreads = 0);
    ~TbbScheduler() override;
    void parallelFor(uint32_t count, TaskFn fn, void* context) override;
    uint32_t concurrency() const override;

private:
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

}  // namespace obscura
