#pragma once
// Reading a user's input file (scenario, contacts, posture, URDF, CSV, JSON) with the checks every
// loader needs before handing text to a parser: a regular file (not a folder, not an endless device
// such as /dev/zero, not a FIFO), of bounded size, UTF-8 text (a UTF-16 / UTF-32 file or one with
// NUL bytes is refused with its name), readable. InputError naming `what` and the path otherwise.
#include <cstddef>
#include <string>

namespace contacto {

/// Size bounds of the loaders (bytes). Generous for real files, small enough that a parser handed
/// the text cannot run out of memory or time.
inline constexpr std::size_t kMaxYamlBytes = std::size_t{16} << 20;  ///< 16 MiB
inline constexpr std::size_t kMaxUrdfBytes = std::size_t{64} << 20;  ///< 64 MiB
inline constexpr std::size_t kMaxCsvBytes = std::size_t{512} << 20;  ///< 512 MiB (1 kHz motions, forces.csv)
inline constexpr std::size_t kMaxJsonBytes = std::size_t{256} << 20;  ///< 256 MiB
/// Paths longer than this are refused before the file system is asked (PATH_MAX is 4096).
inline constexpr std::size_t kMaxPathLength = 4095;

/// The whole text of `path`. `what` names the input in messages ("URDF file", "robot.urdf").
std::string readInputFile(const std::string& path, const std::string& what, std::size_t max_bytes);

/// InputError naming `what` unless `text` is UTF-8-compatible text: no byte-order mark of UTF-16 or
/// UTF-32, no NUL byte. A UTF-8 byte-order mark is accepted (and must be skipped by the caller).
void requireTextEncoding(const std::string& text, const std::string& what);

/// `text` without a leading UTF-8 byte-order mark.
std::string withoutUtf8Bom(std::string text);

}  // namespace contacto
