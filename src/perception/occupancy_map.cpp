// OctoMap input, simulated depth scans and occupancy sampling (the only TU with octomap headers).
#include "medial_grasp/perception/occupancy_map.hpp"

#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <octomap/OcTree.h>
#include <octomap/octomap.h>

#include "medial_grasp/perception/mesh_query.hpp"
#include "sample_merger.hpp"
#include "parser_process.hpp"

namespace medial_grasp {

struct OccupancyMap::Impl {
  std::unique_ptr<octomap::OcTree> tree;
};

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::size_t kMaxMapBytes = std::size_t{512} << 20;

octomap::point3d to_octo(const Eigen::Vector3d& p) {
  return octomap::point3d(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
}
Eigen::Vector3d to_eigen(const octomap::point3d& p) { return Eigen::Vector3d(p.x(), p.y(), p.z()); }

std::string extension(const std::string& path) {
  const std::size_t dot = path.find_last_of('.');
  const std::size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot + 1);
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

struct LoadJob {
  std::string path;
  std::string ext;
  std::string bytes;  // full (.ot) serialisation of the tree, filled in the parent
  const OctomapBlob* blob = nullptr;  // a received map instead of the file `path`
};

// Accepted leaf sizes at the finest depth [m] and the most finest-resolution voxels the occupied
// leaves may expand to (occupied_voxel_centers(), the voxel boundary mesh): a few bytes describing
// one huge pruned leaf must not make the reader allocate without bound.
constexpr double kMinResolution = 1e-5;
constexpr double kMaxResolution = 10.0;
constexpr double kMaxFinestVoxels = 2e6;

// The first ERROR line octomap printed to the captured stderr, without its prefix.
std::string octomap_error_line(int log_fd) {
  if (log_fd < 0) return "";
  std::cerr.flush();
  std::fflush(stderr);
  char buf[4096];
  const off_t end = ::lseek(log_fd, 0, SEEK_CUR);
  if (end <= 0) return "";
  const off_t start = end > static_cast<off_t>(sizeof buf) ? end - static_cast<off_t>(sizeof buf) : 0;
  const ssize_t n = ::pread(log_fd, buf, sizeof buf, start);
  if (n <= 0) return "";
  std::istringstream in(std::string(buf, static_cast<std::size_t>(n)));
  std::string line;
  while (std::getline(in, line)) {
    const std::size_t at = line.find("ERROR: ");
    if (at != std::string::npos) return line.substr(at + 7);
  }
  return "";
}

// Helper side: parse with octomap, check the tree (type, complete data, resolution, size), send
// back its resolution and its nodes (writeData, no header).
int load_child(int fd, LoadJob* job) {
  // octomap reports its reasons on stderr: capture them for the status.
  const int log_fd = ::memfd_create("octomap_log", MFD_CLOEXEC);
  if (log_fd >= 0) ::dup2(log_fd, STDERR_FILENO);
  std::string error;
  std::unique_ptr<octomap::OcTree> tree;
  if (job->blob != nullptr) {
    // As octomap_msgs::msgToMap reads octomap_server's message: no file header.
    std::istringstream in(job->blob->data);
    tree = std::make_unique<octomap::OcTree>(job->blob->resolution);
    if (job->blob->binary) {
      tree->readBinaryData(in);
      if (in.fail()) error = "the binary node data ends early (truncated or not an OcTree stream)";
    } else {
      tree->readData(in);
      if (in.fail()) error = "the full node data ends early (truncated or not an OcTree stream)";
    }
    if (error.empty() && in.peek() != std::char_traits<char>::eof()) {
      error = "bytes left after the tree's node data (not an OcTree stream of this resolution)";
    }
  } else if (job->ext == "bt") {
    std::ifstream in(job->path, std::ios::binary);
    tree = std::make_unique<octomap::OcTree>(0.1);
    if (!tree->readBinary(in)) {
      error = "octomap could not read it as a binary OcTree (.bt)";
    } else if (in.fail()) {
      error = "the node data ends early (truncated binary OcTree)";
    }
  } else {
    std::ifstream in(job->path, std::ios::binary);
    std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(in));
    if (!any) {
      error = "octomap could not read it as a full OcTree (.ot)";
    } else if (auto* t = dynamic_cast<octomap::OcTree*>(any.get())) {
      any.release();
      tree.reset(t);
      if (in.fail()) error = "the node data ends early (truncated OcTree)";
    } else {
      error = "holds a '" + any->getTreeType() + "', not an OcTree";
    }
  }
  std::ostringstream check;
  if (error.empty()) {
    const double res = tree->getResolution();
    if (!std::isfinite(res) || res < kMinResolution || res > kMaxResolution) {
      check << "resolution " << res << " m outside [" << kMinResolution << ", " << kMaxResolution << "] m";
    } else {
      double voxels = 0.0;
      for (auto it = tree->begin_leafs(), end = tree->end_leafs(); it != end && voxels <= kMaxFinestVoxels; ++it) {
        if (tree->isNodeOccupied(*it)) voxels += std::pow(std::max(1.0, std::round(it.getSize() / res)), 3);
      }
      if (voxels > kMaxFinestVoxels) {
        check << "occupied leaves expand to more than " << kMaxFinestVoxels << " finest voxels at resolution " << res
              << " m (huge pruned leaves)";
      }
    }
    error = check.str();
  }
  if (!error.empty()) {
    const std::string reason = octomap_error_line(log_fd);
    if (!reason.empty()) error += " (octomap: " + reason + ")";
  }
  std::ostringstream out;
  if (error.empty()) {
    const double res = tree->getResolution();
    out.write(reinterpret_cast<const char*>(&res), sizeof res);
    if (!tree->writeData(out)) error = "octomap could not serialise the tree";
  }
  const std::string payload = error.empty() ? out.str() : error;
  const std::uint64_t header[2] = {error.empty() ? 1u : 0u, payload.size()};
  if (!detail::write_exact(fd, header, sizeof header)) return 3;
  if (!detail::write_exact(fd, payload.data(), payload.size())) return 3;
  return 0;
}

// Reads at most `limit` bytes of `fd` to its end; false when there are more.
bool read_bounded(int fd, std::size_t limit, std::string* out) {
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return false;
    if (n == 0) return true;
    if (out->size() + static_cast<std::size_t>(n) > limit) return false;
    out->append(buf, static_cast<std::size_t>(n));
  }
}

