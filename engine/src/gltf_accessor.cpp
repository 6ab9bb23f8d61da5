#include "gltf_accessor.h"

#include <algorithm>
#include <cstring>

namespace obscura::gltf {
namespace {

std::string where(int index) { return "accessors[" + std::to_string(index) + "]"; }

Status bad(int index, const std::string& what) { return Status::error(StatusCode::kBadInput, where(index) + ": " + what); }

int componentSize(int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        default: return 0;
    }
}

int numComponents(int type) {
    switch (type) {
        case TINYGLTF_TYPE_SCALAR: return 1;
        case TINYGLTF_TYPE_VEC2: return 2;
        case TINYGLTF_TYPE_VEC3: return 3;
        case TINYGLTF_TYPE_VEC4: return 4;
        default: return 0;
    }
}

// A view of `count` elements of `elementSize` bytes, `stride` apart, checked to lie inside its buffer.
struct Span {
    const uint8_t* data = nullptr;
    size_t stride = 0;
};

Status locate(const tinygltf::Model& m, int accessorIndex, int viewIndex, size_t offset, size_t count,
              size_t elementSize, size_t tightStride, bool allowStride, Span* out, const std::string& what) {
    if (viewIndex < 0 || size_t(viewIndex) >= m.bufferViews.size())
        return bad(accessorIndex, what + "bufferView " + std::to_string(viewIndex) + " does not exist");
    const tinygltf::BufferView& view = m.bufferViews[size_t(viewIndex)];
    const std::string viewName = "bufferViews[" + std::to_string(viewIndex) + "]";
    if (view.buffer < 0 || size_t(view.buffer) >= m.buffers.size())
        return bad(accessorIndex, viewName + " names buffer " + std::to_string(view.buffer) + ", which does not exist");
    const size_t bufferSize = m.buffers[size_t(view.buffer)].data.size();
    if (view.byteOffset > bufferSize || view.byteLength > bufferSize - view.byteOffset)
        return bad(accessorIndex, viewName + " (offset " + std::to_string(view.byteOffset) + ", length " +
                                      std::to_string(view.byteLength) + ") lies outside its buffer of " +
                                      std::to_string(bufferSize) + " bytes");
    const size_t stride = (allowStride && view.byteStride) ? view.byteStride : tightStride;
    if (stride < elementSize) return bad(accessorIndex, viewName + " byteStride is smaller than one element");
    if (count > 0) {
        // offset + (count - 1) * stride + elementSize <= byteLength, without overflow.
        if (offset > view.byteLength || elementSize > view.byteLength - offset ||
            (count - 1) > (view.byteLength - offset - elementSize) / stride)
            return bad(accessorIndex, what + std::to_string(count) + " elements do not fit in " + viewName + " (" +
                                          std::to_string(view.byteLength) + " bytes)");
    }
    out->data = m.buffers[size_t(view.buffer)].data.data() + view.byteOffset + offset;
    out->stride = stride;
    return Status::success();
}

float readComponent(const uint8_t* p, int componentType, bool normalized) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: { float v; std::memcpy(&v, p, 4); return v; }
        case TINYGLTF_COMPONENT_TYPE_BYTE: { const float v = float(int8_t(p[0])); return normalized ? std::max(v / 127.0f, -1.0f) : v; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: { const float v = float(p[0]); return normalized ? v / 255.0f : v; }
        case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t s; std::memcpy(&s, p, 2); const float v = float(s); return normalized ? std::max(v / 32767.0f, -1.0f) : v; }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t s; std::memcpy(&s, p, 2); const float v = float(s); return normalized ? v / 65535.0f : v; }
        default: { uint32_t u; std::memcpy(&u, p, 4); return float(u); }
    }
}

uint32_t readIndex(const uint8_t* p, int componentType) {
    switch (componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return p[0];
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t s; std::memcpy(&s, p, 2); return s; }
        default: { uint32_t u; std::memcpy(&u, p, 4); return u; }
    }
}

Status checkAccessor(const tinygltf::Model& m, int index, const tinygltf::Accessor** out) {
    if (index < 0 || size_t(index) >= m.accessors.size())
        return Status::error(StatusCode::kBadInput, where(index) + " does not exist");
    *out = &m.accessors[size_t(index)];
    if (componentSize((*out)->componentType) == 0) return bad(index, "invalid componentType");
    if (numComponents((*out)->type) == 0) return bad(index, "type must be SCALAR or VEC2..VEC4 here");
    return Status::success();
}

