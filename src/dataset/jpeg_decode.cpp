// libjpeg decoding with a longjmp error handler and a silent message
// handler (see jpeg_decode.hpp).
#include "dataset/jpeg_decode.hpp"

#include <csetjmp>
#include <cstdio>
#include <cstring>

#include <jpeglib.h>

namespace pushview {
namespace {

// setjmp-safe: everything that changes after setjmp lives here, reached
// through a pointer, never in locals of the function that calls setjmp.
struct JpegRead {
  jpeg_error_mgr err{};
  std::jmp_buf jump{};
  char message[JMSG_LENGTH_MAX] = {0};
  jpeg_decompress_struct cinfo{};
  cv::Mat image;
};

void on_jpeg_error(j_common_ptr cinfo) {
  auto* st = static_cast<JpegRead*>(cinfo->client_data);
  (*cinfo->err->format_message)(cinfo, st->message);
  std::longjmp(st->jump, 1);
}
void on_jpeg_message(j_common_ptr) {}

bool decode(JpegRead* st, const unsigned char* data, std::size_t size) {
  st->cinfo.err = jpeg_std_error(&st->err);
  st->cinfo.client_data = st;
  st->err.error_exit = on_jpeg_error;
  st->err.output_message = on_jpeg_message;
  if (setjmp(st->jump)) {
    jpeg_destroy_decompress(&st->cinfo);
    return false;
  }
  jpeg_create_decompress(&st->cinfo);
  st->cinfo.client_data = st;
  jpeg_mem_src(&st->cinfo, data, static_cast<unsigned long>(size));
  jpeg_read_header(&st->cinfo, TRUE);
  const J_COLOR_SPACE in = st->cinfo.jpeg_color_space;
  if (in == JCS_CMYK || in == JCS_YCCK) {
    std::strcpy(st->message, "CMYK JPEG images are not supported");
    jpeg_destroy_decompress(&st->cinfo);
    return false;
  }
  const bool grey = in == JCS_GRAYSCALE;
  st->cinfo.out_color_space = grey ? JCS_GRAYSCALE : JCS_EXT_BGR;
  jpeg_start_decompress(&st->cinfo);
  st->image.create(int(st->cinfo.output_height), int(st->cinfo.output_width), grey ? CV_8UC1 : CV_8UC3);
  while (st->cinfo.output_scanline < st->cinfo.output_height) {
    JSAMPROW row = st->image.ptr(int(st->cinfo.output_scanline));
    jpeg_read_scanlines(&st->cinfo, &row, 1);
  }
  jpeg_finish_decompress(&st->cinfo);
  jpeg_destroy_decompress(&st->cinfo);
  return true;
}

}  // namespace

bool jpeg_decode(const unsigned char* data, std::size_t size, cv::Mat& out, std::string& error) {
  JpegRead st;
  if (!decode(&st, data, size)) {
    error = st.message[0] ? st.message : "unknown libjpeg error";
    return false;
  }
  out = st.image;
  return true;
}

}  // namespace pushview