// The helper's arguments of a blob: binary flag and resolution, exactly (17 digits).
std::vector<std::string> blob_arguments(const OctomapBlob& blob) {
  std::ostringstream res;
  res.precision(17);
  res << blob.resolution;
  return {blob.binary ? "1" : "0", res.str()};
}

Status load_parent(int fd, void* ctx) {
  auto* job = static_cast<LoadJob*>(ctx);
  std::uint64_t header[2] = {0, 0};
  const Status truncated(StatusCode::kInternal, job->path + ": the OctoMap reader ended without a complete result");
  if (!detail::read_exact(fd, header, sizeof header)) return truncated;
  if (header[1] > 4 * kMaxMapBytes) return truncated;
  std::string payload(header[1], '\0');
  if (!detail::read_exact(fd, &payload[0], payload.size())) return truncated;
  if (header[0] != 1) return Status(StatusCode::kInvalidInput, job->path + ": " + payload);
  if (payload.size() < sizeof(double)) return truncated;
  job->bytes = std::move(payload);
  return Status();
}

// Occupancy of the finest cell `key`: 1 occupied, 0 known free, -1 unknown.
int cell_state(const octomap::OcTree& tree, const octomap::OcTreeKey& key) {
  const octomap::OcTreeNode* node = tree.search(key);  // a pruned leaf answers for its children
  if (!node) return -1;
  return tree.isNodeOccupied(node) ? 1 : 0;
}

}  // namespace

namespace detail {
int octomap_parser_child(const std::string& mode, const std::vector<std::string>& arguments, int input_fd,
                         int out_fd) {
  if (arguments.size() != 2) return 2;
  LoadJob job;
  OctomapBlob blob;
  if (mode == "octomap-file") {
    job.ext = arguments[0];
    job.path = arguments[1];
  } else {
    blob.binary = arguments[0] == "1";
    char* end = nullptr;
    blob.resolution = std::strtod(arguments[1].c_str(), &end);
    if (end == arguments[1].c_str() || *end != '\0') return 2;
    if (!read_bounded(input_fd, kMaxOctomapBlobBytes, &blob.data)) return 2;
    job.blob = &blob;
  }
  return load_child(out_fd, &job);
}
}  // namespace detail

