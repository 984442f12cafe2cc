#include "contacto/core/atomic_file.hpp"

#include <unistd.h>

#include <system_error>

namespace contacto {

namespace fs = std::filesystem;

namespace {
fs::path temporarySibling(const fs::path& path) {
  fs::path tmp = path;
  tmp += ".tmp-" + std::to_string(::getpid());
  return tmp;
}
}  // namespace

void writeFileAtomically(const fs::path& path, const std::function<void(std::ostream&)>& write) {
  const fs::path tmp = temporarySibling(path);
  try {
    {
      std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
      if (!out) throw InputError(path.string() + ": cannot open for writing");
      write(out);
      out.flush();
      if (!out) throw InputError(path.string() + ": write failed");
    }
    fs::rename(tmp, path);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

void writeDirectoryAtomically(const fs::path& dir, const std::function<void(const fs::path&)>& fill) {
  const fs::path target = dir.lexically_normal();
  const fs::path tmp = temporarySibling(target.has_filename() ? target : target.parent_path());
  std::error_code ec;
  fs::remove_all(tmp, ec);
  try {
    if (target.has_parent_path()) fs::create_directories(target.parent_path());
    fs::create_directories(tmp);
    fill(tmp);
    if (fs::exists(target)) {
      if (!fs::is_directory(target)) throw InputError(target.string() + ": exists and is not a directory");
      fs::remove_all(target);
    }
    fs::rename(tmp, target);
  } catch (const fs::filesystem_error& e) {
    fs::remove_all(tmp, ec);
    throw InputError(std::string("cannot write output directory: ") + e.what());
  } catch (...) {
    fs::remove_all(tmp, ec);
    throw;
  }
}

}  // namespace contacto
