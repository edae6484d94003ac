#include "odocal/bag/decompress.h"

#include <bzlib.h>
#include <lz4frame.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <memory>

#include "odocal/files.h"
#include "odocal/util/fail.h"

namespace odocal::bag {
namespace {

using internal::Fail;

struct ZstdStreamDeleter {
  void operator()(ZSTD_DStream* stream) const { ZSTD_freeDStream(stream); }
};
using ZstdStream = std::unique_ptr<ZSTD_DStream, ZstdStreamDeleter>;

struct Lz4ContextDeleter {
  void operator()(LZ4F_dctx* context) const {
    LZ4F_freeDecompressionContext(context);
  }
};

struct FileCloser {
  void operator()(std::FILE* file) const { std::fclose(file); }
};
using File = std::unique_ptr<std::FILE, FileCloser>;

std::string TooLarge(uint64_t declared) {
  return "decompresses to more than the " + std::to_string(declared) +
         " bytes declared (corrupt, or a decompression bomb)";
}

std::string BeyondLimit(uint64_t limit) {
  return "decompresses to more than the limit of " + std::to_string(limit) +
         " bytes (corrupt, or a decompression bomb)";
}

// Decompresses zstd 'input' into 'output' (its size is the capacity) and
// sets '*produced'; stops when the output is full.
bool ZstdInto(const uint8_t* input,
              size_t input_size,
              uint8_t* output,
              size_t capacity,
              size_t* produced,
              bool* finished,
              std::string* error) {
  ZstdStream stream(ZSTD_createDStream());
  if (stream == nullptr) return Fail(error, "zstd: out of memory");
  ZSTD_inBuffer in{input, input_size, 0};
  ZSTD_outBuffer out{output, capacity, 0};
  size_t status = 1;
  while (in.pos < in.size && out.pos < out.size) {
    status = ZSTD_decompressStream(stream.get(), &out, &in);
    if (ZSTD_isError(status)) {
      return Fail(error, std::string("zstd: ") + ZSTD_getErrorName(status));
    }
  }
  // Flush what the decoder still holds for input already consumed.
  while (status != 0 && out.pos < out.size) {
    const size_t before = out.pos;
    status = ZSTD_decompressStream(stream.get(), &out, &in);
    if (ZSTD_isError(status)) {
      return Fail(error, std::string("zstd: ") + ZSTD_getErrorName(status));
    }
    if (out.pos == before) break;
  }
  *produced = out.pos;
  *finished = status == 0 && in.pos == in.size;
  return true;
}

bool ZstdExact(const uint8_t* input,
               size_t input_size,
               uint64_t expected_size,
               std::vector<uint8_t>* output,
               std::string* error) {
  // One byte more than declared, to see an overflow.
  output->resize(static_cast<size_t>(expected_size) + 1);
  size_t produced = 0;
  bool finished = false;
  if (!ZstdInto(input,
                input_size,
                output->data(),
                output->size(),
                &produced,
                &finished,
                error)) {
    return false;
  }
  if (produced > expected_size) return Fail(error, TooLarge(expected_size));
  if (!finished || produced != expected_size) {
    return Fail(error,
                "zstd: truncated data (" + std::to_string(produced) + " of " +
                    std::to_string(expected_size) + " declared bytes)");
  }
  output->resize(produced);
  return true;
}

// Decompresses frames of unknown size into an output that doubles as
// needed, up to 'max_size' bytes.
bool ZstdGrowing(const uint8_t* input,
                 size_t input_size,
                 uint64_t max_size,
                 std::vector<uint8_t>* output,
                 std::string* error) {
  ZstdStream stream(ZSTD_createDStream());
  if (stream == nullptr) return Fail(error, "zstd: out of memory");
  ZSTD_inBuffer in{input, input_size, 0};
  output->resize(std::min<uint64_t>(max_size + 1, 4 * input_size + 4096));
  size_t produced = 0;
  size_t status = 1;
  for (;;) {
    ZSTD_outBuffer out{output->data(), output->size(), produced};
    status = ZSTD_decompressStream(stream.get(), &out, &in);
    if (ZSTD_isError(status)) {
      return Fail(error, std::string("zstd: ") + ZSTD_getErrorName(status));
    }
    produced = out.pos;
    if (produced > max_size) return Fail(error, BeyondLimit(max_size));
    if (status == 0 && in.pos == in.size) break;
    if (out.pos < out.size && in.pos == in.size) {
      return Fail(error, "zstd: truncated data");
    }
    if (out.pos == out.size) {
      output->resize(std::min<uint64_t>(max_size + 1, 2 * output->size()));
    }
  }
  output->resize(produced);
  return true;
}

bool Lz4Exact(const uint8_t* input,
              size_t input_size,
              uint64_t expected_size,
              std::vector<uint8_t>* output,
              std::string* error) {
  LZ4F_dctx* raw = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) {
    return Fail(error, "lz4: out of memory");
  }
  std::unique_ptr<LZ4F_dctx, Lz4ContextDeleter> context(raw);
  output->resize(static_cast<size_t>(expected_size) + 1);
  size_t in_pos = 0;
  size_t out_pos = 0;
  size_t status = 1;
  while (in_pos < input_size && out_pos < output->size()) {
    size_t out_n = output->size() - out_pos;
    size_t in_n = input_size - in_pos;
    status = LZ4F_decompress(context.get(),
                             output->data() + out_pos,
                             &out_n,
                             input + in_pos,
                             &in_n,
                             nullptr);
    if (LZ4F_isError(status)) {
      return Fail(error, std::string("lz4: ") + LZ4F_getErrorName(status));
    }
    if (in_n == 0 && out_n == 0) break;
    in_pos += in_n;
    out_pos += out_n;
  }
  if (out_pos > expected_size) return Fail(error, TooLarge(expected_size));
  if (status != 0 || out_pos != expected_size) {
    return Fail(error,
                "lz4: truncated data (" + std::to_string(out_pos) + " of " +
                    std::to_string(expected_size) + " declared bytes)");
  }
  output->resize(out_pos);
  return true;
}

bool Bz2Exact(const uint8_t* input,
              size_t input_size,
              uint64_t expected_size,
              std::vector<uint8_t>* output,
              std::string* error) {
  if (input_size > UINT32_MAX || expected_size >= UINT32_MAX) {
    return Fail(error, "bz2: chunk larger than 4 GiB");
  }
  output->resize(static_cast<size_t>(expected_size) + 1);
  unsigned int produced = static_cast<unsigned int>(output->size());
  const int status = BZ2_bzBuffToBuffDecompress(
      reinterpret_cast<char*>(output->data()),
      &produced,
      const_cast<char*>(reinterpret_cast<const char*>(input)),
      static_cast<unsigned int>(input_size),
      /*small=*/0,
      /*verbosity=*/0);
  if (status == BZ_OUTBUFF_FULL ||
      (status == BZ_OK && produced > expected_size)) {
    return Fail(error, TooLarge(expected_size));
  }
  if (status != BZ_OK) {
    return Fail(error,
                "bz2: corrupt or truncated data (error " +
                    std::to_string(status) + ")");
  }
  if (produced != expected_size) {
    return Fail(error,
                "bz2: " + std::to_string(produced) + " bytes, " +
                    std::to_string(expected_size) + " declared");
  }
  output->resize(produced);
  return true;
}

}  // namespace