OccupancyMap::OccupancyMap() : impl_(std::make_unique<Impl>()) {}
OccupancyMap::~OccupancyMap() = default;
OccupancyMap::OccupancyMap(OccupancyMap&&) noexcept = default;
OccupancyMap& OccupancyMap::operator=(OccupancyMap&&) noexcept = default;

Status OccupancyMap::load(const std::string& path, OccupancyMap* out) {
  if (out == nullptr) return Status(StatusCode::kInvalidInput, path + ": no output map given");
  try {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
      return Status(StatusCode::kIoError, path + ": no such file: " + std::strerror(errno));
    }
    if (S_ISDIR(st.st_mode)) return Status(StatusCode::kInvalidInput, path + ": is a directory, not an OctoMap");
    if (!S_ISREG(st.st_mode)) return Status(StatusCode::kInvalidInput, path + ": is not a regular file");
    if (st.st_size == 0) return Status(StatusCode::kInvalidInput, path + ": empty file (0 bytes)");
    if (static_cast<std::size_t>(st.st_size) > kMaxMapBytes) {
      return Status(StatusCode::kInvalidInput, path + ": file larger than the 512 MiB limit");
    }
    const std::string ext = extension(path);
    if (ext != "bt" && ext != "ot") {
      return Status(StatusCode::kInvalidInput, path + ": unknown OctoMap extension '" + ext + "' (expected .bt or .ot)");
    }
    {
      std::ifstream in(path, std::ios::binary);
      if (!in) return Status(StatusCode::kIoError, path + ": cannot open for reading");
      std::string first;
      std::getline(in, first);
      if (first.rfind("# Octomap OcTree", 0) != 0) {
        return Status(StatusCode::kInvalidInput, path + ": not an OctoMap file (no '# Octomap OcTree' header)");
      }
    }
    LoadJob job;
    job.path = path;
    job.ext = ext;
    // Limits grow with the file, as for meshes: a small hostile file fails within a second.
    const std::size_t size = static_cast<std::size_t>(st.st_size);
    const std::size_t memory = std::min(std::size_t{2} << 30, (std::size_t{64} << 20) + 16 * size);
    const unsigned slow = detail::address_space_limit_enforced() ? 1 : 5;  // sanitizers run slower
    const unsigned cpu = std::min(60u, slow * (1 + static_cast<unsigned>(size >> 22)));
    const detail::ParserRequest request{"octomap-file", {ext, path}, nullptr};
    const Status s = detail::run_isolated(path, memory, cpu, request, &load_parent, &job);
    if (!s.ok()) return s;
    // The child checked the tree; read its nodes back without octomap's chatty file header.
    double res = 0.0;
    std::memcpy(&res, job.bytes.data(), sizeof res);
    auto tree = std::make_unique<octomap::OcTree>(res);
    std::istringstream in(job.bytes.substr(sizeof res));
    tree->readData(in);
    if (in.fail()) return Status(StatusCode::kInternal, path + ": the tree sent back by the reader is incomplete");
    out->impl_->tree = std::move(tree);
    return Status();
  } catch (const std::exception& e) {
    return Status(StatusCode::kInternal, path + ": " + e.what());
  }
}

