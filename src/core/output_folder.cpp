#include "contacto/core/output_folder.hpp"

#include <fcntl.h>
#include <pwd.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "contacto/core/atomic_file.hpp"
#include "contacto/core/error.hpp"

namespace contacto {

namespace fs = std::filesystem;

namespace {

constexpr const char* kMarkerHeader = "contacto-output 1";
constexpr const char* kWhatToDo = "; choose a new folder, or delete it yourself";
constexpr std::uintmax_t kMaxMarkerBytes = 1 << 20;  // a marker lists a handful of names

/// Absolute, lexically normal, without a trailing separator ("out/" -> "out").
fs::path normalized(const fs::path& p) {
  fs::path n = fs::absolute(p).lexically_normal();
  if (!n.has_filename() && n != n.root_path()) n = n.parent_path();
  return n;
}

/// `p` with symbolic links resolved as far as it exists.
fs::path resolved(const fs::path& p) {
  fs::path r = fs::weakly_canonical(normalized(p));
  if (!r.has_filename() && r != r.root_path()) r = r.parent_path();
  return r;
}

/// True when `a` is a proper ancestor of `b` (both resolved).
bool isProperAncestor(const fs::path& a, const fs::path& b) {
  auto ia = a.begin(), ib = b.begin();
  for (; ia != a.end(); ++ia, ++ib)
    if (ib == b.end() || *ia != *ib) return false;
  return ib != b.end();
}

std::vector<fs::path> homeFolders() {
  std::vector<fs::path> homes;
  if (const char* h = std::getenv("HOME"); h && *h) homes.emplace_back(h);
  if (const passwd* pw = ::getpwuid(::getuid()); pw && pw->pw_dir && *pw->pw_dir) homes.emplace_back(pw->pw_dir);
  return homes;
}

bool writable(const fs::path& dir) { return ::access(dir.c_str(), W_OK | X_OK) == 0; }

/// The names a marker lists; nullopt-like `ok = false` when the file is not a marker contacto wrote.
struct Manifest {
  bool ok = false;
  std::set<std::string> files;
};

Manifest readManifest(const fs::path& marker) {
  Manifest m;
  std::error_code ec;
  if (!fs::is_regular_file(fs::symlink_status(marker, ec)) || fs::file_size(marker, ec) > kMaxMarkerBytes || ec)
    return m;
  std::ifstream in(marker, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line != kMarkerHeader) return m;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line.rfind("file ", 0) != 0) return m;
    const std::string name = line.substr(5);
    if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos) return m;
    m.files.insert(name);
  }
  m.ok = true;
  return m;
}

void writeMarker(const fs::path& dir, const std::vector<std::string>& files) {
  writeFileAtomically(dir / kOutputMarkerName, [&](std::ostream& o) {
    o << kMarkerHeader << "\n"
      << "# Written by contacto. A later contacto run replaces this folder only while it holds nothing\n"
      << "# but this marker and the files listed below, and it removes nothing else.\n";
    for (const std::string& f : files) o << "file " << f << "\n";
  });
}

/// Creates a new, uniquely named, empty folder `parent/.<name>.contacto-<tag>-XXXXXX` (mkdtemp: never
/// an existing folder).
fs::path makeUniqueSibling(const fs::path& target, const std::string& tag) {
  std::string name = ".";
  name += target.filename().string().substr(0, 180);
  name += ".contacto-";
  name += tag;
  name += "-XXXXXX";
  std::string pattern = (target.parent_path() / name).string();
  if (::mkdtemp(pattern.data()) == nullptr)
    throw InputError("cannot create a folder beside " + displayPath(target) + " (" + std::strerror(errno) + ")");
  // mkdtemp makes it private (0700); an output folder gets what mkdir would give (0777 less the umask).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::chmod(pattern.c_str(), 0777 & ~mask);
  return pattern;
}

/// Removes an old output folder: only the files its marker lists and the marker, then the folder if
/// it is empty. A folder that still holds anything (a file added while contacto worked) is kept.
void removePreviousOutput(const fs::path& old, const fs::path& target) {
  const Manifest m = readManifest(old / kOutputMarkerName);
  std::error_code ec;
  if (m.ok)
    for (const std::string& f : m.files)
      if (fs::is_regular_file(fs::symlink_status(old / f, ec))) fs::remove(old / f, ec);
  fs::remove(old / kOutputMarkerName, ec);
  if (::rmdir(old.c_str()) != 0)
    std::fprintf(stderr,
                 "contacto: warning: the previous contents of %s were moved to %s and kept there: it holds files "
                 "contacto did not write\n",
                 target.c_str(), old.c_str());
}

