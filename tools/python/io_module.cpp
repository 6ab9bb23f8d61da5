// obscura._obscura_io: image files from arrays, through the library's writer.
// A module of its own, imported on first use: OpenImageIO's ~260 libraries
// would triple `import obscura`'s time for every user.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>
#include <vector>

#include "obscura/image_io.h"

namespace py = pybind11;

namespace obscura::python {
namespace {

void throwIfFailed(const Status& s) {
    if (s.ok()) return;
    if (s.code == StatusCode::kInvalidArgument) throw py::value_error(s.message);
    if (s.code == StatusCode::kIoError) throw std::ios_base::failure(s.message);
    throw std::runtime_error(s.message);
}

// obscura.save: an array to an image file through the library's atomic writer,
// by dtype: uint8 HxWx4 or HxWx3 (sRGB colour), float32 HxW or HxWxC (EXR or
// TIFF), uint32 or int32 HxW (ids: EXR or TIFF).
void save(const std::string& path, const py::array& array) {
    const py::buffer_info info = array.request();
    if (info.ndim != 2 && info.ndim != 3) throw py::value_error("save: expected an HxW or HxWxC array");
    const int H = int(info.shape[0]), W = int(info.shape[1]), C = info.ndim == 3 ? int(info.shape[2]) : 1;
    Status s;
    if (py::isinstance<py::array_t<uint8_t>>(array) && (C == 3 || C == 4)) {
        const auto a = py::array_t<uint8_t, py::array::c_style | py::array::forcecast>::ensure(array);
        std::vector<uint32_t> rgba(size_t(W) * size_t(H));
        const uint8_t* p = a.data();
        bool opaque = true;
        for (size_t i = 0; i < rgba.size(); ++i) {
            rgba[i] = uint32_t(p[i * size_t(C)]) | uint32_t(p[i * size_t(C) + 1]) << 8 | uint32_t(p[i * size_t(C) + 2]) << 16 |
                      (C == 4 ? uint32_t(p[i * 4 + 3]) << 24 : 0xFF000000u);
            opaque = opaque && rgba[i] >= 0xFF000000u;
        }
        py::gil_scoped_release release;
        s = writeRgba8(path, W, H, rgba.data(), W, opaque);
    } else if (py::isinstance<py::array_t<float>>(array)) {
        const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(array);
        py::gil_scoped_release release;
        s = writeFloat(path, W, H, C, a.data());
    } else if ((py::isinstance<py::array_t<uint32_t>>(array) || py::isinstance<py::array_t<int32_t>>(array)) && C == 1) {
        const auto a = py::array_t<uint32_t, py::array::c_style | py::array::forcecast>::ensure(array);
        py::gil_scoped_release release;
        s = writeUint32(path, W, H, a.data());
    } else {
        throw py::value_error("save: expected uint8 HxWx3/HxWx4, float32 HxW(xC) or uint32/int32 HxW, got " +
                              std::string(py::str(array.dtype())) + " with " + std::to_string(info.ndim) + " dimensions");
    }
    throwIfFailed(s);
}

}  // namespace
}  // namespace obscura::python

PYBIND11_MODULE(_obscura_io, m) {
    using namespace obscura::python;
    m.def("save", &save, py::arg("path"), py::arg("array"),
          "Writes an array to an image file (written to a temporary name and renamed: never half a file): uint8 "
          "HxWx4 or HxWx3 colour (.png, .jpg, .tif, .exr; alpha kept unless every pixel is opaque), float32 HxW or HxWxC (.exr, .tif; e.g. depth), uint32 or "
          "int32 HxW ids (.exr, .tif)");
}