Status OccupancyMap::from_blob(const OctomapBlob& blob, const std::string& name, OccupancyMap* out) {
  const std::string what = "OctoMap message '" + name + "'";
  auto bad = [&](const std::string& m) { return Status(StatusCode::kInvalidInput, what + ": " + m); };
  if (out == nullptr) return bad("no output map given");
  if (blob.data.empty()) return bad("no node data (0 bytes)");
  if (blob.data.size() > kMaxOctomapBlobBytes) {
    return bad(std::to_string(blob.data.size()) + " bytes of node data exceed the 64 MiB limit");
  }
  if (!std::isfinite(blob.resolution) || blob.resolution < kMinResolution || blob.resolution > kMaxResolution) {
    std::ostringstream m;
    m << "resolution " << blob.resolution << " m outside [" << kMinResolution << ", " << kMaxResolution << "] m";
    return bad(m.str());
  }
  const bool same_bits = blob.id == "ColorOcTree" || blob.id == "OcTreeStamped";
  if (blob.id != "OcTree" && !(blob.binary && same_bits)) {
    return bad("tree class '" + blob.id.substr(0, 64) + "' is not supported (" +
               (blob.binary ? "OcTree, ColorOcTree or OcTreeStamped" : "full data: OcTree only") + ")");
  }
  try {
    LoadJob job;
    job.path = what;
    job.blob = &blob;
    const std::size_t size = blob.data.size();
    const std::size_t memory = std::min(std::size_t{2} << 30, (std::size_t{64} << 20) + 32 * size);
    const unsigned slow = detail::address_space_limit_enforced() ? 1 : 5;
    const unsigned cpu = std::min(60u, slow * (1 + static_cast<unsigned>(size >> 22)));
    const detail::ParserRequest request{"octomap-blob", blob_arguments(blob), &blob.data};
    Status s = detail::run_isolated(what, memory, cpu, request, &load_parent, &job);
    if (!s.ok()) return s;
    double res = 0.0;
    std::memcpy(&res, job.bytes.data(), sizeof res);
    auto tree = std::make_unique<octomap::OcTree>(res);
    std::istringstream in(job.bytes.substr(sizeof res));
    tree->readData(in);
    if (in.fail()) return Status(StatusCode::kInternal, what + ": the tree sent back by the reader is incomplete");
    out->impl_->tree = std::move(tree);
    return Status();
  } catch (const std::exception& e) {
    return Status(StatusCode::kInternal, what + ": " + e.what());
  }
}

Status OccupancyMap::to_blob(bool binary, OctomapBlob* out) const {
  if (out == nullptr) return Status(StatusCode::kInvalidInput, "OccupancyMap::to_blob: no output given");
  if (!valid()) return Status(StatusCode::kInvalidInput, "OccupancyMap::to_blob: no tree");
  std::ostringstream data;
  if (binary) {
    impl_->tree->writeBinaryData(data);
  } else {
    impl_->tree->writeData(data);
  }
  if (!data) return Status(StatusCode::kInternal, "OccupancyMap::to_blob: octomap could not serialise the tree");
  OctomapBlob blob;
  blob.binary = binary;
  blob.id = impl_->tree->getTreeType();
  blob.resolution = impl_->tree->getResolution();
  blob.data = data.str();
  if (blob.data.size() > kMaxOctomapBlobBytes) {
    return Status(StatusCode::kInvalidInput, "OccupancyMap::to_blob: " + std::to_string(blob.data.size()) +
                                                 " bytes exceed the 64 MiB limit of an OctoMap message");
  }
  *out = std::move(blob);
  return Status();
}

Status OccupancyMap::save(const std::string& path) const {
  if (!valid()) return Status(StatusCode::kInvalidInput, path + ": no tree to save");
  const std::string ext = extension(path);
  bool ok = false;
  if (ext == "bt") {
    ok = impl_->tree->writeBinaryConst(path);
  } else if (ext == "ot") {
    ok = impl_->tree->write(path);
  } else {
    return Status(StatusCode::kInvalidInput, path + ": unknown OctoMap extension '" + ext + "' (expected .bt or .ot)");
  }
  if (!ok) return Status(StatusCode::kIoError, path + ": octomap could not write the file");
  return Status();
}

bool OccupancyMap::valid() const { return impl_ && impl_->tree; }

double OccupancyMap::resolution() const { return valid() ? impl_->tree->getResolution() : 0.0; }

std::size_t OccupancyMap::occupied_leaf_count() const {
  if (!valid()) return 0;
  std::size_t n = 0;
  for (auto it = impl_->tree->begin_leafs(), end = impl_->tree->end_leafs(); it != end; ++it) {
    if (impl_->tree->isNodeOccupied(*it)) ++n;
  }
  return n;
}

bool OccupancyMap::occupied_bbox(Eigen::Vector3d* min, Eigen::Vector3d* max) const {
  if (!valid()) return false;
  bool any = false;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (auto it = impl_->tree->begin_leafs(), end = impl_->tree->end_leafs(); it != end; ++it) {
    if (!impl_->tree->isNodeOccupied(*it)) continue;
    const Eigen::Vector3d c = to_eigen(it.getCoordinate());
    const double h = it.getSize() / 2;  // pruned leaves are larger than the resolution
    lo = lo.cwiseMin(c - Eigen::Vector3d::Constant(h));
    hi = hi.cwiseMax(c + Eigen::Vector3d::Constant(h));
    any = true;
  }
  if (any) {
    *min = lo;
    *max = hi;
  }
  return any;
}