/// Removes the new folder this run created (after a failure): everything in it was written by `fill`.
void removeOwnNewFolder(const fs::path& dir) {
  std::error_code ec;
  fs::remove_all(dir, ec);
}

OutputFolderState validateExisting(const fs::path& dir, const fs::path& target,
                                   const std::function<void(const std::string&)>& refuse) {
  if (!writable(target.parent_path()))
    throw InputError(displayPath(target) + ": cannot replace it: no permission to write in " +
                     displayPath(target.parent_path()) + "; choose a new folder");
  std::vector<fs::path> entries;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) entries.push_back(e.path());
  if (entries.empty()) return OutputFolderState::Empty;
  const Manifest m = readManifest(dir / kOutputMarkerName);
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(dir / kOutputMarkerName, ec)))
    refuse("is a folder that contacto did not write (it is not empty and has no " + std::string(kOutputMarkerName) +
           " marker)");
  if (!m.ok) refuse("has a " + std::string(kOutputMarkerName) + " marker that contacto cannot read");
  for (const fs::path& e : entries) {
    const std::string name = e.filename().string();
    if (name == kOutputMarkerName) continue;
    if (!m.files.count(name) || !fs::is_regular_file(fs::symlink_status(e, ec)))
      refuse("holds '" + name + "', which contacto did not write");
  }
  if (!writable(dir))
    throw InputError(displayPath(target) + ": cannot replace it: no permission to write in it; choose a new folder");
  return OutputFolderState::PreviousOutput;
}

/// The new folder takes the place of `target` (validated just before). Throws before anything moved.
void swapIn(const fs::path& fresh, const fs::path& target, OutputFolderState state, const std::string& where) {
  if (state != OutputFolderState::PreviousOutput) {
    // rename(2) replaces an empty folder and fails on a non-empty one: a folder filled meanwhile is kept.
    if (::rename(fresh.c_str(), target.c_str()) != 0) {
      const int err = errno;
      if (err == ENOTEMPTY || err == EEXIST)
        throw InputError(where + ": files appeared in it while contacto was working" + kWhatToDo);
      throw InputError(where + ": cannot write (" + std::strerror(err) + ")");
    }
    return;
  }
  // Atomic exchange: `target` is at every instant the old or the new complete folder.
  if (::renameat2(AT_FDCWD, fresh.c_str(), AT_FDCWD, target.c_str(), RENAME_EXCHANGE) == 0) {
    removePreviousOutput(fresh, target);
    return;
  }
  if (errno != EINVAL && errno != ENOSYS) throw InputError(where + ": cannot replace (" + std::strerror(errno) + ")");
  // File systems without RENAME_EXCHANGE: old renamed aside (onto a new empty folder), new renamed in.
  const fs::path aside = makeUniqueSibling(target, "old");
  if (::rename(target.c_str(), aside.c_str()) != 0) {
    const int err = errno;
    ::rmdir(aside.c_str());
    throw InputError(where + ": cannot replace (" + std::strerror(err) + ")");
  }
  if (::rename(fresh.c_str(), target.c_str()) != 0) {
    const int err = errno;
    ::rename(aside.c_str(), target.c_str());  // put the old one back
    throw InputError(where + ": cannot replace (" + std::strerror(err) + ")");
  }
  removePreviousOutput(aside, target);
}

}  // namespace

std::string displayPath(const fs::path& p) {
  const std::string s = p.string();
  if (s.size() <= 160) return s;
  return s.substr(0, 60) + "..." + s.substr(s.size() - 60) + " (a path of " + std::to_string(s.size()) +
         " characters)";
}

