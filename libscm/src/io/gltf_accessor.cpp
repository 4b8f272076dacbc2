#include "gltf_accessor.h"

#include "scm/core/error.h"

#include <algorithm>
#include <cstring>

namespace scm::io_detail::gltf {

namespace {

/// More elements than any mesh the remesher takes (indices are int): an
/// accessor beyond it is refused before its values are allocated, also
/// when no bufferView bounds it (all zeros, or sparse).
constexpr std::size_t kMaxElements = std::size_t(1) << 26;

/// An accessor without a bufferView (zeros, perhaps replaced by sparse
/// values) is bounded by no data in the file: a tighter limit keeps a small
/// file from asking for a large allocation.
constexpr std::size_t kMaxElementsWithoutData = std::size_t(1) << 20;

[[noreturn]] void fail(const std::string& path, int index, const std::string& role, const std::string& what) {
  throw Error(ErrorCode::Io, path + ": accessor " + std::to_string(index) + " (" + role + "): " + what);
}

int components_of(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR: return 1;
    case TINYGLTF_TYPE_VEC2: return 2;
    case TINYGLTF_TYPE_VEC3: return 3;
    case TINYGLTF_TYPE_VEC4: return 4;
    default: return 0;
  }
}

template <typename T>
T load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

/// Integer components of an index or sparse-index array.
std::uint32_t index_value(const std::uint8_t* p, int component_type) {
  switch (component_type) {
    case kUnsignedByte: return *p;
    case kUnsignedShort: return load<std::uint16_t>(p);
    default: return load<std::uint32_t>(p);
  }
}

bool is_index_type(int component_type) {
  return component_type == kUnsignedByte || component_type == kUnsignedShort || component_type == kUnsignedInt;
}

const tinygltf::Accessor& accessor_at(const tinygltf::Model& model, int index, const std::string& role,
                                      const std::string& path) {
  if (index < 0 || static_cast<std::size_t>(index) >= model.accessors.size())
    fail(path, index, role, "there is no such accessor (the file has " + std::to_string(model.accessors.size()) + ")");
  const tinygltf::Accessor& a = model.accessors[index];
  if (a.count > kMaxElements)
    fail(path, index, role,
         std::to_string(a.count) + " elements, more than the limit of " + std::to_string(kMaxElements));
  if (a.bufferView < 0 && a.count > kMaxElementsWithoutData)
    fail(path, index, role,
         std::to_string(a.count) + " elements and no bufferView: more than the limit of " +
             std::to_string(kMaxElementsWithoutData) + " for an accessor with no data behind it");
  return a;
}

/// The accessor's dense elements: where element i starts (data + i * stride),
/// or data == nullptr when it has no bufferView (all zeros).
struct DenseLayout {
  const std::uint8_t* data = nullptr;
  std::size_t stride = 0;
};

DenseLayout dense_layout(const tinygltf::Model& model, const tinygltf::Accessor& a, int index, std::size_t element_size,
                         const std::string& role, const std::string& path) {
  DenseLayout layout;
  if (a.bufferView < 0) return layout;
  if (static_cast<std::size_t>(a.bufferView) >= model.bufferViews.size())
    fail(path, index, role, "bufferView " + std::to_string(a.bufferView) + " does not exist");
  const tinygltf::BufferView& view = model.bufferViews[a.bufferView];
  layout.stride = view.byteStride ? view.byteStride : element_size;
  if (layout.stride < element_size)
    fail(path, index, role,
         "byteStride " + std::to_string(view.byteStride) + " of bufferView " + std::to_string(a.bufferView) +
             " is smaller than an element (" + std::to_string(element_size) + " bytes)");
  // count <= kMaxElements and stride <= 252 (tinygltf checks it): no overflow.
  const std::size_t span = a.count == 0 ? 0 : layout.stride * (a.count - 1) + element_size;
  layout.data = buffer_view_bytes(model, a.bufferView, a.byteOffset, span,
                                  "accessor " + std::to_string(index) + " (" + role + ")", path);
  return layout;
}

}  // namespace

int component_size(int component_type) {
  switch (component_type) {
    case kByte:
    case kUnsignedByte: return 1;
    case kShort:
    case kUnsignedShort: return 2;
    case kUnsignedInt:
    case kFloat: return 4;
    default: return 0;
  }
}

double component_value(const std::uint8_t* p, int component_type, bool normalized) {
  switch (component_type) {
    case kByte: {
      const double c = load<std::int8_t>(p);
      return normalized ? std::max(c / 127.0, -1.0) : c;
    }
    case kUnsignedByte: return normalized ? *p / 255.0 : *p;
    case kShort: {
      const double c = load<std::int16_t>(p);
      return normalized ? std::max(c / 32767.0, -1.0) : c;
    }
    case kUnsignedShort: {
      const double c = load<std::uint16_t>(p);
      return normalized ? c / 65535.0 : c;
    }
    case kUnsignedInt: {
      const double c = load<std::uint32_t>(p);
      return normalized ? c / 4294967295.0 : c;
    }
    default: return load<float>(p);
  }
}

