// Contact sheets, file diffs and reads of a build without OpenImageIO
// (-DOBSCURA_IMAGE_FILES=OFF): they fail with kUnsupported and say why.
#include "obscura/image_compare.h"

namespace obscura {
namespace {

Status unavailable(const std::string& path) {
    return Status::error(StatusCode::kUnsupported,
                         path + ": this build reads and writes no image files (configured with -DOBSCURA_IMAGE_FILES=OFF)");
}

}  // namespace

Status writeContactSheet(const std::string& path, const std::vector<SheetImage>&, int) { return unavailable(path); }
Status diffImages(const std::string& a, const std::string&, const std::string&, ImageDiff*) { return unavailable(a); }
Status readChannel0(const std::string& path, std::vector<float>*, int*, int*) { return unavailable(path); }

}  // namespace obscura