// Applies `fn(elementIndex, bytePointer)` to each element, dense part then sparse substitutions.
template <class Fn>
Status forEachElement(const tinygltf::Model& m, int index, const tinygltf::Accessor& a, size_t elementSize,
                      size_t maxDenseWithoutView, Fn&& fn, bool* hasData) {
    *hasData = a.bufferView >= 0;
    if (a.bufferView >= 0) {
        Span span;
        if (Status s = locate(m, index, a.bufferView, a.byteOffset, a.count, elementSize, elementSize, true, &span, "");
            !s.ok())
            return s;
        for (size_t i = 0; i < a.count; ++i) fn(i, span.data + i * span.stride);
    } else if (a.count > maxDenseWithoutView) {
        return bad(index, "has no bufferView and " + std::to_string(a.count) + " elements: more than the file can hold");
    }
    if (a.sparse.isSparse) {
        const size_t n = size_t(std::max(a.sparse.count, 0));
        if (n > a.count) return bad(index, "sparse.count exceeds count");
        const int idxType = a.sparse.indices.componentType;
        if (idxType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && idxType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            idxType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
            return bad(index, "sparse.indices.componentType must be an unsigned integer type");
        const size_t idxSize = size_t(componentSize(idxType));
        Span idx, val;
        if (Status s = locate(m, index, a.sparse.indices.bufferView, size_t(std::max(a.sparse.indices.byteOffset, 0)), n,
                              idxSize, idxSize, false, &idx, "sparse.indices: ");
            !s.ok())
            return s;
        if (Status s = locate(m, index, a.sparse.values.bufferView, size_t(std::max(a.sparse.values.byteOffset, 0)), n,
                              elementSize, elementSize, false, &val, "sparse.values: ");
            !s.ok())
            return s;
        for (size_t i = 0; i < n; ++i) {
            const uint32_t target = readIndex(idx.data + i * idx.stride, idxType);
            if (target >= a.count) return bad(index, "sparse index " + std::to_string(target) + " is out of range");
            fn(target, val.data + i * val.stride);
        }
        *hasData = true;
    }
    return Status::success();
}

// The dense part must fit its bufferView; checked before the output is allocated.
Status checkDense(const tinygltf::Model& m, int index, const tinygltf::Accessor& a, size_t elementSize) {
    if (a.bufferView < 0) return Status::success();
    Span span;
    return locate(m, index, a.bufferView, a.byteOffset, a.count, elementSize, elementSize, true, &span, "");
}

size_t totalBufferBytes(const tinygltf::Model& m) {
    size_t n = 0;
    for (const auto& b : m.buffers) n += b.data.size();
    return n;
}

}  // namespace

Status accessorCount(const tinygltf::Model& m, int index, size_t* count) {
    const tinygltf::Accessor* a = nullptr;
    if (Status s = checkAccessor(m, index, &a); !s.ok()) return s;
    *count = a->count;
    return Status::success();
}

Status readFloats(const tinygltf::Model& m, int index, int components, std::vector<float>* out) {
    const tinygltf::Accessor* a = nullptr;
    if (Status s = checkAccessor(m, index, &a); !s.ok()) return s;
    const int have = numComponents(a->type);
    if (have != components)
        return bad(index, "expected " + std::to_string(components) + " components per element, found " + std::to_string(have));
    const bool isFloat = a->componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
    if (a->componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
        return bad(index, "UNSIGNED_INT is not a valid vertex attribute component type");
    const size_t csize = size_t(componentSize(a->componentType));
    const size_t elementSize = csize * size_t(components);
    // A buffer-less (all-zero or sparse-only) accessor may not outgrow the file's data by much.
    const size_t limit = totalBufferBytes(m) + (size_t(1) << 20);
    if (a->bufferView < 0 && a->count > limit) return bad(index, "has no bufferView and too many elements");
    if (Status s = checkDense(m, index, *a, elementSize); !s.ok()) return s;  // before allocating
    out->assign(a->count * size_t(components), 0.0f);
    bool hasData = false;
    const bool normalized = a->normalized;
    Status s = forEachElement(m, index, *a, elementSize, limit,
                              [&](size_t i, const uint8_t* p) {
                                  for (int c = 0; c < components; ++c)
                                      (*out)[i * size_t(components) + size_t(c)] =
                                          readComponent(p + size_t(c) * csize, a->componentType, normalized && !isFloat);
                              },
                              &hasData);
    return s;
}

Status readIndices(const tinygltf::Model& m, int index, std::vector<uint32_t>* out) {
    const tinygltf::Accessor* a = nullptr;
    if (Status s = checkAccessor(m, index, &a); !s.ok()) return s;
    if (a->type != TINYGLTF_TYPE_SCALAR) return bad(index, "indices must be SCALAR");
    const int t = a->componentType;
    if (t != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && t != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
        t != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
        return bad(index, "indices must be UNSIGNED_BYTE, UNSIGNED_SHORT or UNSIGNED_INT");
    if (a->bufferView < 0 && !a->sparse.isSparse) return bad(index, "indices need a bufferView");
    const size_t limit = totalBufferBytes(m) + (size_t(1) << 20);
    if (a->bufferView < 0 && a->count > limit) return bad(index, "has no bufferView and too many elements");
    if (Status s = checkDense(m, index, *a, size_t(componentSize(t))); !s.ok()) return s;  // before allocating
    out->assign(a->count, 0u);
    bool hasData = false;
    return forEachElement(m, index, *a, size_t(componentSize(t)), limit,
                          [&](size_t i, const uint8_t* p) { (*out)[i] = readIndex(p, t); }, &hasData);
}

}  // namespace obscura::gltf