OutputFolderState validateOutputFolder(const fs::path& dir, const OutputFolderRules& rules) {
  if (dir.empty()) throw InputError(rules.option + ": empty folder name; choose a new folder");
  const std::string where = rules.option + " " + displayPath(dir);
  const auto refuse = [&](const std::string& why) { throw InputError(where + ": " + why + kWhatToDo); };
  try {
    std::error_code ec;
    const fs::file_status link = fs::symlink_status(dir, ec);
    // ENOTDIR: a parent is a file; reported below as "cannot create it: ... is not a folder".
    if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory)
      throw InputError(where + ": cannot use this path (" + ec.message() + "); choose a new folder");
    if (fs::is_symlink(link)) refuse("is a symbolic link (contacto does not write through links)");
    const fs::path target = resolved(dir);
    if (target == target.root_path()) refuse("is the file-system root");
    for (const fs::path& home : homeFolders()) {
      const fs::path h = resolved(home);
      if (target == h) refuse("is the home folder");
      if (isProperAncestor(target, h)) refuse("is an ancestor of the home folder " + h.string());
    }
    const fs::path cwd = resolved(fs::current_path());
    if (target == cwd) refuse("is the current folder");
    if (isProperAncestor(target, cwd)) refuse("is an ancestor of the current folder");
    for (const fs::path& input : rules.input_folders) {
      const fs::path in = resolved(input.empty() ? fs::path(".") : input);
      if (target == in) refuse("is the folder of the input files (" + displayPath(in) + ")");
      if (isProperAncestor(target, in)) refuse("holds the input files (" + displayPath(in) + ")");
    }
    if (!fs::exists(link)) {
      // The nearest existing ancestor must be a folder we may write in.
      fs::path p = target.parent_path();
      while (!fs::exists(fs::symlink_status(p, ec))) p = p.parent_path();
      if (!fs::is_directory(p))
        throw InputError(where + ": cannot create it: " + displayPath(p) + " is not a folder; choose a new folder");
      if (!writable(p))
        throw InputError(where + ": cannot create it: no permission to write in " + displayPath(p) +
                         "; choose a new folder");
      return OutputFolderState::Missing;
    }
    if (!fs::is_directory(link)) refuse("exists and is not a folder");
    return validateExisting(dir, target, refuse);
  } catch (const fs::filesystem_error& e) {
    throw InputError(where + ": cannot use this path (" + e.code().message() + "); choose a new folder");
  }
}

void writeDirectoryAtomically(const fs::path& dir, const OutputFolderRules& rules,
                              const std::function<void(const fs::path&)>& fill) {
  validateOutputFolder(dir, rules);
  const std::string where = rules.option + " " + displayPath(dir);
  const fs::path target = normalized(dir);
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  if (ec) throw InputError(where + ": cannot create its parent folder (" + ec.message() + ")");
  const fs::path fresh = makeUniqueSibling(target, "new");
  try {
    writeMarker(fresh, {});  // first: the new folder is recognizably contacto's from its start
    fill(fresh);
    std::vector<std::string> names;
    for (const fs::directory_entry& e : fs::directory_iterator(fresh)) {
      const std::string name = e.path().filename().string();
      if (name == kOutputMarkerName) continue;
      if (!e.is_regular_file() || e.is_symlink())
        throw std::logic_error("writeDirectoryAtomically: fill wrote '" + name + "', which is not a plain file");
      names.push_back(name);
    }
    std::sort(names.begin(), names.end());
    writeMarker(fresh, names);
    // Again: the folder may have changed while contacto worked (a solve takes minutes).
    const OutputFolderState state = validateOutputFolder(dir, rules);
    swapIn(fresh, target, state, where);
  } catch (const fs::filesystem_error& e) {
    removeOwnNewFolder(fresh);
    throw InputError(where + ": cannot write the output folder (" + e.code().message() + ")");
  } catch (...) {
    removeOwnNewFolder(fresh);
    throw;
  }
}

void validateNewOutputFile(const fs::path& file, const std::string& option) {
  if (file.empty()) throw InputError(option + ": empty file name; choose a file name");
  const std::string where = option + " " + displayPath(file);
  try {
    if (!file.has_filename()) throw InputError(where + ": names a folder; choose a file name");
    std::error_code ec;
    const fs::file_status st = fs::symlink_status(file, ec);
    if (ec && ec != std::errc::no_such_file_or_directory)
      throw InputError(where + ": cannot use this path (" + ec.message() + "); choose a new file name");
    if (fs::is_directory(st)) throw InputError(where + ": is a folder; choose a new file name");
    if (fs::exists(st)) throw InputError(where + ": exists; choose a new file name, or delete it yourself");
    const fs::path parent = normalized(file).parent_path();
    if (!fs::is_directory(parent))
      throw InputError(where + ": its folder " + displayPath(parent) + " does not exist; choose a new file name");
    if (!writable(parent))
      throw InputError(where + ": no permission to write in " + displayPath(parent) + "; choose a new file name");
  } catch (const fs::filesystem_error& e) {
    throw InputError(where + ": cannot use this path (" + e.code().message() + "); choose a new file name");
  }
}

}  // namespace contacto
