#include "render/png_writer.h"

#include <png.h>
#include <zlib.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace kytoon::render {

namespace {


struct PngError {
  char message[256] = "unknown libpng error";
};

void on_png_error(png_structp png, png_const_charp message) {
  auto* error = static_cast<PngError*>(png_get_error_ptr(png));
  std::snprintf(error->message, sizeof error->message, "%s", message);
  png_longjmp(png, 1);
}

void on_png_warning(png_structp, png_const_charp) {}

// Encodes `rows` into `file`. C-style on purpose: libpng reports errors by longjmp back to the
// setjmp below, so nothing with a destructor may live in this frame. Returns false and fills
// `error` on failure.
bool encode(std::FILE* file, int width, int height, png_bytepp rows, bool alpha, int level,
            PngError* error) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, error, on_png_error,
                                            on_png_warning);
  if (!png) {
    std::snprintf(error->message, sizeof error->message, "png_create_write_struct failed");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    std::snprintf(error->message, sizeof error->message, "png_create_info_struct failed");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 8,
               alpha ? PNG_COLOR_TYPE_RGB_ALPHA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, level);
  png_set_compression_strategy(png, level == 1 ? Z_RLE : Z_DEFAULT_STRATEGY);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, level == 0 ? PNG_FILTER_NONE : PNG_FILTER_SUB);
  png_write_info(png, info);
  if (!alpha) png_set_filler(png, 0, PNG_FILLER_AFTER);  // on write: drop the 4th byte
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}


}  // namespace

std::filesystem::path temporary_name(const std::filesystem::path& path) {
  static std::atomic<unsigned long> counter{0};
  // (Built with append: GCC 12 gives a false -Wrestrict for "." + std::string.)
  std::string name(1, '.');
  name.append(path.filename().string())
      .append(".tmp")
      .append(std::to_string(::getpid()))
      .append("-")
      .append(std::to_string(counter.fetch_add(1)));
  std::filesystem::path tmp = path;
  tmp.replace_filename(name);
  return tmp;
}

void write_png(const std::filesystem::path& path, const Image& image, int compression_level,
               PngChannels channels) {
  const std::string name = "write_png: " + path.string() + ": ";
  if (image.width <= 0 || image.height <= 0 ||
      image.rgba.size() != static_cast<std::size_t>(image.width) * image.height * 4)
    throw std::invalid_argument(name + "image of " + std::to_string(image.width) + " x " +
                                std::to_string(image.height) + " pixels has " +
                                std::to_string(image.rgba.size()) + " bytes");
  if (compression_level < 0 || compression_level > 9)
    throw std::invalid_argument(name + "compression level must be 0..9, got " +
                                std::to_string(compression_level));

  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  for (int y = 0; y < image.height; ++y)
    rows[y] = const_cast<png_bytep>(image.pixel(0, y));  // libpng does not write through them

  const std::filesystem::path tmp = temporary_name(path);
  // errno as text; std::strerror is not thread-safe and FrameWriter calls this on many threads.
  const auto os_error = [] { return std::error_code(errno, std::generic_category()).message(); };
  std::FILE* file = std::fopen(tmp.c_str(), "wb");
  if (!file)
    throw std::runtime_error(name + "cannot open " + tmp.string() + " for writing: " + os_error());
  PngError error;
  const bool encoded = encode(file, image.width, image.height, rows.data(),
                              channels == PngChannels::rgba, compression_level, &error);
  const bool closed = std::fclose(file) == 0;
  const std::string close_error = closed ? std::string() : os_error();
  if (!encoded || !closed) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error(name + (encoded ? "fclose failed: " + close_error
                                             : std::string(error.message)));
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error(name + "rename from " + tmp.string() + " failed: " + ec.message());
  }
}

Image read_png(const std::filesystem::path& path) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_file(&png, path.c_str()))
    throw std::runtime_error("read_png: " + path.string() + ": " + png.message);
  png.format = PNG_FORMAT_RGBA;
  Image image;
  image.width = static_cast<int>(png.width);
  image.height = static_cast<int>(png.height);
  image.rgba.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, image.rgba.data(), 0, nullptr)) {
    const std::string message = png.message;
    png_image_free(&png);
    throw std::runtime_error("read_png: " + path.string() + ": " + message);
  }
  return image;
}

namespace {

int worker_count(int threads) {
  return threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

}  // namespace

FrameWriter::FrameWriter(int threads, std::size_t queue_capacity, int compression_level,
                         PngChannels channels)
    : capacity_(queue_capacity > 0 ? queue_capacity
                                   : 2 * static_cast<std::size_t>(worker_count(threads))),
      level_(compression_level),
      channels_(channels) {
  if (compression_level < 0 || compression_level > 9)
    throw std::invalid_argument("FrameWriter: compression level must be 0..9, got " +
                                std::to_string(compression_level));
  const int n = worker_count(threads);
  workers_.reserve(static_cast<std::size_t>(n));
  try {
    for (int i = 0; i < n; ++i) workers_.emplace_back([this] { work(); });
  } catch (...) {
    stop_and_join();
    throw;
  }
}

FrameWriter::~FrameWriter() { stop_and_join(); }

void FrameWriter::submit(std::filesystem::path path, Image image) {
  std::unique_lock lock(mutex_);
  if (finished_) throw std::logic_error("FrameWriter::submit after finish()");
  not_full_.wait(lock, [this] { return queue_.size() < capacity_ || error_; });
  if (error_) std::rethrow_exception(error_);
  queue_.push_back({std::move(path), std::move(image)});
  not_empty_.notify_one();
}

void FrameWriter::finish() {
  {
    std::lock_guard lock(mutex_);
    if (finished_) throw std::logic_error("FrameWriter::finish called twice");
    finished_ = true;
  }
  stop_and_join();
  if (error_) std::rethrow_exception(error_);
}

std::size_t FrameWriter::written() const {
  std::lock_guard lock(mutex_);
  return written_;
}

void FrameWriter::stop_and_join() {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
  }
  not_empty_.notify_all();
  for (std::thread& t : workers_)
    if (t.joinable()) t.join();
}

void FrameWriter::work() {
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      not_empty_.wait(lock, [this] { return !queue_.empty() || closing_; });
      if (queue_.empty()) return;  // closing and drained
      job = std::move(queue_.front());
      queue_.pop_front();
      if (error_) continue;  // after a failure the remaining frames are dropped
    }
    not_full_.notify_one();
    try {
      write_png(job.path, job.image, level_, channels_);
      std::lock_guard lock(mutex_);
      ++written_;
    } catch (...) {
      std::lock_guard lock(mutex_);
      if (!error_) error_ = std::current_exception();
      not_full_.notify_all();
    }
  }
}

}  // namespace kytoon::render
