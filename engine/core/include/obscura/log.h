#pragma once
// Where the library's messages go: warnings about content it skipped or
// could not use, and the reason of each failure it returns as a Status.
#include <cstdint>

namespace obscura {

enum class LogLevel : uint8_t { kInfo, kWarning, kError };

//! A caller-supplied callback. It is called on the thread that called into the
//! library (never from a worker task), so it needs no locking of its own.
struct LogSink {
    void (*fn)(void* context, LogLevel level, const char* message) = nullptr;  //!< nullptr: messages dropped
    void* context = nullptr;  //!< passed back to fn

    void operator()(LogLevel level, const char* message) const {
        if (fn) fn(context, level, message);
    }
};

}  // namespace obscura
