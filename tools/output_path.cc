#include "tools/output_path.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>
#include <stdexcept>

#include <sys/stat.h>

#include "formats/atomic_file.h"

namespace kine::cli {

namespace {

namespace fs = std::filesystem;

// "bvh, gltf, glb or ms", each with `prefix` (".").
std::string alternatives(const std::vector<std::string>& formats, const std::string& prefix = "") {
  std::string out;
  for (std::size_t k = 0; k < formats.size(); ++k) {
    if (k) out += k + 1 == formats.size() ? " or " : ", ";
    out += prefix + formats[k];
  }
  return out;
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

bool writesTwoFiles(const std::string& format) { return format == "gltf"; }

}  // namespace

std::string checkOutputFormat(const std::string& option, const std::string& path, const std::string& format,
                              const std::vector<std::string>& formats) {
  const bool known = std::find(formats.begin(), formats.end(), format) != formats.end();
  if (!format.empty() && !known) throw std::invalid_argument("--format: expected " + alternatives(formats) + ", got '" + format + "'");
  if (path.empty()) throw std::invalid_argument(option + ": expected a file name, got ''");
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw std::invalid_argument(option + ": expected a file, got the folder '" + path + "'");
  if (formats::isSpecialFile(path)) {
    if (format.empty()) {
      throw std::invalid_argument("--format: expected " + alternatives(formats) + " for the device or FIFO '" + path +
                                  "' (no extension to go by), got none");
    }
    if (writesTwoFiles(format)) {
      throw std::invalid_argument(option + ": expected a regular file for --format " + format +
                                  " (a .bin is written beside it), got the device or FIFO '" + path + "'");
    }
    return format;
  }
  const std::string extension = lower(fs::path(path).extension().string());
  if (format.empty()) {
    for (const std::string& f : formats) {
      if (extension == "." + f) return f;
    }
    throw std::invalid_argument(option + ": expected a file ending in " + alternatives(formats, ".") + " (or --format), got '" +
                                path + "'");
  }
  if (extension != "." + format) {
    throw std::invalid_argument(option + ": expected a ." + format + " file for --format " + format + ", got '" + path + "'");
  }
  return format;
}

void checkOutputsAreNotInputs(const std::string& option, const std::vector<std::string>& outputs,
                              const std::vector<std::string>& inputs) {
  // Each file stated once: a folder convert checks every output against every input.
  std::map<std::pair<dev_t, ino_t>, const std::string*> inputFiles;
  for (const std::string& in : inputs) {
    struct stat st {};
    if (!in.empty() && ::stat(in.c_str(), &st) == 0) inputFiles.emplace(std::make_pair(st.st_dev, st.st_ino), &in);
  }
  for (const std::string& out : outputs) {
    struct stat st {};
    if (out.empty() || ::stat(out.c_str(), &st) != 0) continue;
    const auto it = inputFiles.find({st.st_dev, st.st_ino});
    if (it != inputFiles.end()) {
      throw std::invalid_argument(option + ": expected an output that is not an input, got '" + out +
                                  "', the same file as the input '" + *it->second + "'");
    }
  }
}

std::vector<std::string> filesWritten(const std::string& path, const std::string& format) {
  if (!writesTwoFiles(format)) return {path};
  // As formats::writeGltf does: the .bin goes beside the file a symlink points to.
  return {path, fs::path(formats::resolveOutputPath(path)).replace_extension(".bin").string()};
}

}  // namespace kine::cli
