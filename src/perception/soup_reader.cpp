// Pre-parse checks and CGAL polygon-soup reading of mesh files (the only TU with CGAL's mesh I/O).
#include "soup_reader.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <exception>
#include <fstream>
#include <new>
#include <sstream>
#include <vector>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>

namespace medial_grasp {
namespace detail {
namespace {

using Point = CGAL::Exact_predicates_inexact_constructions_kernel::Point_3;

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

Status invalid(const std::string& path, const std::string& what) {
  return Status(StatusCode::kInvalidInput, path + ": " + what);
}

// Polygons with more corners than this are refused (a hostile file could otherwise make the fan
// triangulation allocate without bound).
constexpr std::size_t kMaxPolygonVertices = 65536;

// Parses a whole token as a finite double; false for "nan", "inf", overflow or trailing junk.
bool finite_number(const std::string& token, double* value) {
  if (token.empty()) return false;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(token.c_str(), &end);
  if (end != token.c_str() + token.size() || errno == ERANGE || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

// Parses a whole token as a decimal integer (optional sign) that fits in 62 bits.
bool integer_token(const std::string& token, long long* value) {
  std::size_t i = token.empty() || (token[0] != '-' && token[0] != '+') ? 0 : 1;
  if (i == token.size() || token.size() - i > 18) return false;
  long long v = 0;
  for (; i < token.size(); ++i) {
    if (token[i] < '0' || token[i] > '9') return false;
    v = 10 * v + (token[i] - '0');
  }
  *value = token[0] == '-' ? -v : v;
  return true;
}

std::string shown(const std::string& token) {
  return "'" + (token.size() > 40 ? token.substr(0, 40) + "..." : token) + "'";
}

Status line_error(const std::string& path, std::size_t line, const std::string& what) {
  std::ostringstream msg;
  msg << "line " << line << ": " << what;
  return invalid(path, msg.str());
}

// OBJ text checked line by line before CGAL sees it: finite vertex coordinates, face indices that
// are integers, non-zero and within the vertices defined so far (negative ones relative), no NUL
// bytes, bounded polygon sizes and counts. Texture and normal lines are not checked.
Status check_obj(const std::string& path, const SoupLimits& limits) {
  std::ifstream in(path, std::ios::binary);
  std::string line, token;
  std::size_t number = 0, vertices = 0, faces = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.find('\0') != std::string::npos) {
      return line_error(path, number, "contains a NUL byte (binary data, not a text OBJ file)");
    }
    std::istringstream ls(line);
    std::string key;
    if (!(ls >> key) || key[0] == '#') continue;
    if (key == "v") {
      for (int k = 0; k < 3; ++k) {
        double v = 0.0;
        if (!(ls >> token)) return line_error(path, number, "vertex with fewer than 3 coordinates");
        if (!finite_number(token, &v)) {
          return line_error(path, number, "vertex coordinate " + shown(token) + " is not a finite number");
        }
      }
      if (++vertices > limits.max_vertices) {
        std::ostringstream msg;
        msg << "more than the limit of " << limits.max_vertices << " vertices";
        return line_error(path, number, msg.str());
      }
    } else if (key == "f" || key == "l" || key == "p") {
      std::size_t corners = 0;
      while (ls >> token) {
        const std::string first = token.substr(0, token.find('/'));
        long long index = 0;
        if (!integer_token(first, &index)) {
          return line_error(path, number, "face index " + shown(token) + " is not an integer");
        }
        for (std::size_t slash = token.find('/'); slash != std::string::npos; slash = token.find('/', slash + 1)) {
          const std::size_t next = token.find('/', slash + 1);
          const std::string part = token.substr(slash + 1, next == std::string::npos ? std::string::npos : next - slash - 1);
          long long unused = 0;
          if (!part.empty() && !integer_token(part, &unused)) {
            return line_error(path, number, "face index " + shown(token) + " has a non-integer texture/normal part");
          }
        }
        if (index == 0) return line_error(path, number, "face index 0 (OBJ indices start at 1)");
        const long long n = static_cast<long long>(vertices);
        if (index > n || -index > n) {
          std::ostringstream msg;
          msg << "face index " << index << " out of range: " << vertices << " vertices defined so far";
          return line_error(path, number, msg.str());
        }
        if (++corners > kMaxPolygonVertices) {
          std::ostringstream msg;
          msg << "polygon with more than " << kMaxPolygonVertices << " corners";
          return line_error(path, number, msg.str());
        }
      }
      if (key == "f" && ++faces > limits.max_faces) {
        std::ostringstream msg;
        msg << "more than the limit of " << limits.max_faces << " faces";
        return line_error(path, number, msg.str());
      }
    }
  }
  if (vertices == 0) return invalid(path, "no vertex ('v') lines: not an OBJ mesh");
  if (faces == 0) return invalid(path, "no face ('f') lines: an OBJ point cloud, not a mesh");
  return Status();
}

// ASCII STL structure as CGAL's reader walks it (case-sensitive keywords, whitespace-separated):
// every 'facet' closes with 'endfacet' after exactly three 'vertex' entries, and 'endsolid' closes
// the solid. Names the facet and line where a truncated or non-triangle file goes wrong.
Status check_stl_ascii_structure(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line, token;
  std::size_t number = 0, facets = 0, corners = 0, facet_line = 0;
  bool in_facet = false, endsolid = false;
  while (std::getline(in, line)) {
    ++number;
    std::istringstream ls(line);
    while (ls >> token) {
      if (token == "facet" && !in_facet) {
        in_facet = true;
        corners = 0;
        facet_line = number;
      } else if (token == "vertex" && in_facet) {
        if (++corners > 3) {
          std::ostringstream msg;
          msg << "facet " << facets << " has more than 3 vertices (only triangles are supported)";
          return line_error(path, number, msg.str());
        }
      } else if (token == "endfacet" && in_facet) {
        if (corners != 3) {
          std::ostringstream msg;
          msg << "facet " << facets << " has " << corners << " vertices, expected 3";
          return line_error(path, number, msg.str());
        }
        in_facet = false;
        ++facets;
      } else if (token == "endsolid" && !in_facet) {
        endsolid = true;
      }
    }
  }
  if (in_facet) {
    std::ostringstream msg;
    msg << "file ends inside facet " << facets << " (opened on line " << facet_line << ", " << corners
        << " of 3 vertices read): truncated ASCII STL";
    return invalid(path, msg.str());
  }
  if (!endsolid) return invalid(path, "no 'endsolid' after the last facet: truncated ASCII STL");
  return Status();
}

// ASCII STL: every 'vertex' is followed by three finite numbers; no NUL bytes; bounded count.
Status check_stl_ascii(const std::string& path, const SoupLimits& limits) {
  std::ifstream in(path, std::ios::binary);
  std::string line, token;
  std::size_t number = 0, vertices = 0;
  while (std::getline(in, line)) {
    ++number;
    if (line.find('\0') != std::string::npos) {
      return line_error(path, number, "contains a NUL byte (binary data in an ASCII STL)");
    }
    std::istringstream ls(line);
    while (ls >> token) {
      if (lower(token) != "vertex") continue;
      for (int k = 0; k < 3; ++k) {
        double v = 0.0;
        if (!(ls >> token)) return line_error(path, number, "vertex with fewer than 3 coordinates");
        if (!finite_number(token, &v)) {
          return line_error(path, number, "vertex coordinate " + shown(token) + " is not a finite number");
        }
      }
      if (++vertices > 3 * limits.max_faces) {
        std::ostringstream msg;
        msg << "more than the limit of " << limits.max_faces << " triangles";
        return line_error(path, number, msg.str());
      }
    }
  }
  return check_stl_ascii_structure(path);
}

// Reads at most `n` bytes from the start of the file.
std::string head_bytes(const std::string& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  std::string buf(n, '\0');
  in.read(&buf[0], static_cast<std::streamsize>(n));
  buf.resize(static_cast<std::size_t>(in.gcount()));
  return buf;
}

Status check_counts(const std::string& path, std::size_t vertices, std::size_t faces, const SoupLimits& limits) {
  std::ostringstream msg;
  if (vertices > limits.max_vertices) {
    msg << "header claims " << vertices << " vertices, more than the limit of " << limits.max_vertices;
  } else if (faces > limits.max_faces) {
    msg << "header claims " << faces << " faces, more than the limit of " << limits.max_faces;
  } else {
    return Status();
  }
  return invalid(path, msg.str());
}

Status check_stl(const std::string& path, std::size_t size, const SoupLimits& limits) {
  const std::string head = head_bytes(path, 1024);
  // ASCII STL starts with "solid" and has "facet" soon after; binary files may also start with
  // "solid" in their 80-byte comment, so decide on the second word.
  // A binary file whose size matches its triangle count exactly is binary whatever its comment says.
  std::uint32_t count = 0;
  if (head.size() >= 84) std::memcpy(&count, head.data() + 80, 4);
  const bool exact_binary = size >= 84 && 84 + 50ull * count == size;
  const bool ascii = !exact_binary && lower(head.substr(0, 5)) == "solid" && lower(head).find("facet") != std::string::npos;
  if (ascii) return check_stl_ascii(path, limits);
  if (size < 84) {
    std::ostringstream msg;
    msg << "binary STL truncated: " << size << " bytes, shorter than the 84-byte header";
    return invalid(path, msg.str());
  }
  std::uint32_t n = 0;
  std::memcpy(&n, head.data() + 80, 4);
  const std::uint64_t need = 84 + 50ull * n;
  if (Status s = check_counts(path, 3ull * n, n, limits); !s.ok()) return s;
  if (need > size) {
    std::ostringstream msg;
    msg << "binary STL claims " << n << " triangles (" << need << " bytes) but the file has " << size
        << " bytes (truncated or lying count)";
    return invalid(path, msg.str());
  }
  if (size - need >= 50) {
    std::ostringstream msg;
    msg << "binary STL claims " << n << " triangles (" << need << " bytes) but the file has " << size
        << " bytes, room for " << (size - 84) / 50 << " triangles (lying count)";
    return invalid(path, msg.str());
  }
  // CGAL's STL reader merges equal points through an ordered map, where a NaN compares equal to
  // anything and silently vanishes: check every coordinate here (the size is bounded above).
  std::ifstream in(path, std::ios::binary);
  in.seekg(84);
  char tri[50];
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!in.read(tri, 50)) return invalid(path, "binary STL truncated while checking coordinates");
    for (int k = 3; k < 12; ++k) {
      float v = 0.0f;
      std::memcpy(&v, tri + 4 * k, 4);
      if (!std::isfinite(v)) {
        std::ostringstream msg;
        msg << "triangle " << i << " has a non-finite coordinate (" << v << ")";
        return invalid(path, msg.str());
      }
    }
  }
  return Status();
}

// One property of a PLY element: a scalar, or a list with its length type.
struct PlyProperty {
  std::string name;
  std::string type;        // scalar type, or the item type of a list
  std::string count_type;  // list length type; empty for a scalar
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

// Bytes of the PLY types CGAL's reader knows (char..double and their int8..float64 names); 0 for
// any other type (CGAL would skip it silently and misread every value after it).
std::size_t ply_type_bytes(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" || t == "float32") return 4;
  if (t == "double" || t == "float64") return 8;
  return 0;
}

bool ply_float_type(const std::string& t) {
  return t == "float" || t == "float32" || t == "double" || t == "float64";
}

// Range of an integer PLY type.
void ply_int_range(const std::string& t, long long* lo, long long* hi) {
  const bool is_unsigned = t[0] == 'u';
  const int bits = static_cast<int>(8 * ply_type_bytes(t));
  *lo = is_unsigned ? 0 : -(1LL << (bits - 1));
  *hi = is_unsigned ? (1LL << bits) - 1 : (1LL << (bits - 1)) - 1;
}

enum class PlyRead { kOk, kEnd, kBad };

template <typename T>
double bytes_as(const unsigned char* b) {
  T t{};
  std::memcpy(&t, b, sizeof t);
  return static_cast<double>(t);
}

// Reads one value of `type` from the body: a whitespace-separated token in ASCII (`binary` 0), or
// its bytes (1 little, 2 big endian). `token` gets the ASCII text (for messages).
PlyRead read_ply_value(std::istream& in, int binary, const std::string& type, double* value, std::string* token) {
  if (binary == 0) {
    if (!(in >> *token)) return PlyRead::kEnd;
    if (ply_float_type(type)) return finite_number(*token, value) ? PlyRead::kOk : PlyRead::kBad;
    long long v = 0, lo = 0, hi = 0;
    ply_int_range(type, &lo, &hi);
    if (!integer_token(*token, &v) || v < lo || v > hi) return PlyRead::kBad;
    *value = static_cast<double>(v);
    return PlyRead::kOk;
  }
  const std::size_t n = ply_type_bytes(type);
  unsigned char b[8] = {};
  if (!in.read(reinterpret_cast<char*>(b), static_cast<std::streamsize>(n))) return PlyRead::kEnd;
  if (binary == 2) std::reverse(b, b + n);  // the host is little endian (x86-64, aarch64)
  if (type == "char" || type == "int8") *value = bytes_as<std::int8_t>(b);
  if (type == "uchar" || type == "uint8") *value = bytes_as<std::uint8_t>(b);
  if (type == "short" || type == "int16") *value = bytes_as<std::int16_t>(b);
  if (type == "ushort" || type == "uint16") *value = bytes_as<std::uint16_t>(b);
  if (type == "int" || type == "int32") *value = bytes_as<std::int32_t>(b);
  if (type == "uint" || type == "uint32") *value = bytes_as<std::uint32_t>(b);
  if (type == "float" || type == "float32") *value = bytes_as<float>(b);
  if (type == "double" || type == "float64") *value = bytes_as<double>(b);
  if (!ply_float_type(type)) *token = std::to_string(static_cast<long long>(*value));
  return PlyRead::kOk;
}

// PLY header and body checked the way CGAL's reader walks them: a known format on line 2, known
// property types, element counts within the limits and the file size, then every value of every
// element: present (not truncated), numeric, finite vertex coordinates, list lengths within the
// polygon limit and face indices within [0, vertex count).
Status check_ply(const std::string& path, std::size_t size, const SoupLimits& limits) {
  const std::string head = head_bytes(path, 65536);
  const std::size_t end = head.find("end_header");
  if (head.compare(0, 3, "ply") != 0) return invalid(path, "not a PLY file (no 'ply' magic)");
  if (end == std::string::npos) return invalid(path, "PLY header has no end_header within 64 KiB");
  std::istringstream in(head.substr(0, end));
  std::string line;
  std::vector<PlyElement> elements;
  int binary = -1;
  std::uint64_t vertices = 0, faces = 0, vertex_bytes = 0;
  for (std::size_t number = 1; std::getline(in, line); ++number) {
    std::istringstream ls(line);
    std::string word;
    ls >> word;
    if (number == 2) {
      std::string format, version;
      if (word != "format" || !(ls >> format >> version)) {
        return invalid(path, "PLY line 2 is not 'format <ascii|binary_little_endian|binary_big_endian> <version>'");
      }
      if (format == "ascii") binary = 0;
      if (format == "binary_little_endian") binary = 1;
      if (format == "binary_big_endian") binary = 2;
      if (binary < 0) {
        return invalid(path, "PLY format " + shown(format) + " is not ascii, binary_little_endian or binary_big_endian");
      }
    } else if (word == "element") {
      std::string element, count;
      ls >> element >> count;
      if (count.empty() || count.find_first_not_of("0123456789") != std::string::npos || count.size() > 18) {
        return invalid(path, "PLY element '" + element + "' has a malformed count '" + count + "'");
      }
      elements.push_back({element, std::stoull(count), {}});
      if (element == "vertex") vertices = elements.back().count;
      if (element == "face") faces = elements.back().count;
    } else if (word == "property") {
      PlyProperty p;
      std::string type;
      ls >> type;
      if (type == "list") {
        ls >> p.count_type >> p.type >> p.name;
      } else {
        p.type = type;
        ls >> p.name;
      }
      std::ostringstream where;
      where << "PLY header line " << number << ": property " << shown(p.name);
      if (elements.empty()) return invalid(path, where.str() + " comes before any element");
      for (const std::string* t : {&p.type, &p.count_type}) {
        if ((t == &p.type || !t->empty()) && ply_type_bytes(*t) == 0) {
          return invalid(path, where.str() + " has the unknown type " + shown(*t) +
                                   " (char, uchar, short, ushort, int, uint, float, double or int8..float64)");
        }
      }
      if (!p.count_type.empty() && ply_float_type(p.count_type)) {
        return invalid(path, where.str() + " has a list length of floating-point type " + shown(p.count_type));
      }
      if (elements.back().name == "vertex") vertex_bytes += ply_type_bytes(p.type);
      elements.back().properties.push_back(p);
    } else if (number > 1 && !word.empty() && word != "comment" && word != "obj_info") {
      std::ostringstream msg;
      msg << "PLY header line " << number << " starts with " << shown(word)
          << ", not element, property, comment or obj_info";
      return invalid(path, msg.str());
    }
  }
  if (binary < 0) return invalid(path, "PLY header has no format line");
  // Other elements than vertex and face are read (and skipped) entry by entry too: their counts
  // are bounded like those, and an element without properties must be empty (4e9 entries of
  // nothing cost a tiny file nothing and the readers seconds of CPU).
  for (const PlyElement& e : elements) {
    const std::uint64_t limit = std::max<std::uint64_t>(limits.max_vertices, limits.max_faces);
    std::ostringstream msg;
    if (e.count > limit) {
      msg << "PLY element " << shown(e.name) << " has " << e.count << " entries, more than the limit of " << limit;
      return invalid(path, msg.str());
    }
    if (e.count > 0 && e.properties.empty()) {
      msg << "PLY element " << shown(e.name) << " has " << e.count << " entries but no properties";
      return invalid(path, msg.str());
    }
  }
  if (Status s = check_counts(path, vertices, faces, limits); !s.ok()) return s;
  // Each vertex needs at least its properties, each face a count and three indices; in ASCII at
  // least two characters per value.
  const std::uint64_t need = binary ? vertices * vertex_bytes + faces * 13 : vertices * 6 + faces * 8;
  if (need > size) {
    std::ostringstream msg;
    msg << "PLY header claims " << vertices << " vertices and " << faces << " faces, needing at least "
        << need << " bytes, but the file has " << size << " bytes (truncated or lying counts)";
    return invalid(path, msg.str());
  }
  // The body starts after the end_header line.
  const std::size_t body = head.find('\n', end);
  std::ifstream data(path, std::ios::binary);
  if (body != std::string::npos) data.seekg(static_cast<std::streamoff>(body + 1));
  if (body == std::string::npos) data.setstate(std::ios::eofbit | std::ios::failbit);
  std::string token;
  for (const PlyElement& e : elements) {
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    for (std::uint64_t i = 0; i < e.count; ++i) {
      for (const PlyProperty& p : e.properties) {
        // Built only for a message (the loop runs for every value of the file).
        auto where = [&] {
          std::ostringstream w;
          w << e.name << " " << i << " (of " << e.count << "), property " << shown(p.name);
          return w.str();
        };
        auto failure = [&](PlyRead r, const std::string& type) {
          if (r == PlyRead::kEnd) {
            return invalid(path, "file ends in " + where() + ": truncated PLY or lying element counts");
          }
          return invalid(path, where() + ": " + shown(token) + " is not a " +
                                   (ply_float_type(type) ? "finite number" : "valid " + type + " value"));
        };
        double v = 0.0;
        if (p.count_type.empty()) {
          if (const PlyRead r = read_ply_value(data, binary, p.type, &v, &token); r != PlyRead::kOk) {
            return failure(r, p.type);
          }
          if (is_vertex && (p.name == "x" || p.name == "y" || p.name == "z") && !std::isfinite(v)) {
            std::ostringstream msg;
            msg << where() << ": coordinate " << v << " is not finite";
            return invalid(path, msg.str());
          }
          continue;
        }
        if (const PlyRead r = read_ply_value(data, binary, p.count_type, &v, &token); r != PlyRead::kOk) {
          return failure(r, p.count_type);
        }
        if (v < 0.0 || v > static_cast<double>(kMaxPolygonVertices)) {
          std::ostringstream msg;
          msg << where() << ": list length " << v << " is negative or more than the limit of "
              << kMaxPolygonVertices;
          return invalid(path, msg.str());
        }
        const auto length = static_cast<std::size_t>(v);
        const bool indices = is_face && (p.name == "vertex_indices" || p.name == "vertex_index");
        for (std::size_t k = 0; k < length; ++k) {
          if (const PlyRead r = read_ply_value(data, binary, p.type, &v, &token); r != PlyRead::kOk) {
            if (r == PlyRead::kEnd) {
              std::ostringstream msg;
              msg << "file ends in " << where() << " after " << k << " of the " << length
                  << " items its list length announces (truncated PLY or a bad list length)";
              return invalid(path, msg.str());
            }
            return failure(r, p.type);
          }
          if (indices && !(v >= 0.0 && v < static_cast<double>(vertices) && v == std::floor(v))) {
            std::ostringstream msg;
            msg << e.name << " " << i << " indexes vertex " << v << ", out of range [0, " << vertices << ")";
            return invalid(path, msg.str());
          }
        }
      }
    }
  }
  return Status();
}

// ASCII OFF body read the way CGAL's scanner reads it: after the header keyword and the counts,
// one vertex per line and one face per line ('#' starts a comment, blank lines are skipped).
// Checks that every vertex line starts with finite coordinates (three, four for 4OFF), every face
// line with an integer corner count followed by that many integer indices in [0, nv), and that the
// file holds as many lines as the header claims. BINARY, nOFF and SKEL files are left to CGAL.
Status check_off_body(const std::string& path, std::uint64_t nv, std::uint64_t nf) {
  std::ifstream in(path, std::ios::binary);
  std::string line, token;
  std::size_t number = 0;
  enum { kKeyword, kCounts, kVertices, kFaces } state = kKeyword;
  std::size_t coordinates = 3, counts = 0;
  std::uint64_t vertex = 0, face = 0;
  while ((vertex < nv || face < nf) && std::getline(in, line)) {
    ++number;
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream ls(line);
    if (state == kKeyword || state == kCounts) {
      if (state == kKeyword && ls >> token) {
        const std::size_t off = token.find("OFF");
        if (off == std::string::npos || off + 3 != token.size() || token.find('n') != std::string::npos) return Status();
        if (token.find('4') != std::string::npos) coordinates = 4;
        state = kCounts;
      }
      while (state == kCounts && ls >> token) {
        if (token == "BINARY") return Status();
        if (++counts == 2) state = nv > 0 ? kVertices : kFaces;
      }
      continue;  // the rest of the counts line (the edge count) is not used
    }
    std::vector<std::string> tokens;
    while (ls >> token) tokens.push_back(token);
    if (tokens.empty()) continue;
    std::ostringstream msg;
    if (state == kVertices) {
      if (tokens.size() < coordinates) {
        msg << "vertex " << vertex << " has " << tokens.size() << " coordinates, expected " << coordinates;
        return line_error(path, number, msg.str());
      }
      for (std::size_t k = 0; k < coordinates; ++k) {
        double v = 0.0;
        if (!finite_number(tokens[k], &v)) {
          msg << "vertex " << vertex << " coordinate " << shown(tokens[k]) << " is not a finite number";
          return line_error(path, number, msg.str());
        }
      }
      if (++vertex == nv) state = kFaces;
      continue;
    }
    long long corners = 0;
    if (!integer_token(tokens[0], &corners) || corners < 0 ||
        corners > static_cast<long long>(kMaxPolygonVertices)) {
      msg << "face " << face << " corner count " << shown(tokens[0]) << " is not an integer in [0, "
          << kMaxPolygonVertices << "]";
      return line_error(path, number, msg.str());
    }
    if (tokens.size() < static_cast<std::size_t>(corners) + 1) {
      msg << "face " << face << " announces " << corners << " corners but lists " << tokens.size() - 1
          << " indices";
      return line_error(path, number, msg.str());
    }
    for (long long k = 1; k <= corners; ++k) {
      long long index = 0;
      if (!integer_token(tokens[k], &index)) {
        msg << "face " << face << " index " << shown(tokens[k]) << " is not an integer";
        return line_error(path, number, msg.str());
      }
      if (index < 0 || static_cast<std::uint64_t>(index) >= nv) {
        msg << "face " << face << " indexes vertex " << index << ", out of range [0, " << nv << ")";
        return line_error(path, number, msg.str());
      }
    }
    ++face;
  }
  if (vertex < nv || face < nf) {
    std::ostringstream msg;
    msg << "OFF header claims " << nv << " vertices and " << nf << " faces but the file ends after " << vertex
        << " vertex and " << face << " face lines (line " << number << "): truncated or lying counts";
    return invalid(path, msg.str());
  }
  return Status();
}

Status check_off(const std::string& path, std::size_t size, const SoupLimits& limits) {
  const std::string head = head_bytes(path, 4096);
  std::istringstream in(head);
  std::string word;
  in >> word;
  if (word.find("OFF") == std::string::npos) return invalid(path, "not an OFF file (no 'OFF' magic)");
  if (word.size() > 3 && word.compare(word.size() - 3, 3, "OFF") == 0 && word != "OFF") {
    // COFF, NOFF, ...: counts follow the same way.
  }
  std::string line;
  std::uint64_t nv = 0, nf = 0;
  // Skip comments, then read "nv nf ne".
  std::string tok;
  std::vector<std::string> counts;
  while (counts.size() < 2 && in >> tok) {
    if (tok[0] == '#') {
      std::getline(in, line);
      continue;
    }
    if (tok == "BINARY") continue;
    counts.push_back(tok);
  }
  if (counts.size() < 2) return invalid(path, "OFF header has no vertex and face counts");
  for (const auto& c : counts) {
    if (c.find_first_not_of("0123456789") != std::string::npos || c.size() > 18) {
      return invalid(path, "OFF header has a malformed count '" + c + "'");
    }
  }
  nv = std::stoull(counts[0]);
  nf = std::stoull(counts[1]);
  if (Status s = check_counts(path, nv, nf, limits); !s.ok()) return s;
  const std::uint64_t need = nv * 6 + nf * 8;  // "0 0 0\n" and "3 0 1 2\n" at least
  if (need > size) {
    std::ostringstream msg;
    msg << "OFF header claims " << nv << " vertices and " << nf << " faces, needing at least " << need
        << " bytes, but the file has " << size << " bytes (truncated or lying counts)";
    return invalid(path, msg.str());
  }
  return check_off_body(path, nv, nf);
}

struct ParseJob {
  std::string path;
  std::string format;
  std::vector<Eigen::Vector3d> points;
  std::vector<std::vector<std::size_t>> polygons;
  std::string error;
};

// Reads the soup with CGAL; returns false with job->error set on failure.
bool parse(ParseJob* job) {
  std::vector<Point> pts;
  std::vector<std::vector<std::size_t>> polys;
  bool ok = false;
  try {
    const auto np = CGAL::parameters::verbose(false);
    if (job->format == "obj") ok = CGAL::IO::read_OBJ(job->path, pts, polys, np);
    if (job->format == "off") ok = CGAL::IO::read_OFF(job->path, pts, polys, np);
    if (job->format == "ply") ok = CGAL::IO::read_PLY(job->path, pts, polys, np);
    if (job->format == "stl") ok = CGAL::IO::read_STL(job->path, pts, polys, np);
  } catch (const std::bad_alloc&) {
    job->error = "out of memory while parsing (file too large or lying counts)";
    return false;
  } catch (const std::exception& e) {
    job->error = std::string("parse error: ") + e.what();
    return false;
  }
  if (!ok) {
    job->error = "CGAL's " + job->format + " reader rejected it (a malformed or non-finite number, an index out of "
                 "range, truncated data or an unsupported element)";
    return false;
  }
  job->points.reserve(pts.size());
  for (const auto& p : pts) job->points.emplace_back(p.x(), p.y(), p.z());
  job->polygons = std::move(polys);
  return true;
}

struct WireHeader {
  std::uint32_t magic = 0x4D475350;  // "MGSP"
  std::uint32_t ok = 0;
  std::uint64_t points = 0;
  std::uint64_t polygons = 0;
  std::uint64_t indices = 0;
  std::uint64_t error_bytes = 0;
};

// The helper's side of read_polygon_soup_file(): parse `path` as `format`, write the soup (or
// the reason) to `fd`.
int write_parsed_soup(ParseJob* job, int fd) {
  WireHeader h;
  if (!parse(job)) {
    h.ok = 0;
    h.error_bytes = job->error.size();
    write_exact(fd, &h, sizeof h);
    write_exact(fd, job->error.data(), job->error.size());
    return 0;
  }
  h.ok = 1;
  h.points = job->points.size();
  h.polygons = job->polygons.size();
  for (const auto& p : job->polygons) h.indices += p.size();
  if (!write_exact(fd, &h, sizeof h)) return 3;
  for (const auto& p : job->points) {
    if (!write_exact(fd, p.data(), 3 * sizeof(double))) return 3;
  }
  std::vector<std::uint64_t> buf;
  for (const auto& poly : job->polygons) {
    buf.clear();
    buf.push_back(poly.size());
    buf.insert(buf.end(), poly.begin(), poly.end());
    if (!write_exact(fd, buf.data(), buf.size() * sizeof(std::uint64_t))) return 3;
  }
  return 0;
}

struct ReadCtx {
  const SoupLimits* limits;
  ParseJob* job;
};

Status parent_read(int fd, void* ctx) {
  auto* rc = static_cast<ReadCtx*>(ctx);
  ParseJob& job = *rc->job;
  WireHeader h;
  const Status truncated(StatusCode::kInternal, job.path + ": the parser process ended without a complete result");
  if (!read_exact(fd, &h, sizeof h) || h.magic != WireHeader().magic) return truncated;
  if (!h.ok) {
    if (h.error_bytes > 4096) return truncated;
    std::string err(h.error_bytes, '\0');
    if (!read_exact(fd, &err[0], err.size())) return truncated;
    return invalid(job.path, err);
  }
  std::ostringstream msg;
  if (h.points > rc->limits->max_vertices) {
    msg << "file holds " << h.points << " vertices, more than the limit of " << rc->limits->max_vertices;
    return invalid(job.path, msg.str());
  }
  if (h.polygons > rc->limits->max_faces || h.indices > 16 * rc->limits->max_faces) {
    msg << "file holds " << h.polygons << " polygons, more than the limit of " << rc->limits->max_faces;
    return invalid(job.path, msg.str());
  }
  job.points.resize(h.points);
  for (auto& p : job.points) {
    if (!read_exact(fd, p.data(), 3 * sizeof(double))) return truncated;
  }
  job.polygons.resize(h.polygons);
  std::uint64_t used = 0;
  for (auto& poly : job.polygons) {
    std::uint64_t n = 0;
    if (!read_exact(fd, &n, sizeof n)) return truncated;
    used += n;
    if (used > h.indices) return truncated;
    if (n > kMaxPolygonVertices) {
      msg << "polygon " << (&poly - job.polygons.data()) << " has " << n << " corners, more than the limit of "
          << kMaxPolygonVertices;
      return invalid(job.path, msg.str());
    }
    poly.resize(n);
    for (auto& i : poly) {
      std::uint64_t v = 0;
      if (!read_exact(fd, &v, sizeof v)) return truncated;
      i = v;
    }
  }
  return Status();
}

}  // namespace

int soup_parser_child(const std::vector<std::string>& arguments, int /*input_fd*/, int out_fd) {
  if (arguments.size() != 2) return 2;
  ParseJob job;
  job.format = arguments[0];
  job.path = arguments[1];
  return write_parsed_soup(&job, out_fd);
}

Status read_polygon_soup_file(const std::string& path, const SoupLimits& limits,
                              std::vector<Eigen::Vector3d>* points,
                              std::vector<std::vector<std::size_t>>* polygons, std::string* format,
                              std::size_t* file_bytes) {
  struct stat st {};
  if (path.empty()) return Status(StatusCode::kInvalidInput, "empty path given as mesh file");
  if (::stat(path.c_str(), &st) != 0) {
    return Status(StatusCode::kIoError, path + ": no such file (and not a built-in object name): " +
                                            std::strerror(errno));
  }
  if (S_ISDIR(st.st_mode)) return invalid(path, "is a directory, not a mesh file");
  if (!S_ISREG(st.st_mode)) return invalid(path, "is not a regular file");
  const auto size = static_cast<std::size_t>(st.st_size);
  *file_bytes = size;
  if (size == 0) return invalid(path, "empty file (0 bytes)");
  if (size > limits.max_file_bytes) {
    std::ostringstream msg;
    msg << "file has " << size << " bytes, more than the limit of " << limits.max_file_bytes;
    return invalid(path, msg.str());
  }
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) return Status(StatusCode::kIoError, path + ": cannot open for reading: " + std::strerror(errno));
  }
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  const std::string ext = dot == std::string::npos || (slash != std::string::npos && dot < slash)
                              ? std::string()
                              : lower(path.substr(dot + 1));
  if (ext != "obj" && ext != "stl" && ext != "ply" && ext != "off") {
    return invalid(path, "unknown mesh extension '" + ext + "' (expected .obj, .stl, .ply or .off, .bt/.ot for OctoMaps)");
  }
  *format = ext;
  Status pre;
  if (ext == "stl") pre = check_stl(path, size, limits);
  if (ext == "ply") pre = check_ply(path, size, limits);
  if (ext == "off") pre = check_off(path, size, limits);
  if (ext == "obj") pre = check_obj(path, limits);
  if (!pre.ok()) return pre;

  ParseJob job;
  job.path = path;
  job.format = ext;
  if (limits.isolate) {
    ReadCtx rc{&limits, &job};
    // Limits grow with the file (CGAL needs a few times its size and reads several MB/s), so a small
    // hostile file fails within a second and a few tens of MiB; the options cap them.
    std::size_t memory = (std::size_t{64} << 20) + 16 * size;
    if (limits.child_memory_bytes > 0) memory = std::min(memory, limits.child_memory_bytes);
    const unsigned slow = address_space_limit_enforced() ? 1 : 5;  // sanitizers run slower
    const unsigned cpu = std::max(1u, std::min(limits.child_cpu_seconds,
                                               slow * (1 + static_cast<unsigned>(size >> 22))));
    const ParserRequest request{"soup", {ext, path}, nullptr};
    const Status s = run_isolated(path, memory, cpu, request, &parent_read, &rc);
    if (!s.ok()) return s;
  } else if (!parse(&job)) {
    return invalid(path, job.error);
  }
  *points = std::move(job.points);
  *polygons = std::move(job.polygons);
  return Status();
}

}  // namespace detail
}  // namespace medial_grasp
