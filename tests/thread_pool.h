#pragma once
// A small std::thread pool implementing obscura::Scheduler, as a game's job
// system would: fixed workers, no allocation per parallelFor.
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

#include "obscura/scheduler.h"

namespace obscura::test {

class ThreadPool final : public Scheduler {
public:
    explicit ThreadPool(unsigned workers) {
        for (unsigned i = 0; i < workers; ++i) mThreads.emplace_back([this] { workerLoop(); });
    }
    ~ThreadPool() override {
        {
            std::lock_guard<std::mutex> lock(mMutex);
            mQuit = true;
            ++mGeneration;
        }
        mWake.notify_all();
        for (std::thread& t : mThreads) t.join();
    }
    void parallelFor(uint32_t count, TaskFn fn, void* context) override {
        if (count == 0) return;
        {
            // A worker still in runTasks from the last call (woken late) could take
            // an index of this one against the last one's count: run a task twice,
            // overshoot mDone and leave this call waiting forever. So the fields
            // change only while no worker is inside runTasks.
            std::unique_lock<std::mutex> lock(mMutex);
            mFinished.wait(lock, [&] { return mActive == 0; });
            mFn = fn;
            mContext = context;
            mCount = count;
            mNext.store(0);
            mDone.store(0);
            ++mGeneration;
        }
        mWake.notify_all();
        runTasks();  // the caller works too
        std::unique_lock<std::mutex> lock(mMutex);
        mFinished.wait(lock, [&] { return mDone.load() == mCount && mActive == 0; });
    }
    uint32_t concurrency() const override { return uint32_t(mThreads.size() + 1); }

private:
    void runTasks() {
        for (;;) {
            const uint32_t i = mNext.fetch_add(1);
            if (i >= mCount) return;
            mFn(mContext, i);
            if (mDone.fetch_add(1) + 1 == mCount) {
                std::lock_guard<std::mutex> lock(mMutex);
                mFinished.notify_all();
            }
        }
    }
    void workerLoop() {
        uint64_t seen = 0;
        for (;;) {
            {
                std::unique_lock<std::mutex> lock(mMutex);
                mWake.wait(lock, [&] { return mGeneration != seen; });
                seen = mGeneration;
                if (mQuit) return;
                ++mActive;
            }
            runTasks();
            {
                std::lock_guard<std::mutex> lock(mMutex);
                --mActive;
            }
            mFinished.notify_all();
        }
    }

    std::vector<std::thread> mThreads;
    std::mutex mMutex;
    std::condition_variable mWake, mFinished;
    TaskFn mFn = nullptr;
    void* mContext = nullptr;
    uint32_t mCount = 0;
    std::atomic<uint32_t> mNext{0}, mDone{0};
    uint64_t mGeneration = 0;
    unsigned mActive = 0;  // workers inside runTasks
    bool mQuit = false;
};

}  // namespace obscura::test