bool OccupancyMap::is_occupied(const Eigen::Vector3d& p) const {
  if (!valid()) return false;
  octomap::OcTreeKey key;
  if (!p.allFinite() || !impl_->tree->coordToKeyChecked(to_octo(p), key)) return false;  // outside the tree
  const octomap::OcTreeNode* node = impl_->tree->search(key);
  return node && impl_->tree->isNodeOccupied(node);
}

std::vector<Eigen::Vector3d> OccupancyMap::occupied_voxel_centers() const {
  std::vector<Eigen::Vector3d> out;
  if (!valid()) return out;
  const double res = impl_->tree->getResolution();
  for (auto it = impl_->tree->begin_leafs(), end = impl_->tree->end_leafs(); it != end; ++it) {
    if (!impl_->tree->isNodeOccupied(*it)) continue;
    const Eigen::Vector3d c = to_eigen(it.getCoordinate());
    const int n = std::max(1, static_cast<int>(std::lround(it.getSize() / res)));
    const double start = -it.getSize() / 2 + res / 2;
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        for (int k = 0; k < n; ++k) out.push_back(c + Eigen::Vector3d(start + i * res, start + j * res, start + k * res));
      }
    }
  }
  return out;
}

SurfaceSamples sample_occupancy(const OccupancyMap& map, const SamplingOptions& options) {
  if (!map.valid()) throw std::invalid_argument("sample_occupancy: the map holds no tree");
  if (!(options.resolution > 0.0) || !std::isfinite(options.resolution)) {
    std::ostringstream msg;
    msg << "sample_occupancy: resolution must be positive and finite, got " << options.resolution;
    throw std::invalid_argument(msg.str());
  }
  if (!(options.merge_fraction >= 0.0 && options.merge_fraction <= 1.0) ||
      !(options.jitter_fraction >= 0.0 && options.jitter_fraction <= 0.5)) {
    throw std::invalid_argument("sample_occupancy: merge_fraction must be in [0, 1], jitter_fraction in [0, 0.5]");
  }
  const octomap::OcTree& tree = *map.impl()->tree;
  const double res = tree.getResolution();
  const double rho = options.resolution;
  SurfaceSamples out;
  out.resolution = rho;
  Eigen::Vector3d lo, hi;
  if (!map.occupied_bbox(&lo, &hi)) throw std::invalid_argument("sample_occupancy: the map has no occupied voxel");
  out.bbox_min = lo;
  out.bbox_max = hi;
  const Eigen::Vector3d ext = hi - lo;
  for (int a = 0; a < 3; ++a) {
    if (ext[a] / rho > 1e5) throw std::invalid_argument("sample_occupancy: more than 1e5 rays per side");
  }
  // Centre of mass: volume-weighted centroid of the occupied leaves.
  double volume = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const double v = std::pow(it.getSize(), 3);
    volume += v;
    moment += v * to_eigen(it.getCoordinate());
  }
  out.center_of_mass = moment / volume;
  out.center_of_mass_kind = volume >= 0.01 * ext.prod() ? CenterOfMassKind::kSolid : CenterOfMassKind::kSurface;
  for (const auto& c : map.occupied_voxel_centers()) {
    out.max_radius = std::max(out.max_radius, (c - out.center_of_mass).norm());
  }

  std::mt19937_64 rng(options.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double jitter = options.jitter ? options.jitter_fraction * rho : 0.0;
  SampleMerger merger(options.merge_fraction * rho);
  const double margin = res;  // rays start one voxel outside the occupied box
  octomap::KeyRay keys;
  for (int a = 0; a < 3; ++a) {
    const int u = (a + 1) % 3, v = (a + 2) % 3;
    const long nu = static_cast<long>(ext[u] / rho) + 1;
    const long nv = static_cast<long>(ext[v] / rho) + 1;
    for (long i = 0; i < nu; ++i) {
      for (long j = 0; j < nv; ++j) {
        Eigen::Vector3d origin;
        origin[u] = lo[u] + (ext[u] - (nu - 1) * rho) / 2 + i * rho + jitter * unit(rng);
        origin[v] = lo[v] + (ext[v] - (nv - 1) * rho) / 2 + j * rho + jitter * unit(rng);
        for (int side = 0; side < 2; ++side) {
          const double s = side == 0 ? 1.0 : -1.0;
          Eigen::Vector3d dir = Eigen::Vector3d::Zero();
          dir[a] = s;
          origin[a] = side == 0 ? lo[a] - margin : hi[a] + margin;
          if (!options.all_crossings) {
            octomap::point3d end;
            if (tree.castRay(to_octo(origin), to_octo(dir), end, true, ext[a] + 2 * margin)) {
              Eigen::Vector3d p = origin;
              p[a] = end(static_cast<unsigned>(a)) - s * res / 2;  // entry face of the first occupied cell
              merger.add(p, -dir);
            }
            continue;
          }
          // Every crossing: walk the cells; a run starts at an occupied cell and ends at the next
          // known-free cell (unknown cells inside a scanned object continue the run).
          const Eigen::Vector3d target = origin + (ext[a] + 2 * margin) * dir;
          if (!tree.computeRayKeys(to_octo(origin), to_octo(target), keys)) continue;
          bool inside = false;
          double last_occupied = 0.0;
          for (const octomap::OcTreeKey& key : keys) {
            const int state = cell_state(tree, key);
            const double c = tree.keyToCoord(key)(static_cast<unsigned>(a));
            if (!inside && state == 1) {
              Eigen::Vector3d p = origin;
              p[a] = c - s * res / 2;
              merger.add(p, -dir);
              inside = true;
            } else if (inside && state == 0) {
              Eigen::Vector3d p = origin;
              p[a] = last_occupied + s * res / 2;
              merger.add(p, dir);
              inside = false;
            }
            if (state == 1) last_occupied = c;
          }
          if (inside) {
            Eigen::Vector3d p = origin;
            p[a] = last_occupied + s * res / 2;
            merger.add(p, dir);
          }
        }
      }
    }
  }
  merger.take(&out.points, &out.normals);
  return out;
}

