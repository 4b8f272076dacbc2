#include "gltf_material.h"

#include "corner_mesh.h"
#include "scm/core/error.h"
#include "scm/io/image.h"

#include <map>

namespace scm::io_detail::gltf {

namespace {

TextureWrap wrap_mode(int gltf_wrap) {
  switch (gltf_wrap) {
    case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return TextureWrap::ClampToEdge;
    case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return TextureWrap::MirroredRepeat;
    default: return TextureWrap::Repeat;
  }
}

AlphaMode alpha_mode(const std::string& mode) {
  if (mode == "MASK") return AlphaMode::Mask;
  if (mode == "BLEND") return AlphaMode::Blend;
  return AlphaMode::Opaque;
}

std::string quoted_name(const std::string& name) { return name.empty() ? "" : " '" + name + "'"; }

/// Decodes the asset's images on first use; glTF image index -> index in
/// RawMesh::images, or -1 (with one warning) when it cannot be had.
class ImageTable {
 public:
  ImageTable(const tinygltf::Model& model, RawMesh& out) : model_(model), out_(out) {}

  int index_of(int gltf_image) {
    auto known = indices_.find(gltf_image);
    if (known != indices_.end()) return known->second;
    int& index = indices_[gltf_image];
    index = decode(gltf_image);
    return index;
  }

 private:
  int decode(int gltf_image) {
    const std::string what = "image " + std::to_string(gltf_image);
    if (gltf_image < 0 || static_cast<std::size_t>(gltf_image) >= model_.images.size()) {
      out_.warnings.push_back(what + " does not exist: the textures using it are left out");
      return -1;
    }
    const tinygltf::Image& image = model_.images[gltf_image];
    const std::string name = what + quoted_name(image.name) + (image.uri.empty() ? "" : " (" + image.uri + ")");
    if (image.image.empty()) {
      out_.warnings.push_back(name + " could not be loaded: the textures using it are left out");
      return -1;
    }
    try {
      Image decoded = decode_image(std::vector<std::uint8_t>(image.image.begin(), image.image.end()), name);
      decoded.name = !image.name.empty() ? image.name : !image.uri.empty() ? image.uri : what;
      out_.images.push_back(std::move(decoded));
      return static_cast<int>(out_.images.size()) - 1;
    } catch (const Error& e) {
      out_.warnings.push_back(std::string(e.what()) + ": the textures using it are left out");
      return -1;
    }
  }

