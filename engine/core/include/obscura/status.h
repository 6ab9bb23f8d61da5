#pragma once
// Result values for the public API: no exception crosses a module boundary.
#include <string>

namespace obscura {

enum class StatusCode : int {
    kOk = 0,
    kInvalidArgument,  //!< a caller-supplied value is out of its documented range
    kBadInput,         //!< a scene or file is malformed
    kIoError,          //!< reading or writing a file failed
    kUnsupported,      //!< valid input that needs a feature Obscura does not have
    kOutOfMemory,      //!< an allocation failed; the object that returned it stays usable
    kInternal,         //!< a bug in Obscura (an unexpected exception); the message says where
};

struct Status {
    StatusCode code = StatusCode::kOk;
    std::string message;  //!< human-readable; names the object and the problem

    bool ok() const { return code == StatusCode::kOk; }
    static Status success() { return {}; }
    static Status error(StatusCode c, std::string msg) { return {c, std::move(msg)}; }
};

}  // namespace obscura
