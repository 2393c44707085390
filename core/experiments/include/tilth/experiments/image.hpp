// SPDX-License-Identifier: MIT
#pragma once
// 8-bit raster images: read (PNG, JPEG and the other formats stb_image knows) and written as
// PNG or JPEG, for pile photos, rendered silhouettes and report overlays.
//
// Image library: stb_image / stb_image_write from Debian's `libstb-dev` (0.0~git20220908).
// Chosen because it is one small dependency that both reads PNG and JPEG and writes them:
// libpng + libjpeg-turbo would be two libraries with two error models (libjpeg's is
// setjmp/longjmp) for the same job. Debian ships the headers unmodified *and* a compiled
// `libstb.so` (pkg-config `stb`) built with every option at its default, so tilth links that
// library and never defines STB_IMAGE_IMPLEMENTATION: no decoder or encoder code is compiled
// into tilth itself. The stb headers stay private to the .cpp; this header is stb-free.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

namespace tilth::experiments {

// An 8-bit image. Rows run top to bottom (row 0 is the top of the picture, as in a photo),
// columns left to right, channels interleaved: 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA.
struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<std::uint8_t> pixels;  // width * height * channels bytes

  Image() = default;
  Image(int width_px, int height_px, int channel_count, std::uint8_t fill = 0);

  [[nodiscard]] bool empty() const { return width <= 0 || height <= 0 || pixels.empty(); }
  [[nodiscard]] std::size_t index(int col, int row, int channel = 0) const {
    return (static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col)) *
               static_cast<std::size_t>(channels) +
           static_cast<std::size_t>(channel);
  }
  [[nodiscard]] std::uint8_t& at(int col, int row, int channel = 0) { return pixels[index(col, row, channel)]; }
  [[nodiscard]] std::uint8_t at(int col, int row, int channel = 0) const { return pixels[index(col, row, channel)]; }
};

// Reads an image file; the channels are those of the file (16-bit files come back as 8-bit).
// Throws tilth::Error naming the file when it is missing or cannot be decoded.
[[nodiscard]] Image read_image(const std::filesystem::path& file);

// Writes a PNG (lossless) or a baseline JPEG (quality 1..100). 1 to 4 channels.
// Throws tilth::Error naming the file when the image is malformed or the file cannot be written.
void write_png(const Image& image, const std::filesystem::path& file);
void write_jpeg(const Image& image, const std::filesystem::path& file, int quality = 90);

// One grey channel: Rec. 601 luma (0.299 R + 0.587 G + 0.114 B) of colour images; alpha is
// dropped, since a photo's transparency says nothing about the pile.
[[nodiscard]] Image to_grey(const Image& image);

}  // namespace tilth::experiments
