#include "contacto/core/input_file.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "contacto/core/error.hpp"
#include "contacto/core/output_folder.hpp"

namespace contacto {

namespace fs = std::filesystem;

std::string readInputFile(const std::string& path, const std::string& what, std::size_t max_bytes) {
  if (path.empty()) throw InputError(what + ": empty file name");
  if (path.size() > kMaxPathLength)
    throw InputError(what + " " + displayPath(path) + ": path too long (at most " + std::to_string(kMaxPathLength) +
                     " characters)");
  const std::string where = what + " " + displayPath(path);
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec) {
    if (ec == std::errc::no_such_file_or_directory) throw InputError(where + ": cannot open the file (no such file)");
    throw InputError(where + ": cannot open the file (" + ec.message() + ")");
  }
  if (fs::is_directory(st)) throw InputError(where + ": is a folder, expected a file");
  if (!fs::is_regular_file(st))
    throw InputError(where + ": is not a regular file (a device, a pipe or a socket); expected a file");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > max_bytes)
    throw InputError(where + ": is " + std::to_string(size) + " bytes; at most " + std::to_string(max_bytes) +
                     " accepted");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(where + ": cannot open the file (" + std::strerror(errno) + ")");
  // Read at most max_bytes + 1: a file that grows while read is still bounded.
  std::string text;
  text.resize(static_cast<std::size_t>(ec ? max_bytes + 1 : std::min<std::uintmax_t>(size + 1, max_bytes + 1)));
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  if (in.bad()) throw InputError(where + ": cannot read the file");
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > max_bytes)
    throw InputError(where + ": is larger than " + std::to_string(max_bytes) + " bytes");
  requireTextEncoding(text, where);
  return text;
}

void requireTextEncoding(const std::string& text, const std::string& what) {
  const auto starts = [&](std::initializer_list<unsigned char> bom) {
    if (text.size() < bom.size()) return false;
    std::size_t i = 0;
    for (unsigned char b : bom)
      if (static_cast<unsigned char>(text[i++]) != b) return false;
    return true;
  };
  if (starts({0xFF, 0xFE, 0x00, 0x00}) || starts({0x00, 0x00, 0xFE, 0xFF}))
    throw InputError(what + ": is UTF-32 text; expected UTF-8 (convert it, e.g. iconv -f UTF-32 -t UTF-8)");
  if (starts({0xFF, 0xFE}) || starts({0xFE, 0xFF}))
    throw InputError(what + ": is UTF-16 text; expected UTF-8 (convert it, e.g. iconv -f UTF-16 -t UTF-8)");
  const std::size_t nul = text.find('\0');
  if (nul != std::string::npos)
    throw InputError(what + ": holds a NUL byte at offset " + std::to_string(nul) +
                     " (binary data, or UTF-16 without a byte-order mark); expected UTF-8 text");
}

std::string withoutUtf8Bom(std::string text) {
  if (text.size() >= 3 && static_cast<unsigned char>(text[0]) == 0xEF && static_cast<unsigned char>(text[1]) == 0xBB &&
      static_cast<unsigned char>(text[2]) == 0xBF)
    text.erase(0, 3);
  return text;
}

}  // namespace contacto
