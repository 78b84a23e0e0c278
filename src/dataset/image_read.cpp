// Untrusted image decoding (see image_read.hpp). PNG is decoded with libpng
// directly rather than through cv::imread: OpenCV installs libpng's default
// handlers, which print "libpng error: ..." / "libpng warning: ..." lines on
// stderr before the caller's own error. Here the error handler stores the
// message and longjmps back; warnings (ancillary-chunk CRCs, unknown chunks)
// are dropped, since the image then decodes or an error follows. JPEG goes
// through libjpeg the same way (jpeg_decode.hpp).
#include "dataset/image_read.hpp"

#include <csetjmp>
#include <cstdlib>
#include <cstring>
#include <vector>

#include <png.h>
#include <opencv2/imgproc.hpp>

#include "core/input_error.hpp"
#include "dataset/input_file.hpp"
#include "dataset/jpeg_decode.hpp"

namespace pushview {
namespace {

// Larger files than this are refused before reading (a 64 Mpx 16-bit RGBA
// PNG stored uncompressed is ~512 MiB).
constexpr std::size_t kMaxImageFileBytes = std::size_t(1) << 30;

uint32_t be32(const unsigned char* p) {
  return (uint32_t(p[0]) << 24) | (uint32_t(p[1]) << 16) | (uint32_t(p[2]) << 8) | uint32_t(p[3]);
}

bool is_png(const std::string& b) { return b.size() >= 8 && png_sig_cmp(reinterpret_cast<png_const_bytep>(b.data()), 0, 8) == 0; }
bool is_jpeg(const std::string& b) {
  return b.size() >= 3 && uint8_t(b[0]) == 0xFF && uint8_t(b[1]) == 0xD8 && uint8_t(b[2]) == 0xFF;
}

// JPEG: walk the marker segments to the first start-of-frame (SOF0..SOF15
// except DHT/JPG/DAC), which holds height then width.
bool jpeg_size(const std::string& b, ImageHeader& h) {
  const auto* p = reinterpret_cast<const unsigned char*>(b.data());
  std::size_t i = 2;
  while (i + 4 <= b.size()) {
    if (p[i] != 0xFF) return false;
    const unsigned char m = p[i + 1];
    if (m == 0xFF) { ++i; continue; }  // fill byte
    if (m == 0xD8 || (m >= 0xD0 && m <= 0xD7) || m == 0x01) { i += 2; continue; }
    const std::size_t len = (std::size_t(p[i + 2]) << 8) | p[i + 3];
    if (len < 2) return false;
    if (m >= 0xC0 && m <= 0xCF && m != 0xC4 && m != 0xC8 && m != 0xCC) {
      if (i + 9 > b.size()) return false;
      h.height = (int(p[i + 5]) << 8) | p[i + 6];
      h.width = (int(p[i + 7]) << 8) | p[i + 8];
      return true;
    }
    i += 2 + len;
  }
  return false;
}

std::string size_text(const ImageHeader& h) { return std::to_string(h.width) + "x" + std::to_string(h.height); }

// PNG: every chunk's declared length must fit in what is left of the file
// (its 12 bytes of length, type and CRC included); libpng would otherwise
// allocate the declared length first (a 100-byte file declaring a 1.9 GB
// chunk) before finding the file short. A file that ends between chunks is
// left to libpng, which reports it as truncated.
void check_png_chunk_lengths(const std::string& b, const std::string& origin) {
  const auto* p = reinterpret_cast<const unsigned char*>(b.data());
  std::size_t pos = 8;
  while (pos + 8 <= b.size()) {
    const uint32_t len = be32(p + pos);
    const std::size_t left = b.size() - pos;
    if (len > 0x7fffffffu || std::size_t(len) + 12 > left)
      throw InputError(origin, "corrupt PNG: a chunk declares " + std::to_string(len) + " bytes where the file has " +
                                   std::to_string(left >= 12 ? left - 12 : 0) + " left (re-export the image)");
    if (std::memcmp(p + pos + 4, "IEND", 4) == 0) return;
    pos += std::size_t(len) + 12;
  }
}

// --- libpng, setjmp-safe: everything that changes after setjmp lives in
// this struct (reached through a pointer), never in locals of the function
// that calls setjmp.
struct PngRead {
  const unsigned char* data = nullptr;
  std::size_t size = 0, pos = 0;
  char error[200] = {0};
  cv::Mat image;
  std::vector<png_bytep> rows;
};

void on_png_error(png_structp png, png_const_charp msg) {
  auto* st = static_cast<PngRead*>(png_get_error_ptr(png));
  std::strncpy(st->error, msg ? msg : "unknown error", sizeof st->error - 1);
  png_longjmp(png, 1);
}
void on_png_warning(png_structp, png_const_charp) {}
void on_png_read(png_structp png, png_bytep out, png_size_t n) {
  auto* st = static_cast<PngRead*>(png_get_io_ptr(png));
  if (n > st->size - st->pos) png_error(png, "the file ends early (truncated)");
  std::memcpy(out, st->data + st->pos, n);
  st->pos += n;
}

// Decodes st->data into st->image; false (st->error set) on a libpng error.
bool png_decode(PngRead* st) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, st, on_png_error, on_png_warning);
  if (!png) return std::strcpy(st->error, "out of memory"), false;
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return std::strcpy(st->error, "out of memory"), false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_set_read_fn(png, st, on_png_read);
  png_set_chunk_malloc_max(png, kMaxImageFileBytes);
  png_read_info(png, info);
  const int color = png_get_color_type(png, info);
  const int bits = png_get_bit_depth(png, info);
  // The transformations OpenCV's IMREAD_UNCHANGED applies: palette and
  // low-bit grey expanded to 8 bits, transparency to alpha, 16-bit kept in
  // host order, colour as BGR(A).
  if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color == PNG_COLOR_TYPE_GRAY && bits < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
  if (color == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
  if (bits == 16) png_set_swap(png);
  if (color != PNG_COLOR_TYPE_GRAY) png_set_bgr(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  const int channels = png_get_channels(png, info);
  const int depth = png_get_bit_depth(png, info) == 16 ? CV_16U : CV_8U;
  const int w = int(png_get_image_width(png, info)), h = int(png_get_image_height(png, info));
  st->image.create(h, w, CV_MAKETYPE(depth, channels));
  st->rows.resize(std::size_t(h));
  for (int y = 0; y < h; ++y) st->rows[std::size_t(y)] = st->image.ptr(y);
  png_read_image(png, st->rows.data());
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

}  // namespace

std::size_t max_image_pixels() {
  const char* env = std::getenv("PUSHVIEW_MAX_IMAGE_PIXELS");
  if (!env || !*env) return kDefaultMaxImagePixels;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(env, &end, 10);
  if (*end != '\0' || v == 0 || env[0] == '-')
    throw InputError("PUSHVIEW_MAX_IMAGE_PIXELS", std::string("is \"") + env + "\", not a positive integer");
  return std::size_t(v);
}

ImageHeader read_image_header(const std::string& b, const std::string& origin, std::size_t max_pixels) {
  ImageHeader h;
  if (is_png(b)) {
    const auto* p = reinterpret_cast<const unsigned char*>(b.data());
    if (b.size() < 8 + 8 + 13 || std::memcmp(p + 12, "IHDR", 4) != 0 || be32(p + 8) != 13)
      throw InputError(origin, "corrupt PNG: the IHDR header chunk is missing (re-export the image)");
    const uint32_t w = be32(p + 16), hh = be32(p + 20);
    if (w == 0 || hh == 0 || w > 0x7fffffffu || hh > 0x7fffffffu)
      throw InputError(origin, "corrupt PNG: the header gives a size of " + std::to_string(w) + "x" +
                                   std::to_string(hh));
    h.width = int(w), h.height = int(hh);
  } else if (is_jpeg(b)) {
    if (!jpeg_size(b, h) || h.width == 0 || h.height == 0)
      throw InputError(origin, "corrupt JPEG: no frame header with a size (re-export the image)");
  } else {
    throw InputError(origin, "cannot be decoded as an image: not a PNG (corrupt, or another format)");
  }
  const double pixels = double(h.width) * double(h.height);
  if (pixels > double(max_pixels))
    throw InputError(origin, "is " + size_text(h) + " pixels, more than the limit of " + std::to_string(max_pixels) +
                                 " pixels (raise it with PUSHVIEW_MAX_IMAGE_PIXELS if the image is right)");
  return h;
}

cv::Mat decode_image(const std::string& bytes, const std::string& origin, std::size_t max_pixels) {
  const ImageHeader h = read_image_header(bytes, origin, max_pixels);
  if (is_jpeg(bytes)) {
    cv::Mat img;
    std::string error;
    if (!jpeg_decode(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), img, error))
      throw InputError(origin, "cannot be decoded as a JPEG image (" + error + "); re-export the image");
    if (img.cols != h.width || img.rows != h.height)
      throw InputError(origin, "corrupt JPEG: decoded size differs from the header");
    return img;
  }
  check_png_chunk_lengths(bytes, origin);
  PngRead st;
  st.data = reinterpret_cast<const unsigned char*>(bytes.data());
  st.size = bytes.size();
  if (!png_decode(&st))
    throw InputError(origin, std::string("cannot be decoded as a PNG (corrupt: ") + st.error +
                                 "); re-export or copy the image again");
  if (st.image.cols != h.width || st.image.rows != h.height)
    throw InputError(origin, "corrupt PNG: decoded size differs from the header");
  return st.image;
}

std::string image_type_name(int type) {
  const int depth = CV_MAT_DEPTH(type);
  const char* d = depth == CV_8U ? "8-bit" : depth == CV_16U ? "16-bit" : depth == CV_8S ? "8-bit signed"
                : depth == CV_16S ? "16-bit signed" : depth == CV_32F ? "32-bit float" : "other-depth";
  return std::string(d) + ", " + std::to_string(CV_MAT_CN(type)) + " channel(s)";
}

cv::Mat colour_to_bgr8(const cv::Mat& img, const std::string& path) {
  if (img.type() == CV_8UC3) return img;
  cv::Mat out = img;
  if (out.depth() == CV_16U && (out.channels() == 3 || out.channels() == 4))
    out.convertTo(out, CV_MAKETYPE(CV_8U, out.channels()), 1.0 / 257.0);
  if (out.type() == CV_8UC4) cv::cvtColor(out, out, cv::COLOR_BGRA2BGR);
  if (out.type() != CV_8UC3)
    throw InputError(path, "the colour image must be RGB or RGBA (8 or 16 bits), is " + image_type_name(img.type()) +
                               ": export it as an RGB PNG");
  return out;
}

cv::Mat read_image_file(const std::string& path) {
  const std::size_t cap = max_image_pixels();
  return decode_image(read_file_bytes(path, kMaxImageFileBytes), path, cap);
}

}  // namespace pushview
