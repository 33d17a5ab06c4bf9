// Factories of the per-format readers (internal to io/; use openScan).
#pragma once
#include <memory>
#include <string>

#include "mscale/io/scan_reader.h"

namespace mscale::io {

std::unique_ptr<ScanReader> openPly(const std::string& path);
std::unique_ptr<ScanReader> openPcd(const std::string& path);
std::unique_ptr<ScanReader> openLas(const std::string& path);
std::unique_ptr<ScanReader> openXyz(const std::string& path);
std::unique_ptr<ScanReader> openObj(const std::string& path);
std::unique_ptr<ScanReader> openOff(const std::string& path);
std::unique_ptr<ScanReader> openConf(const std::string& path);

}  // namespace mscale::io