const char* CodecName(Codec codec) {
  switch (codec) {
    case Codec::kNone:
      return "none";
    case Codec::kZstd:
      return "zstd";
    case Codec::kLz4Frame:
      return "lz4";
    case Codec::kBz2:
      return "bz2";
  }
  return "unknown";
}

bool DecompressExact(Codec codec,
                     const uint8_t* input,
                     size_t input_size,
                     uint64_t expected_size,
                     std::vector<uint8_t>* output,
                     std::string* error) {
  switch (codec) {
    case Codec::kNone:
      if (input_size != expected_size) {
        return Fail(error,
                    std::to_string(input_size) + " bytes, " +
                        std::to_string(expected_size) + " declared");
      }
      output->assign(input, input + input_size);
      return true;
    case Codec::kZstd:
      return ZstdExact(input, input_size, expected_size, output, error);
    case Codec::kLz4Frame:
      return Lz4Exact(input, input_size, expected_size, output, error);
    case Codec::kBz2:
      return Bz2Exact(input, input_size, expected_size, output, error);
  }
  return Fail(error, "unknown compression");
}

bool DecompressZstdBounded(const uint8_t* input,
                           size_t input_size,
                           uint64_t max_size,
                           std::vector<uint8_t>* output,
                           std::string* error) {
  const unsigned long long declared =  // NOLINT(runtime/int): zstd's type.
      ZSTD_getFrameContentSize(input, input_size);
  if (declared == ZSTD_CONTENTSIZE_ERROR) {
    return Fail(error, "zstd: not a zstd frame");
  }
  if (declared != ZSTD_CONTENTSIZE_UNKNOWN) {
    if (declared > max_size) {
      return Fail(error,
                  "zstd: declares " + std::to_string(declared) +
                      " bytes, more than the limit of " +
                      std::to_string(max_size) +
                      " (corrupt, or a decompression bomb)");
    }
    if (ZSTD_findFrameCompressedSize(input, input_size) == input_size) {
      return ZstdExact(input, input_size, declared, output, error);
    }
  }
  return ZstdGrowing(input, input_size, max_size, output, error);
}

