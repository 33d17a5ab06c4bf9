// The files of the browser equalizer (web/), compiled into the library (cmake/embed_assets.cmake)
// so that an installed `mscale view` serves them without a source tree or the internet.
#pragma once
#include <cstddef>
#include <string>

namespace mscale::view {

struct Asset {
  const char* path;  // "/index.html", "/viewer.js", ...
  const char* type;  // its Content-Type
  const unsigned char* data;
  size_t size;
};

/// The asset served at `path`, or null.
const Asset* findAsset(const std::string& path);

}  // namespace mscale::view
