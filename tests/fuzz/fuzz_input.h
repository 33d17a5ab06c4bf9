// The bytes of one fuzz input as a file, for the readers that take a path. The file lives on
// tmpfs (/dev/shm) in a folder of this process, under the extension a reader dispatches on.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

namespace mscale::fuzz {

/// The formats of fuzz_scan_readers: its first input byte, modulo the count, picks one.
inline const char* const kScanExtensions[] = {"ply", "pcd", "las", "xyz", "pts", "obj", "off", "conf"};
inline constexpr size_t kScanFormats = sizeof kScanExtensions / sizeof *kScanExtensions;

/// This process's scratch folder, created on first use.
const std::string& scratchDir();
/// Writes `size` bytes to scratchDir()/`name` (replacing it) and returns the path.
std::string writeInput(const std::string& name, const uint8_t* data, size_t size);

}  // namespace mscale::fuzz