std::size_t mark_unseen_occupied(OccupancyMap* map) {
  if (map == nullptr || !map->valid()) throw std::invalid_argument("mark_unseen_occupied: no map");
  Eigen::Vector3d lo, hi;
  if (!map->occupied_bbox(&lo, &hi)) throw std::invalid_argument("mark_unseen_occupied: the map has no occupied voxel");
  octomap::OcTree& tree = *map->impl()->tree;
  const double res = tree.getResolution();
  Eigen::Array3i n;
  for (int a = 0; a < 3; ++a) n[a] = std::max(1, static_cast<int>(std::lround((hi[a] - lo[a]) / res)));
  const double cells = static_cast<double>(n[0]) * n[1] * n[2];
  if (cells > static_cast<double>(kMaxUnseenCells)) {
    std::ostringstream bad;
    bad << "mark_unseen_occupied: the occupied box holds " << cells << " cells of " << res << " m, more than "
        << kMaxUnseenCells;
    throw std::invalid_argument(bad.str());
  }
  std::size_t marked = 0;
  for (int i = 0; i < n[0]; ++i) {
    for (int j = 0; j < n[1]; ++j) {
      for (int k = 0; k < n[2]; ++k) {
        const Eigen::Vector3d p = lo + res * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
        if (tree.search(to_octo(p)) != nullptr) continue;
        tree.updateNode(to_octo(p), true, true);
        ++marked;
      }
    }
  }
  tree.updateInnerOccupancy();
  tree.prune();
  return marked;
}