  const tinygltf::Model& model_;
  RawMesh& out_;
  std::map<int, int> indices_;
};

/// A material's texture slot: the texture's image, sampler and set.
TextureRef texture_ref(const tinygltf::Model& model, int texture, int texcoord, double scale,
                       const tinygltf::ExtensionMap& extensions, const std::string& slot, ImageTable& images,
                       std::vector<std::string>& warnings) {
  TextureRef ref;
  if (texture < 0) return ref;
  if (static_cast<std::size_t>(texture) >= model.textures.size()) {
    warnings.push_back(slot + " uses texture " + std::to_string(texture) + ", which does not exist: left out");
    return ref;
  }
  if (extensions.count("KHR_texture_transform"))
    warnings.push_back(slot +
                       " has a KHR_texture_transform, which is not applied: its texture coordinates are as stored");
  if (texcoord < 0 || texcoord >= io_detail::kMaxTexcoordSets) {
    warnings.push_back(slot + " reads TEXCOORD_" + std::to_string(texcoord) + ", which is not read: left out");
    return ref;
  }
  const tinygltf::Texture& t = model.textures[texture];
  if (t.source < 0) {
    warnings.push_back(slot + " uses texture " + std::to_string(texture) +
                       ", which has no image this reader can decode (PNG or JPEG): left out");
    return ref;
  }
  ref.image = images.index_of(t.source);
  if (ref.image < 0) return ref;
  ref.texcoord = texcoord;
  ref.scale = scale;
  if (t.sampler >= 0 && static_cast<std::size_t>(t.sampler) < model.samplers.size()) {
    ref.wrap_s = wrap_mode(model.samplers[t.sampler].wrapS);
    ref.wrap_t = wrap_mode(model.samplers[t.sampler].wrapT);
  }
  return ref;
}

}  // namespace

bool keep_encoded_image(tinygltf::Image* image, int index, std::string* err, std::string* warn, int, int,
                        const unsigned char* bytes, int size, void* model_pointer) {
  (void)warn;
  const auto* model = static_cast<const tinygltf::Model*>(model_pointer);
  if (image->bufferView >= 0) {
    // tinygltf hands over bufferView bytes without checking the view's range.
    const bool view_ok = static_cast<std::size_t>(image->bufferView) < model->bufferViews.size();
    const tinygltf::BufferView* view = view_ok ? &model->bufferViews[image->bufferView] : nullptr;
    const bool buffer_ok = view && view->buffer >= 0 && static_cast<std::size_t>(view->buffer) < model->buffers.size();
    const std::size_t buffer_size = buffer_ok ? model->buffers[view->buffer].data.size() : 0;
    if (!buffer_ok || view->byteOffset > buffer_size || view->byteLength > buffer_size - view->byteOffset) {
      if (err)
        *err += "image " + std::to_string(index) + ": its bufferView " + std::to_string(image->bufferView) +
                " reaches past the end of its buffer\n";
      return false;
    }
  }
  image->as_is = true;
  image->image.assign(bytes, bytes + (size > 0 ? size : 0));
  return true;
}

void read_materials(const tinygltf::Model& model, RawMesh& out) {
  ImageTable images(model, out);
  for (std::size_t i = 0; i < model.materials.size(); ++i) {
    const tinygltf::Material& m = model.materials[i];
    const std::string name = "material " + std::to_string(i) + quoted_name(m.name);
    Material material;
    material.name = m.name;
    const auto& pbr = m.pbrMetallicRoughness;
    for (std::size_t k = 0; k < 4 && k < pbr.baseColorFactor.size(); ++k)
      material.base_color_factor[k] = pbr.baseColorFactor[k];
    material.metallic_factor = pbr.metallicFactor;
    material.roughness_factor = pbr.roughnessFactor;
    for (std::size_t k = 0; k < 3 && k < m.emissiveFactor.size(); ++k)
      material.emissive_factor[k] = m.emissiveFactor[k];
    material.alpha_mode = alpha_mode(m.alphaMode);
    material.alpha_cutoff = m.alphaCutoff;
    material.double_sided = m.doubleSided;
    auto slot = [&](const char* what) { return name + " " + what; };
    material.base_color = texture_ref(model, pbr.baseColorTexture.index, pbr.baseColorTexture.texCoord, 1.0,
                                      pbr.baseColorTexture.extensions, slot("baseColorTexture"), images, out.warnings);
    material.metallic_roughness =
        texture_ref(model, pbr.metallicRoughnessTexture.index, pbr.metallicRoughnessTexture.texCoord, 1.0,
                    pbr.metallicRoughnessTexture.extensions, slot("metallicRoughnessTexture"), images, out.warnings);
    material.normal = texture_ref(model, m.normalTexture.index, m.normalTexture.texCoord, m.normalTexture.scale,
                                  m.normalTexture.extensions, slot("normalTexture"), images, out.warnings);
    material.occlusion =
        texture_ref(model, m.occlusionTexture.index, m.occlusionTexture.texCoord, m.occlusionTexture.strength,
                    m.occlusionTexture.extensions, slot("occlusionTexture"), images, out.warnings);
    material.emissive = texture_ref(model, m.emissiveTexture.index, m.emissiveTexture.texCoord, 1.0,
                                    m.emissiveTexture.extensions, slot("emissiveTexture"), images, out.warnings);
    out.materials.push_back(std::move(material));
  }
}

}  // namespace scm::io_detail::gltf
