// SPDX-License-Identifier: MIT
// Image files through Debian's compiled libstb (see image.hpp for why stb): only the
// declarations of stb_image.h / stb_image_write.h are included here, the code is in libstb.so.
#include "tilth/experiments/image.hpp"

#include <fmt/format.h>
#include <stb_image.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <system_error>

#include "tilth/error.hpp"
#include "util.hpp"

namespace tilth::experiments {

namespace {

void check_writable(const Image& image, const std::filesystem::path& file) {
  if (image.width <= 0 || image.height <= 0 || image.channels < 1 || image.channels > 4) {
    throw Error(fmt::format("cannot write image {}: it is {} x {} pixels with {} channels (need a non-empty "
                            "image with 1 to 4 channels)",
                            quoted(file), image.width, image.height, image.channels));
  }
  const auto expected = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) *
                        static_cast<std::size_t>(image.channels);
  if (image.pixels.size() != expected) {
    throw Error(fmt::format("cannot write image {}: it holds {} bytes, but {} x {} x {} needs {}", quoted(file),
                            image.pixels.size(), image.width, image.height, image.channels, expected));
  }
  if (static_cast<double>(image.width) * image.channels > static_cast<double>(std::numeric_limits<int>::max())) {
    throw Error(fmt::format("cannot write image {}: {} pixels per row is too wide", quoted(file), image.width));
  }
}

}  // namespace

Image::Image(int width_px, int height_px, int channel_count, std::uint8_t fill)
    : width(width_px), height(height_px), channels(channel_count) {
  if (width_px < 0 || height_px < 0 || channel_count < 0) {
    throw Error(fmt::format("image size {} x {} x {} is negative", width_px, height_px, channel_count));
  }
  pixels.assign(static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px) *
                    static_cast<std::size_t>(channel_count),
                fill);
}

Image read_image(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
    throw Error(fmt::format("image {} does not exist", quoted(file)));
  }
  if (!std::filesystem::is_regular_file(file, ec)) {
    throw Error(fmt::format("image {} is not a regular file", quoted(file)));
  }
  int width = 0;
  int height = 0;
  int channels = 0;
  const std::string name = file.string();
  // unique_ptr so that the decoder's buffer is freed on every path, throws included.
  std::unique_ptr<stbi_uc, void (*)(void*)> data(stbi_load(name.c_str(), &width, &height, &channels, 0),
                                                 stbi_image_free);
  if (!data) {
    const char* reason = stbi_failure_reason();
    throw Error(fmt::format("image {} cannot be read: {} (PNG, JPEG, BMP, TGA, GIF, PSD, HDR, PIC and PNM are "
                            "understood)",
                            quoted(file), reason != nullptr ? reason : "unknown decoder error"));
  }
  if (width <= 0 || height <= 0 || channels < 1 || channels > 4) {
    throw Error(fmt::format("image {} decoded to an unusable {} x {} x {} raster", quoted(file), width, height,
                            channels));
  }
  Image image;
  image.width = width;
  image.height = height;
  image.channels = channels;
  const auto bytes =
      static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * static_cast<std::size_t>(channels);
  image.pixels.assign(data.get(), data.get() + bytes);
  return image;
}

void write_png(const Image& image, const std::filesystem::path& file) {
  check_writable(image, file);
  const std::string name = file.string();
  const int ok = stbi_write_png(name.c_str(), image.width, image.height, image.channels, image.pixels.data(),
                                image.width * image.channels);
  if (ok == 0) {
    throw Error(fmt::format("cannot write PNG {}: the file could not be opened or written", quoted(file)));
  }
}

void write_jpeg(const Image& image, const std::filesystem::path& file, int quality) {
  check_writable(image, file);
  if (quality < 1 || quality > 100) {
    throw Error(fmt::format("cannot write JPEG {}: quality {} is outside 1..100", quoted(file), quality));
  }
  const std::string name = file.string();
  const int ok = stbi_write_jpg(name.c_str(), image.width, image.height, image.channels, image.pixels.data(), quality);
  if (ok == 0) {
    throw Error(fmt::format("cannot write JPEG {}: the file could not be opened or written", quoted(file)));
  }
}

Image to_grey(const Image& image) {
  if (image.channels < 1 || image.channels > 4 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height) *
                                 static_cast<std::size_t>(image.channels)) {
    throw Error(fmt::format("cannot convert a {} x {} image with {} channels and {} bytes to grey", image.width,
                            image.height, image.channels, image.pixels.size()));
  }
  if (image.channels == 1) {
    return image;
  }
  Image grey(image.width, image.height, 1);
  for (int row = 0; row < image.height; ++row) {
    for (int col = 0; col < image.width; ++col) {
      if (image.channels <= 2) {
        grey.at(col, row) = image.at(col, row, 0);
      } else {
        const double luma =
            0.299 * image.at(col, row, 0) + 0.587 * image.at(col, row, 1) + 0.114 * image.at(col, row, 2);
        grey.at(col, row) = static_cast<std::uint8_t>(std::lround(std::min(255.0, luma)));
      }
    }
  }
  return grey;
}

}  // namespace tilth::experiments
