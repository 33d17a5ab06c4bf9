// Factories of the per-format readers (internal to io/; use openScan).
#pragma once
#include <sys/types.h>

#include <memory>
#include <string>
#include <vector>

#include "mscale/io/scan_reader.h"

namespace mscale::io {

std::unique_ptr<ScanReader> openPly(const std::string& path);
std::unique_ptr<ScanReader> openPcd(const std::string& path);
std::unique_ptr<ScanReader> openLas(const std::string& path);
std::unique_ptr<ScanReader> openXyz(const std::string& path);
std::unique_ptr<ScanReader> openObj(const std::string& path);
std::unique_ptr<ScanReader> openOff(const std::string& path);

/// The .conf files being read around a nested one, outermost first: their (device, inode)
/// pairs find a cycle whatever path (symlink, ./, ../) names a file; their paths name the chain.
struct ConfChain {
  std::vector<std::pair<dev_t, ino_t>> ids;
  std::vector<std::string> paths;
};
/// A .conf may list .conf files, at most this many deep counting the outermost one.
constexpr size_t kMaxConfNesting = 8;
std::unique_ptr<ScanReader> openConf(const std::string& path, const ConfChain& outer = {});

/// The extension of a file name, lower-cased, without the dot ("" when there is none).
std::string lowerExtension(const std::string& path);

}  // namespace mscale::io
