#pragma once
// The API boundary: no exception leaves the library. A public function runs its
// body through guardStatus, which turns std::bad_alloc (from a buffer that
// could not grow) into kOutOfMemory and anything else into kInternal.
#include <exception>
#include <new>
#include <string>

#include "obscura/log.h"
#include "obscura/status.h"

namespace obscura::detail {

// Building the message may itself fail when memory is short: then the status
// carries its code alone.
inline Status failureStatus(StatusCode code, const char* what, const char* detail) noexcept {
    try {
        return Status::error(code, std::string(what) + ": " + detail);
    } catch (...) {
        return Status{code, {}};
    }
}

template <class Body>
Status guardStatus(const char* what, const LogSink& log, Body&& body) noexcept {
    Status s;
    try {
        s = body();
    } catch (const std::bad_alloc&) {
        s = failureStatus(StatusCode::kOutOfMemory, what, "out of memory");
    } catch (const std::exception& e) {
        s = failureStatus(StatusCode::kInternal, what, e.what());
    } catch (...) {
        s = failureStatus(StatusCode::kInternal, what, "unknown exception");
    }
    if (!s.ok()) log(LogLevel::kError, s.message.c_str());
    return s;
}

}  // namespace obscura::detail
