// zlib streams of .scm chunks: written with zlib (or libdeflate), read with libdeflate.
#include "format/deflate.h"

#include "core/parallel.h"
#include "scm/core/error.h"

#include <libdeflate.h>
#include <zlib.h>

#include <memory>
#include <new>

namespace scm {

namespace {

/// One variant of the search: libdeflate's level 12, or zlib at the given
/// level with one strategy, with or without blocks ended at block_starts.
struct DeflateVariant {
  bool libdeflate = false;
  int strategy = Z_DEFAULT_STRATEGY;
  bool split = false;
};

std::vector<std::uint8_t> deflate_variant(const std::vector<std::uint8_t>& raw, int zlib_level,
                                          const std::vector<std::size_t>& block_starts, const DeflateVariant& v) {
  if (v.libdeflate) {
    const std::unique_ptr<libdeflate_compressor, void (*)(libdeflate_compressor*)> deflater(
        libdeflate_alloc_compressor(12), libdeflate_free_compressor);
    if (!deflater) throw Error(ErrorCode::NumericalFailure, "libdeflate could not start compressing a chunk");
    std::vector<std::uint8_t> out(libdeflate_zlib_compress_bound(deflater.get(), raw.size()));
    out.resize(libdeflate_zlib_compress(deflater.get(), raw.data(), raw.size(), out.data(), out.size()));
    if (out.empty()) throw Error(ErrorCode::NumericalFailure, "libdeflate could not compress a chunk");
    out.shrink_to_fit();  // up to nine variants are held at once: not at their bound's size
    return out;
  }
  z_stream z{};
  if (deflateInit2(&z, zlib_level, Z_DEFLATED, 15, 9, v.strategy) != Z_OK)
    throw Error(ErrorCode::NumericalFailure, "zlib could not start compressing a chunk");
  std::vector<std::uint8_t> out(deflateBound(&z, static_cast<uLong>(raw.size())) + 16 * block_starts.size());
  z.next_out = out.data();
  z.avail_out = static_cast<uInt>(out.size());
  std::size_t at = 0;
  int done = Z_OK;
  std::vector<std::size_t> ends;
  if (v.split)
    for (const std::size_t b : block_starts)
      if (b > 0 && b < raw.size()) ends.push_back(b);
  ends.push_back(raw.size());
  for (std::size_t i = 0; i < ends.size(); ++i) {
    if (ends[i] <= at && i + 1 < ends.size()) continue;
    z.next_in = const_cast<Bytef*>(raw.data() + at);
    z.avail_in = static_cast<uInt>(ends[i] - at);
    done = deflate(&z, i + 1 < ends.size() ? Z_BLOCK : Z_FINISH);
    at = ends[i];
    if (done == Z_STREAM_ERROR || (i + 1 < ends.size() && z.avail_in != 0)) break;
  }
  out.resize(z.total_out);
  out.shrink_to_fit();
  deflateEnd(&z);
  if (done != Z_STREAM_END) throw Error(ErrorCode::NumericalFailure, "zlib could not compress a chunk");
  return out;
}

/// From this size on, zlib's string matching (the default and filtered
/// strategies) is left out when libdeflate's level 12 runs: its optimal
/// parsing does better, and of the 180 chunks of the corpus's default files
/// (lossless and 12 bits), the 39 of 64 KiB or more never got their
/// smallest stream from zlib's matching, which took three quarters of the
/// search's time (a 15.8 MB level: 3.8 of 5.0 CPU seconds). Below it, it
/// wins a few bytes now and then.
constexpr std::size_t kLibdeflateParsesBetter = std::size_t{64} << 10;

}  // namespace

std::vector<std::uint8_t> smallest_deflate(const std::vector<std::uint8_t>& raw, int zlib_level,
                                           const std::vector<std::size_t>& block_starts, int threads) {
  std::vector<DeflateVariant> variants;
  const bool libdeflate = zlib_level >= 9;
  if (libdeflate) variants.push_back({true, Z_DEFAULT_STRATEGY, false});
  for (const int strategy : {Z_DEFAULT_STRATEGY, Z_FILTERED, Z_HUFFMAN_ONLY, Z_RLE}) {
    const bool string_matching = strategy == Z_DEFAULT_STRATEGY || strategy == Z_FILTERED;
    if (string_matching && libdeflate && raw.size() >= kLibdeflateParsesBetter) continue;
    for (const bool split : {false, true})
      if (!split || !block_starts.empty()) variants.push_back({false, strategy, split});
  }
  std::vector<std::vector<std::uint8_t>> out(variants.size());
  parallel_for(variants.size(), threads,
               [&](std::size_t i) { out[i] = deflate_variant(raw, zlib_level, block_starts, variants[i]); });
  // The first of the smallest, as a search one variant at a time would keep.
  std::size_t best = 0;
  for (std::size_t i = 1; i < out.size(); ++i)
    if (out[i].size() < out[best].size()) best = i;
  return std::move(out[best]);
}

InflateResult inflate_zlib(const std::uint8_t* stored, std::size_t stored_size, std::uint8_t* out, std::size_t raw_size,
                           std::size_t& unused) {
  const std::unique_ptr<libdeflate_decompressor, void (*)(libdeflate_decompressor*)> inflater(
      libdeflate_alloc_decompressor(), libdeflate_free_decompressor);
  if (!inflater) throw std::bad_alloc();
  std::size_t consumed = 0;
  const libdeflate_result z =
      libdeflate_zlib_decompress_ex(inflater.get(), stored, stored_size, out, raw_size, &consumed, nullptr);
  unused = 0;
  if (z != LIBDEFLATE_SUCCESS) return InflateResult::BadStream;
  unused = stored_size - consumed;
  return consumed != stored_size ? InflateResult::BytesAfter : InflateResult::Ok;
}

}  // namespace scm
