// zlib streams of .scm chunks: written with zlib (or libdeflate), read with libdeflate.
#include "format/deflate.h"

#include "scm/core/error.h"

#include <libdeflate.h>
#include <zlib.h>

#include <memory>
#include <new>

namespace scm {

std::vector<std::uint8_t> smallest_deflate(const std::vector<std::uint8_t>& raw, int zlib_level,
                                           const std::vector<std::size_t>& block_starts) {
  std::vector<std::uint8_t> best;
  if (zlib_level >= 9) {
    const std::unique_ptr<libdeflate_compressor, void (*)(libdeflate_compressor*)> deflater(
        libdeflate_alloc_compressor(12), libdeflate_free_compressor);
    if (!deflater) throw Error(ErrorCode::NumericalFailure, "libdeflate could not start compressing a chunk");
    best.resize(libdeflate_zlib_compress_bound(deflater.get(), raw.size()));
    best.resize(libdeflate_zlib_compress(deflater.get(), raw.data(), raw.size(), best.data(), best.size()));
    if (best.empty()) throw Error(ErrorCode::NumericalFailure, "libdeflate could not compress a chunk");
  }
  for (const int strategy : {Z_DEFAULT_STRATEGY, Z_FILTERED, Z_HUFFMAN_ONLY, Z_RLE})
    for (const bool split : {false, true}) {
      if (split && block_starts.empty()) continue;
      z_stream z{};
      if (deflateInit2(&z, zlib_level, Z_DEFLATED, 15, 9, strategy) != Z_OK)
        throw Error(ErrorCode::NumericalFailure, "zlib could not start compressing a chunk");
      std::vector<std::uint8_t> out(deflateBound(&z, static_cast<uLong>(raw.size())) + 16 * block_starts.size());
      z.next_out = out.data();
      z.avail_out = static_cast<uInt>(out.size());
      std::size_t at = 0;
      int done = Z_OK;
      std::vector<std::size_t> ends;
      if (split)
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
      deflateEnd(&z);
      if (done != Z_STREAM_END) throw Error(ErrorCode::NumericalFailure, "zlib could not compress a chunk");
      if (best.empty() || out.size() < best.size()) best = std::move(out);
    }
  return best;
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