const std::uint8_t* buffer_view_bytes(const tinygltf::Model& model, int index, std::size_t offset, std::size_t length,
                                      const std::string& what, const std::string& path) {
  auto fail_view = [&](const std::string& problem) { throw Error(ErrorCode::Io, path + ": " + what + ": " + problem); };
  if (index < 0 || static_cast<std::size_t>(index) >= model.bufferViews.size())
    fail_view("bufferView " + std::to_string(index) + " does not exist");
  const tinygltf::BufferView& view = model.bufferViews[index];
  const std::string name = "bufferView " + std::to_string(index);
  if (view.buffer < 0 || static_cast<std::size_t>(view.buffer) >= model.buffers.size())
    fail_view(name + " names buffer " + std::to_string(view.buffer) + ", which does not exist");
  const std::size_t buffer_size = model.buffers[view.buffer].data.size();
  if (view.byteOffset > buffer_size || view.byteLength > buffer_size - view.byteOffset)
    fail_view(name + " (bytes " + std::to_string(view.byteOffset) + " + " + std::to_string(view.byteLength) +
              ") reaches past the end of buffer " + std::to_string(view.buffer) + " (" + std::to_string(buffer_size) +
              " bytes)");
  if (offset > view.byteLength || length > view.byteLength - offset)
    fail_view("needs bytes " + std::to_string(offset) + " .. " + std::to_string(offset + length) + " of " + name +
              ", which has " + std::to_string(view.byteLength));
  return model.buffers[view.buffer].data.data() + view.byteOffset + offset;
}

AccessorValues read_accessor(const tinygltf::Model& model, int index, const std::string& role,
                             const std::string& path) {
  const tinygltf::Accessor& a = accessor_at(model, index, role, path);
  const int components = components_of(a.type);
  if (components == 0) fail(path, index, role, "a matrix accessor where a scalar or vector is needed");
  const int size = component_size(a.componentType);
  if (size == 0) fail(path, index, role, "component type " + std::to_string(a.componentType) + " is not allowed here");
  const std::size_t element_size = static_cast<std::size_t>(size) * components;
  const DenseLayout dense = dense_layout(model, a, index, element_size, role, path);

  AccessorValues out;
  out.count = a.count;
  out.components = components;
  out.values.assign(a.count * components, 0.0);
  if (dense.data)
    for (std::size_t i = 0; i < a.count; ++i)
      for (int c = 0; c < components; ++c)
        out.values[i * components + c] =
            component_value(dense.data + i * dense.stride + c * size, a.componentType, a.normalized);

  if (!a.sparse.isSparse) return out;
  // Sparse: `count` (index, value) pairs replace elements; both arrays are
  // tightly packed in their bufferViews.
  const auto& sparse = a.sparse;
  if (sparse.count < 0 || static_cast<std::size_t>(sparse.count) > a.count)
    fail(path, index, role,
         "sparse count " + std::to_string(sparse.count) + " is outside 0 .. " + std::to_string(a.count));
  if (!is_index_type(sparse.indices.componentType))
    fail(path, index, role,
         "sparse indices have component type " + std::to_string(sparse.indices.componentType) +
             " (must be unsigned byte, short or int)");
  if (sparse.indices.byteOffset < 0 || sparse.values.byteOffset < 0)
    fail(path, index, role, "a negative sparse byteOffset");
  const std::size_t n = static_cast<std::size_t>(sparse.count);
  const int index_size = component_size(sparse.indices.componentType);
  const std::string what = "accessor " + std::to_string(index) + " (" + role + ")";
  const std::uint8_t* indices = buffer_view_bytes(model, sparse.indices.bufferView, sparse.indices.byteOffset,
                                                  n * index_size, what + " sparse indices", path);
  const std::uint8_t* values = buffer_view_bytes(model, sparse.values.bufferView, sparse.values.byteOffset,
                                                 n * element_size, what + " sparse values", path);
  for (std::size_t k = 0; k < n; ++k) {
    const std::uint32_t target = index_value(indices + k * index_size, sparse.indices.componentType);
    if (target >= a.count)
      fail(path, index, role,
           "sparse index " + std::to_string(target) + " is outside its " + std::to_string(a.count) + " elements");
    for (int c = 0; c < components; ++c)
      out.values[target * components + c] =
          component_value(values + k * element_size + c * size, a.componentType, a.normalized);
  }
  return out;
}

std::vector<std::uint32_t> read_indices(const tinygltf::Model& model, int index, const std::string& role,
                                        const std::string& path) {
  const tinygltf::Accessor& a = accessor_at(model, index, role, path);
  if (a.type != TINYGLTF_TYPE_SCALAR) fail(path, index, role, "indices must be SCALAR");
  if (!is_index_type(a.componentType))
    fail(path, index, role,
         "indices have component type " + std::to_string(a.componentType) + " (must be unsigned byte, short or int)");
  if (a.sparse.isSparse) {
    // Rare but allowed: the general reader gives unsigned integers exactly.
    const AccessorValues v = read_accessor(model, index, role, path);
    return std::vector<std::uint32_t>(v.values.begin(), v.values.end());
  }
  const int size = component_size(a.componentType);
  const DenseLayout dense = dense_layout(model, a, index, size, role, path);
  std::vector<std::uint32_t> out(a.count, 0);
  if (dense.data)
    for (std::size_t i = 0; i < a.count; ++i) out[i] = index_value(dense.data + i * dense.stride, a.componentType);
  return out;
}

}  // namespace scm::io_detail::gltf
