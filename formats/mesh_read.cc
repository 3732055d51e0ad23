#include "formats/mesh_read.h"

#include <algorithm>
#include <charconv>
#include <cctype>
#include <cstdlib>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <string_view>
#include <utility>
#include <vector>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include "formats/input_error.h"
#include "formats/input_file.h"

namespace kine::formats {

namespace {

using Mesh = OpenMesh::PolyMesh_ArrayKernelT<>;

std::string lowercase(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// OpenMesh reports problems on its own global streams; a reader never prints.
void silenceOpenMesh() {
  static std::once_flag once;
  std::call_once(once, [] {
    omerr().disable();
    omlog().disable();
    omout().disable();
  });
}

// A binary STL is an 80-byte header, a little-endian triangle count n and n records of 50
// bytes; ASCII files may also begin with "solid", so the size decides.
bool isBinaryStl(const std::string& text) {
  if (text.size() < 84) return false;
  std::uint32_t n = 0;
  for (int i = 3; i >= 0; --i) n = (n << 8) | static_cast<unsigned char>(text[80 + static_cast<std::size_t>(i)]);
  return 84 + 50 * static_cast<std::uint64_t>(n) == text.size();
}

// OpenMesh's OBJ reader opens the file an `mtllib` line names, relative to the working
// directory when reading from a stream: any path, a FIFO or /dev/zero included. Materials do
// not collide, so those lines become comments.
std::string withoutMaterialLibraries(std::string text) {
  std::size_t line = 0;
  while (line < text.size()) {
    std::size_t p = line;
    while (p < text.size() && (text[p] == ' ' || text[p] == '\t')) ++p;
    if (text.compare(p, 6, "mtllib") == 0) text[p] = '#';
    const std::size_t end = text.find('\n', line);
    if (end == std::string::npos) break;
    line = end + 1;
  }
  return text;
}

// OpenMesh's text readers skip a number they cannot parse ("nan", "inf", "1e999") and the
// vertex with it, renumbering every later one: such a number is an error, at its position.
// Only the lines that hold coordinates are looked at (OBJ "v", STL "vertex", the body of an
// OFF or an ASCII PLY).
void rejectNonFiniteText(const std::string& path, const std::string& text, const std::string& extension) {
  bool in_body = extension == ".off" ? false : extension != ".ply";
  bool first_line = true;
  std::size_t line = 0;
  while (line < text.size()) {
    std::size_t end = text.find('\n', line);
    if (end == std::string::npos) end = text.size();
    const std::string_view l(text.data() + line, end - line);
    std::size_t p = l.find_first_not_of(" \t\r");
    const std::string_view first = p == std::string_view::npos ? std::string_view() : l.substr(p, l.find_first_of(" \t\r", p) - p);
    bool numbers = false;
    if (extension == ".obj") numbers = first == "v";
    if (extension == ".stl") numbers = first == "vertex";
    if (extension == ".off") numbers = !first_line && in_body;
    if (extension == ".ply") numbers = in_body;
    if (extension == ".off") in_body = true;  // after the "OFF" line
    if (extension == ".ply" && first == "end_header") in_body = text.find("format ascii") != std::string::npos;
    first_line = false;
    for (std::size_t i = 0; numbers && i < l.size();) {
      while (i < l.size() && (l[i] == ' ' || l[i] == '\t' || l[i] == '\r')) ++i;
      std::size_t j = i;
      while (j < l.size() && l[j] != ' ' && l[j] != '\t' && l[j] != '\r') ++j;
      if (j > i) {
        const std::string token(l.substr(i, j - i));
        char* stop = nullptr;
        const double value = std::strtod(token.c_str(), &stop);
        // Finite as a float: OpenMesh reads floats, and skips a vertex whose number overflows one.
        if (stop != token.c_str() && !(std::isfinite(value) && std::fabs(value) <= 3.0e38)) {
          throw InputError(path + ":" + lineColumn(text, line + i) + ": expected a finite number, found '" +
                           printable(token.substr(0, 40)) + "'");
        }
      }
      i = j;
    }
    line = end + 1;
  }
}

// Geomview's OFF allows '#' comments, which OpenMesh's reader does not: they are dropped.
std::string withoutComments(std::string text) {
  for (std::size_t p = text.find('#'); p != std::string::npos; p = text.find('#', p)) {
    const std::size_t end = text.find('\n', p);
    text.erase(p, (end == std::string::npos ? text.size() : end) - p);
  }
  return text;
}

// The lines of `text` as views, with the offset where each starts.
struct TextLine {
  std::size_t start = 0;
  std::string_view text;
};
std::vector<TextLine> linesOf(const std::string& text) {
  std::vector<TextLine> lines;
  for (std::size_t line = 0; line < text.size();) {
    std::size_t end = text.find('\n', line);
    if (end == std::string::npos) end = text.size();
    lines.push_back({line, std::string_view(text.data() + line, end - line)});
    line = end + 1;
  }
  return lines;
}

// The whitespace-separated words of a line, each with its offset in the line.
std::vector<std::pair<std::size_t, std::string_view>> wordsOf(std::string_view l) {
  std::vector<std::pair<std::size_t, std::string_view>> words;
  for (std::size_t i = 0; i < l.size();) {
    // Split as OpenMesh's stream reads do: on every white space character (\v and \f too).
    const auto space = [&](std::size_t k) { return std::isspace(static_cast<unsigned char>(l[k])) != 0; };
    while (i < l.size() && space(i)) ++i;
    std::size_t j = i;
    while (j < l.size() && !space(j)) ++j;
    if (j > i) words.emplace_back(i, l.substr(i, j - i));
    i = j;
  }
  return words;
}

// A face corner that names no vertex of the file: OpenMesh either binds it to a vertex it
// added itself while splitting a non-manifold edge (a crate grows metres of boxes) or drops
// the face. Both change the geometry without a word, so such an index is an error at its
// place. OBJ: "f 1 2/5 3//7 -1", indices from 1 (negative: back from the last vertex so far);
// OFF: after the counts, V vertex lines then F face lines "n i1 ... in", indices from 0.
void rejectBadFaceIndices(const std::string& path, const std::string& text, const std::string& extension) {
  const std::vector<TextLine> lines = linesOf(text);
  const auto fail = [&](const TextLine& l, std::size_t at, const std::string& expected, std::string_view found) {
    throw InputError(path + ":" + lineColumn(text, l.start + at) + ": expected " + expected + ", found '" +
                     printable(std::string(found.substr(0, 40))) + "'");
  };
  const auto integer = [](std::string_view w, long long& value) {
    const auto [end, ec] = std::from_chars(w.data(), w.data() + w.size(), value);
    return ec == std::errc() ? static_cast<std::size_t>(end - w.data()) : std::size_t{0};
  };
  if (extension == ".obj") {
    long long total = 0;
    for (const TextLine& l : lines) {
      const auto words = wordsOf(l.text);
      if (!words.empty() && words[0].second == "v") ++total;
    }
    long long sofar = 0;
    for (const TextLine& l : lines) {
      const auto words = wordsOf(l.text);
      if (words.empty()) continue;
      if (words[0].second == "v") {
        // A vertex OpenMesh would skip (fewer than three numbers) renumbers every later one.
        double x = 0;
        for (std::size_t k = 1; k <= 3; ++k) {
          const std::string_view w = k < words.size() ? words[k].second : std::string_view();
          const std::string number(w);
          char* stop = nullptr;
          x = std::strtod(number.c_str(), &stop);
          if (w.empty() || w[0] == '#' || stop != number.c_str() + number.size()) {
            fail(l, k < words.size() ? words[k].first : l.text.size(), "three coordinates on a vertex line", w.empty() ? std::string_view("the line's end") : w);
          }
        }
        (void)x;
        ++sofar;
      }
      if (words[0].second != "f") continue;
      for (std::size_t k = 1; k < words.size(); ++k) {
        const std::string_view w = words[k].second;
        if (w[0] == '#') break;  // a comment to the line's end
        long long index = 0;
        const std::size_t used = integer(w, index);
        const bool whole = used > 0 && (used == w.size() || w[used] == '/');
        const std::string range = "a vertex index from 1 to " + std::to_string(total) + " (or -1 to -" + std::to_string(sofar) + ")";
        if (!whole || index == 0 || index > total || (index < 0 && index < -sofar)) fail(l, words[k].first, range, w);
      }
    }
    return;
  }
  if (extension != ".off") return;
  // The header: "OFF" (or COFF, NOFF, ...), then the counts on the same line or the next one
  // that has words; a binary OFF is OpenMesh's to read.
  std::size_t k = 0;
  while (k < lines.size() && wordsOf(lines[k].text).empty()) ++k;
  if (k == lines.size()) return;
  auto header = wordsOf(lines[k].text);
  if (header[0].second.find("OFF") == std::string_view::npos) return;
  for (const auto& w : header) {
    if (w.second == "BINARY") return;
  }
  if (header.size() < 3) {
    ++k;
    while (k < lines.size() && wordsOf(lines[k].text).empty()) ++k;
    if (k == lines.size()) return;
    header = wordsOf(lines[k].text);
    header.insert(header.begin(), {0, std::string_view()});
  }
  long long vertices = 0, faces = 0;
  if (header.size() < 3 || !integer(header[1].second, vertices) || !integer(header[2].second, faces)) return;
  ++k;
  for (long long v = 0; v < vertices && k < lines.size(); ++k) {
    if (!wordsOf(lines[k].text).empty()) ++v;
  }
  for (long long f = 0; f < faces && k < lines.size(); ++k) {
    const auto words = wordsOf(lines[k].text);
    if (words.empty()) continue;
    ++f;
    long long corners = 0;
    if (integer(words[0].second, corners) != words[0].second.size() || corners < 3) {
      fail(lines[k], words[0].first, "a face's corner count, 3 or more", words[0].second);
    }
    if (static_cast<long long>(words.size()) - 1 < corners) {
      fail(lines[k], words.back().first, std::to_string(corners) + " vertex indices", words.back().second);
    }
    for (long long c = 1; c <= corners; ++c) {
      const std::string_view w = words[static_cast<std::size_t>(c)].second;
      long long index = 0;
      if (integer(w, index) != w.size() || index < 0 || index >= vertices) {
        fail(lines[k], words[static_cast<std::size_t>(c)].first, "a vertex index from 0 to " + std::to_string(vertices - 1), w);
      }
    }
  }
}

// The element counts an OFF or PLY header claims, each at least one byte in the file: a
// claim past the file's size is rejected before OpenMesh reserves memory for it.
void rejectImpossibleCounts(const std::string& path, const std::string& text, const std::string& extension,
                            std::uint64_t& vertices_claimed) {
  std::istringstream in(text);
  std::uint64_t total = 0;
  vertices_claimed = 0;
  std::string word;
  if (extension == ".off") {
    in >> word;  // OFF, COFF, NOFF, ...
    if (word.find("OFF") == std::string::npos) return;  // OpenMesh says what is wrong
    long long v = 0, f = 0;
    if (!(in >> v >> f)) return;
    if (v < 0 || f < 0) throw InputError(path + ": expected vertex and face counts >= 0 in the OFF header, found " + std::to_string(v) + " and " + std::to_string(f));
    vertices_claimed = static_cast<std::uint64_t>(v);
    total = static_cast<std::uint64_t>(v) + static_cast<std::uint64_t>(f);
  } else {
    std::string line;
    while (std::getline(in, line) && line.rfind("end_header", 0) != 0) {
      std::istringstream words(line);
      std::string keyword, name;
      long long count = 0;
      if (words >> keyword >> name >> count && keyword == "element") {
        if (count < 0) throw InputError(path + ": expected element counts >= 0 in the PLY header, found " + std::to_string(count));
        total += static_cast<std::uint64_t>(count);
        if (name == "vertex") vertices_claimed = static_cast<std::uint64_t>(count);
      }
    }
  }
  if (total > text.size()) {
    throw InputError(path + ": expected the header's counts to fit in the file, found " + std::to_string(total) +
                     " elements claimed in " + std::to_string(text.size()) + " bytes");
  }
}

}  // namespace

kine::TriangleMesh readMesh(const std::string& path) {
  const std::string extension = lowercase(std::filesystem::path(path).extension().string());
  if (extension != ".obj" && extension != ".off" && extension != ".ply" && extension != ".stl") {
    throw InputError(path + ": expected a mesh file ending in .obj, .off, .ply or .stl, found " +
                     (extension.empty() ? std::string("no extension") : "'" + printable(extension) + "'"));
  }
  std::string text = readText(path);  // regular files only, size cap
  const std::string format = extension.substr(1);
  if (text.empty()) throw InputError(path + ": expected a " + format + " mesh, found an empty file");
  OpenMesh::IO::Options options;
  if (extension == ".stl") {
    if (isBinaryStl(text)) {
      options += OpenMesh::IO::Options::Binary;
    } else if (text.find("facet") == std::string::npos) {
      throw InputError(path + ": expected an ASCII STL ('solid' ... 'facet normal') or a binary STL of 84 + 50 n bytes, found " +
                       std::to_string(text.size()) + " bytes that are neither");
    }
  }
  if (extension == ".obj") text = withoutMaterialLibraries(std::move(text));
  if (extension == ".off") text = withoutComments(std::move(text));
  std::uint64_t vertices_claimed = 0;
  if (extension == ".off" || extension == ".ply") rejectImpossibleCounts(path, text, extension, vertices_claimed);
  if (!options.check(OpenMesh::IO::Options::Binary)) rejectNonFiniteText(path, text, extension);
  rejectBadFaceIndices(path, text, extension);

  silenceOpenMesh();
  Mesh mesh;
  std::istringstream stream(std::move(text));
  bool ok = false;
  try {
    ok = OpenMesh::IO::read_mesh(mesh, stream, extension, options);
  } catch (const std::bad_alloc&) {
    throw InputError(path + ": expected a " + format + " mesh whose counts fit in memory, found more than can be allocated");
  } catch (const std::exception& e) {
    throw InputError(path + ": expected a " + format + " mesh, found what OpenMesh could not read (" + e.what() + ")");
  }
  if (!ok) throw InputError(path + ": expected a " + format + " mesh, found what OpenMesh could not read (malformed or truncated)");

  if (mesh.n_vertices() < vertices_claimed) {
    throw InputError(path + ": expected " + std::to_string(vertices_claimed) + " vertices as the header says, found " +
                     std::to_string(mesh.n_vertices()) + " (truncated or malformed)");
  }

  kine::TriangleMesh out;
  out.vertices.reserve(mesh.n_vertices());
  for (const auto vh : mesh.vertices()) {
    const auto& p = mesh.point(vh);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
      throw InputError(path + ": expected finite vertex coordinates, found a non-finite value at vertex " +
                       std::to_string(vh.idx() + 1));
    }
    out.vertices.emplace_back(p[0], p[1], p[2]);
  }
  std::vector<int> corners;
  for (const auto fh : mesh.faces()) {
    corners.clear();
    for (const auto vh : mesh.fv_range(fh)) corners.push_back(vh.idx());
    for (std::size_t k = 1; k + 1 < corners.size(); ++k) out.triangles.push_back({corners[0], corners[k], corners[k + 1]});
  }
  if (out.triangles.empty()) {
    throw InputError(path + ": expected a " + format + " mesh with at least one face, found " + std::to_string(out.vertices.size()) +
                     " vertices and no faces");
  }
  return out;
}

}  // namespace kine::formats
