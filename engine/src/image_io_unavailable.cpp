// The image writers of a build without OpenImageIO (-DOBSCURA_IMAGE_FILES=OFF):
// every call fails with kUnsupported and says why, so callers need no #ifdefs.
#include "obscura/image_io.h"

namespace obscura {
namespace {

Status unavailable(const std::string& path) {
    return Status::error(StatusCode::kUnsupported,
                         path + ": this build writes no image files (configured with -DOBSCURA_IMAGE_FILES=OFF, without OpenImageIO)");
}

}  // namespace

Status writeRgba8(const std::string& path, int, int, const uint32_t*, int, bool) { return unavailable(path); }
Status writeFloat(const std::string& path, int, int, int, const float*) { return unavailable(path); }
Status writeUint32(const std::string& path, int, int, const uint32_t*) { return unavailable(path); }

}  // namespace obscura