bool DecompressZstdFile(const std::filesystem::path& input,
                        const std::filesystem::path& output,
                        uint64_t max_size,
                        std::string* error) {
  // util's open: a FIFO or a device is refused, not read forever.
  InputFile input_file;
  std::string open_error;
  if (!OpenInputFile(input.string(),
                     std::numeric_limits<uint64_t>::max(),
                     /*directory_allowed=*/false,
                     &input_file,
                     &open_error)) {
    return Fail(error, open_error.substr(input.string().size() + 2));
  }
  File in(::fdopen(input_file.fd, "rb"));
  if (in == nullptr) {
    ::close(input_file.fd);
    return Fail(error, "cannot open for reading");
  }
  File out(std::fopen(output.c_str(), "wb"));
  if (out == nullptr) {
    return Fail(error, "cannot write the temporary file " + output.string());
  }
  ZstdStream stream(ZSTD_createDStream());
  if (stream == nullptr) return Fail(error, "zstd: out of memory");
  std::vector<uint8_t> in_buffer(ZSTD_DStreamInSize());
  std::vector<uint8_t> out_buffer(ZSTD_DStreamOutSize());
  uint64_t written = 0;
  size_t status = 1;
  bool any_input = false;
  for (;;) {
    const size_t n =
        std::fread(in_buffer.data(), 1, in_buffer.size(), in.get());
    if (n == 0) break;
    any_input = true;
    ZSTD_inBuffer in_view{in_buffer.data(), n, 0};
    // Also call again while the output filled up: the decoder may hold more.
    bool output_full = false;
    while (in_view.pos < in_view.size || output_full) {
      ZSTD_outBuffer out_view{out_buffer.data(), out_buffer.size(), 0};
      status = ZSTD_decompressStream(stream.get(), &out_view, &in_view);
      if (ZSTD_isError(status)) {
        return Fail(error, std::string("zstd: ") + ZSTD_getErrorName(status));
      }
      written += out_view.pos;
      if (written > max_size) return Fail(error, BeyondLimit(max_size));
      if (std::fwrite(out_buffer.data(), 1, out_view.pos, out.get()) !=
          out_view.pos) {
        return Fail(error,
                    "cannot write the temporary file " + output.string() +
                        " (disk full?)");
      }
      output_full = out_view.pos == out_view.size;
    }
  }
  if (std::ferror(in.get()) != 0) return Fail(error, "read error");
  if (!any_input || status != 0) return Fail(error, "zstd: truncated data");
  if (std::fflush(out.get()) != 0) {
    return Fail(error, "cannot write the temporary file " + output.string());
  }
  return true;
}

}  // namespace odocal::bag
