// What every libFuzzer target of a reader shares (docs/testing.md, "Fuzzing"): its input written
// to a file (or split into the files of a folder) in a temporary folder of its own, and the
// reader called so that only the exception types it documents are accepted. Anything else
// escaping the reader (a YAML::Exception, std::out_of_range from a container, ...) is a finding:
// it is printed with its type and message and the target aborts, so libFuzzer saves the input
// as a crash file. Crashes, leaks and undefined behaviour are found by the sanitizers the fuzz
// preset builds with.
#pragma once

#include <cxxabi.h>
#include <unistd.h>
#include <yaml-cpp/exceptions.h>

#include <cctype>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <typeinfo>
#include <utility>
#include <vector>

namespace seanav::fuzz {

/// A folder of this process's own under the system's temporary folder, made on first use and
/// removed at exit; libFuzzer's parallel jobs are separate processes and do not collide.
inline const std::filesystem::path& TempDir() {
  static const std::filesystem::path dir = [] {
    const std::filesystem::path d =
        std::filesystem::temp_directory_path() / ("seanav_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(TempDir(), ec);
    });
    return d;
  }();
  return dir;
}

/// Writes bytes to a file (created or truncated) and returns its path as a string.
inline std::string WriteFile(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) {
    std::fprintf(stderr, "fuzz: cannot write %s (harness, not a finding)\n", path.c_str());
    std::abort();
  }
  return path.string();
}

/// The files of a folder packed into one input: the first file's text, then for each further
/// file a line "@@ NAME" followed by its text. `first` names the first file.
/// Example: "format: ...\n@@ imu.csv\nt_s,...\n@@ gnss.csv\n...". A part whose NAME is not a
/// plain file name (letters, digits, '_', '-', '.', not starting with '.') is dropped: the
/// harness never writes outside its folder.
inline std::vector<std::pair<std::string, std::string>> SplitFiles(std::string_view in,
                                                                   const std::string& first) {
  std::vector<std::pair<std::string, std::string>> files;
  auto add = [&files](std::string_view name, std::string_view text) {
    if (name.empty() || name.size() > 64 || name.front() == '.') return;
    for (char c : name)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
        return;
    files.emplace_back(std::string(name), std::string(text));
  };
  std::string_view name = first, rest = in;
  while (true) {
    const std::size_t sep = rest.find("\n@@ ");
    if (sep == std::string_view::npos) {
      add(name, rest);
      break;
    }
    add(name, rest.substr(0, sep + 1));
    rest.remove_prefix(sep + 4);
    const std::size_t eol = rest.find('\n');
    name = rest.substr(0, eol);
    if (eol == std::string_view::npos) {
      add(name, {});  // a name on the last line: an empty file
      break;
    }
    rest.remove_prefix(eol + 1);
  }
  return files;
}

/// An empty folder under TempDir() holding the files.
inline std::string WriteFolder(const std::vector<std::pair<std::string, std::string>>& files) {
  const std::filesystem::path dir = TempDir() / "folder";
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  std::filesystem::create_directories(dir);
  for (const auto& [name, text] : files) WriteFile(dir / name, text);
  return dir.string();
}

[[noreturn]] inline void Finding(const char* type, const char* what) {
  int status = 0;
  char* name = abi::__cxa_demangle(type, nullptr, nullptr, &status);
  std::fprintf(stderr, "\nFINDING: the reader threw an undocumented exception %s: %s\n",
               status == 0 && name ? name : type, what);
  std::free(name);
  std::abort();
}

namespace detail {
template <typename... Documented>
struct Accept;
template <>
struct Accept<> {
  template <typename F>
  static void Run(F& f) {
    f();
  }
};
template <typename D, typename... Rest>
struct Accept<D, Rest...> {
  template <typename F>
  static void Run(F& f) {
    try {
      Accept<Rest...>::Run(f);
    } catch (const YAML::Exception&) {
      throw;  // yaml-cpp's exceptions are std::runtime_errors but never a reader's documented type
    } catch (const D&) {
    }
  }
};
}  // namespace detail

/// Calls f(); an exception of one of the Documented types is the reader refusing its input and
/// is fine; any other is a finding (Finding aborts).
template <typename... Documented, typename F>
void CallReader(F&& f) {
  try {
    detail::Accept<Documented...>::Run(f);
  } catch (const std::exception& e) {
    Finding(typeid(e).name(), e.what());
  } catch (...) {
    Finding("(not a std::exception)", "");
  }
}

}  // namespace seanav::fuzz
