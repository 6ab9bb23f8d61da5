#pragma once
// A progress line for work that takes longer than a second: silent for fast
// loads and renders, then "label... N s" on stderr once a second until done.
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>

namespace obscura::cli {

class ProgressTicker {
public:
    explicit ProgressTicker(std::string label) : mLabel(std::move(label)), mThread([this] { run(); }) {}
    ~ProgressTicker() {
        {
            std::lock_guard<std::mutex> lock(mMutex);
            mDone = true;
        }
        mWake.notify_all();
        mThread.join();
        if (mPrinted) std::fprintf(stderr, "%s: done\n", mLabel.c_str());
    }
    ProgressTicker(const ProgressTicker&) = delete;
    ProgressTicker& operator=(const ProgressTicker&) = delete;

private:
    void run() {
        std::unique_lock<std::mutex> lock(mMutex);
        const auto start = std::chrono::steady_clock::now();
        for (int seconds = 1;; ++seconds) {
            if (mWake.wait_until(lock, start + std::chrono::seconds(seconds), [this] { return mDone; })) return;
            std::fprintf(stderr, "%s... %d s\n", mLabel.c_str(), seconds);
            mPrinted = true;
        }
    }

    std::string mLabel;
    std::mutex mMutex;
    std::condition_variable mWake;
    bool mDone = false;
    bool mPrinted = false;
    std::thread mThread;  // last: starts after the other members exist
};

}  // namespace obscura::cli