OccupancyMap simulate_depth_scan(const TriangleMesh& mesh, const DepthScanOptions& options,
                                 std::size_t* points_inserted) {
  const DepthCameraOptions& cam = options.camera;
  std::ostringstream bad;
  if (mesh.empty()) {
    bad << "simulate_depth_scan: empty mesh";
  } else if (cam.width < 1 || cam.height < 1 || cam.width > 10000 || cam.height > 10000) {
    bad << "simulate_depth_scan: image size " << cam.width << " x " << cam.height << " outside 1..10000";
  } else if (!(cam.fov_y > 0.0 && cam.fov_y < kPi)) {
    bad << "simulate_depth_scan: fov_y " << cam.fov_y << " rad outside (0, pi)";
  } else if (!(cam.min_range >= 0.0 && cam.max_range > cam.min_range) || !std::isfinite(cam.max_range)) {
    bad << "simulate_depth_scan: range limits [" << cam.min_range << ", " << cam.max_range << "] invalid";
  } else if (!(cam.range_noise_stddev >= 0.0) || !std::isfinite(cam.range_noise_stddev)) {
    bad << "simulate_depth_scan: range noise " << cam.range_noise_stddev << " invalid";
  } else if (options.num_views < 1 || options.num_views > 10000) {
    bad << "simulate_depth_scan: num_views " << options.num_views << " outside 1..10000";
  } else if (!(options.octree_resolution > 0.0) || !std::isfinite(options.octree_resolution)) {
    bad << "simulate_depth_scan: octree_resolution " << options.octree_resolution << " invalid";
  }
  if (!bad.str().empty()) throw std::invalid_argument(bad.str());

  const MeshQuery query(mesh);
  Eigen::Vector3d lo = mesh.vertices[mesh.faces[0][0]], hi = lo;
  for (const auto& f : mesh.faces) {
    for (int k = 0; k < 3; ++k) {
      lo = lo.cwiseMin(mesh.vertices[f[k]]);
      hi = hi.cwiseMax(mesh.vertices[f[k]]);
    }
  }
  const Eigen::Vector3d centre = (lo + hi) / 2;
  const double distance = options.distance > 0.0 ? options.distance : 2.5 * (hi - lo).norm() / 2;
  auto tree = std::make_unique<octomap::OcTree>(options.octree_resolution);
  std::mt19937_64 rng(cam.seed);
  std::normal_distribution<double> noise(0.0, cam.range_noise_stddev > 0.0 ? cam.range_noise_stddev : 1.0);
  const double f_px = (cam.height / 2.0) / std::tan(cam.fov_y / 2.0);
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  std::size_t inserted = 0;
  for (int view = 0; view < options.num_views; ++view) {
    // Fibonacci spiral: evenly spread viewing directions (view 0 of 1 looks from +x).
    const double z = 1.0 - 2.0 * (view + 0.5) / options.num_views;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden * view;
    const Eigen::Vector3d dir(r * std::cos(phi), r * std::sin(phi), z);
    const Eigen::Vector3d eye = centre + distance * dir;
    const Eigen::Vector3d forward = -dir;
    const Eigen::Vector3d hint = std::abs(forward.z()) > 0.99 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d right = forward.cross(hint).normalized();
    const Eigen::Vector3d up = right.cross(forward);
    octomap::Pointcloud cloud;
    for (int v = 0; v < cam.height; ++v) {
      for (int u = 0; u < cam.width; ++u) {
        const Eigen::Vector3d ray =
            (forward + (u + 0.5 - cam.width / 2.0) / f_px * right - (v + 0.5 - cam.height / 2.0) / f_px * up)
                .normalized();
        RayHit hit;
        if (!query.first_hit(eye, ray, &hit, cam.max_range)) continue;
        double range = hit.distance;
        if (cam.range_noise_stddev > 0.0) range += noise(rng);
        if (range < cam.min_range || range > cam.max_range) continue;
        const Eigen::Vector3d p = eye + range * ray;
        cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()));
      }
    }
    inserted += cloud.size();
    tree->insertPointCloud(cloud, to_octo(eye), cam.max_range);
  }
  if (options.fill_interior) {
    const double res = options.octree_resolution;
    for (double x = lo.x() + res / 2; x < hi.x(); x += res) {
      for (double y = lo.y() + res / 2; y < hi.y(); y += res) {
        for (double zz = lo.z() + res / 2; zz < hi.z(); zz += res) {
          const Eigen::Vector3d p(x, y, zz);
          if (query.is_inside(p)) tree->updateNode(to_octo(p), true, true);
        }
      }
    }
    tree->updateInnerOccupancy();
  }
  tree->prune();
  if (points_inserted) *points_inserted = inserted;
  OccupancyMap map;
  map.impl()->tree = std::move(tree);
  return map;
}

}  // namespace medial_grasp
