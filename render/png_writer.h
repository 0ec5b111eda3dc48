// PNG files of rendered frames (libpng): one at a time with write_png, or many on worker
// threads with FrameWriter, so that encoding does not hold up the renderer.
//
// Settings, measured on a 1280x720 frame of bench/render_bench.cc (RGB out, one core,
// median of 15, Mesa scene with a flat background and smooth shading):
//   zlib level 1, filter NONE, default strategy   6.4 ms  104 KB
//   zlib level 1, filter SUB,  Z_RLE (chosen)      6.9 ms   82 KB
//   zlib level 1, filter SUB,  default strategy    7.1 ms   95 KB
//   zlib level 1, filter UP,   Z_RLE               7.5 ms  110 KB
//   zlib level 1, filter PAETH, Z_RLE             10.1 ms   86 KB
//   zlib level 6, all filters (libpng's defaults) 33.8 ms   69 KB
// so level 1 means SUB + Z_RLE: within 8 % of the fastest and 21 % smaller. Files are
// deterministic: no time stamp or other chunk that varies, so equal images give equal files.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include "render/scene.h"

namespace kytoon::render {

enum class PngChannels {
  rgb,   // drop the alpha channel (rendered frames are opaque)
  rgba,  // keep it
};

// Writes `image` as an 8-bit PNG. compression_level: 0 stores (no filter, no compression),
// 1 (default) is the fast setting above (SUB filter, zlib level 1 with Z_RLE), 2..9 are zlib
// levels with the SUB filter and zlib's default strategy (smaller and slower). The file is
// written under a hidden temporary name in the same folder and renamed into place, so a
// half-written file never has the final name. Throws std::invalid_argument for an image
// whose size does not match its pixels or a level outside 0..9, and std::runtime_error naming
// the file for any I/O or libpng error (the temporary file is removed).
void write_png(const std::filesystem::path& path, const Image& image, int compression_level = 1,
               PngChannels channels = PngChannels::rgb);

// A name for a file being written that will be renamed to `path`: in the same folder, hidden
// and not ending in path's extension (nothing mistakes it for a finished file), unique to
// this process and this call (so that no two writers, threads or processes, share it).
std::filesystem::path temporary_name(const std::filesystem::path& path);

// Reads any PNG (libpng's simplified API), converted to 8-bit RGBA; alpha is 255 where the
// file has none. For tests and golden-image comparisons. Throws std::runtime_error naming
// the file.
Image read_png(const std::filesystem::path& path);

// Writes frames on `threads` worker threads through a bounded queue: submit() blocks while
// `queue_capacity` frames are waiting, so memory stays at (capacity + threads) images.
// Each file is written by write_png, so the output does not depend on the thread count.
class FrameWriter {
 public:
  // threads <= 0: std::thread::hardware_concurrency() (at least 1); queue_capacity 0: two
  // frames per thread. Throws std::invalid_argument for a level outside 0..9.
  explicit FrameWriter(int threads = 0, std::size_t queue_capacity = 0, int compression_level = 1,
                       PngChannels channels = PngChannels::rgb);
  // Writes what is queued, then joins. An error not yet reported is lost: call finish().
  ~FrameWriter();
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  // Queues `image` for `path`; blocks while the queue is full. Once a write has failed, the
  // frames still queued are dropped and submit() rethrows that first error. std::logic_error
  // after finish().
  void submit(std::filesystem::path path, Image image);

  // Writes everything queued, joins the workers and rethrows the first error, if any. Call
  // once; the writer takes no more frames afterwards.
  void finish();

  int threads() const { return static_cast<int>(workers_.size()); }
  std::size_t written() const;  // files completed so far

 private:
  struct Job {
    std::filesystem::path path;
    Image image;
  };
  void work();
  void stop_and_join();

  const std::size_t capacity_;
  const int level_;
  const PngChannels channels_;
  mutable std::mutex mutex_;
  std::condition_variable not_empty_, not_full_;
  std::deque<Job> queue_;          // guarded by mutex_
  bool closing_ = false;           // workers exit when this is set and the queue is empty
  bool finished_ = false;          // finish() was called
  std::size_t written_ = 0;        // files completed
  std::exception_ptr error_;       // the first failure
  std::vector<std::thread> workers_;
};

}  // namespace kytoon::render
