#include "contacto/core/atomic_file.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <system_error>

namespace contacto {

namespace fs = std::filesystem;

namespace {

/// Creates a new, uniquely named empty file beside `path` (mkstemp: O_EXCL, so never a file that
/// already exists) with the permissions a plain ofstream would give (0666 less the umask).
fs::path createTemporarySibling(const fs::path& path) {
  // NAME_MAX is 255: keep the template short whatever the file's name.
  std::string stem = path.filename().string().substr(0, 180);
  std::string pattern = (path.parent_path() / ("." + stem + ".contacto-tmp-XXXXXX")).string();
  const int fd = ::mkstemp(pattern.data());
  if (fd < 0)
    throw InputError(path.string() + ": cannot create a file beside it (" + std::strerror(errno) + ")");
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::fchmod(fd, 0666 & ~mask);
  ::close(fd);
  return pattern;
}

/// Writes the temporary through `write`; removes it and rethrows on failure.
fs::path writeTemporary(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  const fs::path tmp = createTemporarySibling(path);
  try {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError(path.string() + ": cannot open for writing");
    write(out);
    out.flush();
    if (!out) throw InputError(path.string() + ": write failed");
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
  return tmp;
}

}  // namespace

void writeFileAtomically(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  const fs::path tmp = writeTemporary(path, write);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw InputError(path.string() + ": cannot write (" + ec.message() + ")");
  }
}

void writeNewFileAtomically(const fs::path& path, const std::string& option,
                            const std::function<void(std::ostream&)>& write) {
  const fs::path tmp = writeTemporary(path, write);
  // link() fails with EEXIST instead of replacing: the no-overwrite rename of POSIX.
  const int rc = ::link(tmp.c_str(), path.c_str());
  const int err = errno;
  std::error_code ec;
  fs::remove(tmp, ec);
  if (rc != 0) {
    if (err == EEXIST)
      throw InputError(option + " " + path.string() +
                       ": a file of that name appeared while contacto was working; choose a new file name, or "
                       "delete it yourself");
    throw InputError(option + " " + path.string() + ": cannot write (" + std::strerror(err) + ")");
  }
}

}  // namespace contacto
