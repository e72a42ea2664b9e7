#include "mesh/MeshIO.h"

#include <OpenMesh/Core/IO/IOManager.hh>
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/IO/importer/ImporterT.hh>
#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/AtomicFile.h"
#include "mesh/MeshError.h"
#include "mesh/ObjCensus.h"
#include "mesh/PlainObjReader.h"
#include "mesh/SoupAnalysis.h"

namespace quadcage {

namespace {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext;
}

// Records the file's vertices and faces exactly as the reader reports them. Vertices
// also go to the scratch mesh (readers use its vertex count); faces do not, so
// OpenMesh never gets the chance to drop a "complex edge" face.
class SoupImporter : public OpenMesh::IO::ImporterT<PolyMesh> {
 public:
  SoupImporter(PolyMesh& scratch, PolygonSoup& soup) : ImporterT<PolyMesh>(scratch), scratch_(scratch), soup_(soup) {}

  OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3f& p) override {
    soup_.positions.push_back({p[0], p[1], p[2]});
    return ImporterT<PolyMesh>::add_vertex(p);
  }
  OpenMesh::VertexHandle add_vertex(const OpenMesh::Vec3d& p) override {
    soup_.positions.push_back({p[0], p[1], p[2]});
    return ImporterT<PolyMesh>::add_vertex(p);
  }
  OpenMesh::VertexHandle add_vertex() override {  // PLY: position follows via set_point
    soup_.positions.push_back({0.0, 0.0, 0.0});
    return ImporterT<PolyMesh>::add_vertex();
  }
  void set_point(OpenMesh::VertexHandle vh, const OpenMesh::Vec3f& p) override {
    if (vh.is_valid() && static_cast<size_t>(vh.idx()) < soup_.positions.size())
      soup_.positions[vh.idx()] = {p[0], p[1], p[2]};
    ImporterT<PolyMesh>::set_point(vh, p);
  }
  OpenMesh::FaceHandle add_face(const OpenMesh::IO::BaseImporter::VHandles& indices) override {
    std::vector<int64_t> face;
    face.reserve(indices.size());
    for (const auto& vh : indices) face.push_back(vh.idx());
    soup_.faces.push_back(std::move(face));
    // A face element without topology: readers may attach colours or normals to it.
    return scratch_.new_face();
  }
  void add_face_texcoords(OpenMesh::FaceHandle, OpenMesh::VertexHandle, const std::vector<OpenMesh::Vec2f>&) override {}
  void add_face_texcoords(OpenMesh::FaceHandle, OpenMesh::VertexHandle, const std::vector<OpenMesh::Vec3f>&) override {}

 private:
  PolyMesh& scratch_;
  PolygonSoup& soup_;
};

// OpenMesh's OFF reader does not notice an ASCII file that ends before the vertex and
// face counts of its header and hands back uninitialised face indices. Counts the
// data lines (one per vertex, one per face) and refuses a file with fewer. Binary and
// n-dimensional (nOFF) files are left to the reader; counts on the keyword line, which
// the reader does not understand either, are refused.
void checkAsciiOffComplete(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MeshError(MeshErrorKind::Unreadable, path, "cannot open file");
  std::string line;
  auto nextDataLine = [&](std::string& out) {
    while (std::getline(in, line)) {
      const size_t hash = line.find('#');
      if (hash != std::string::npos) line.resize(hash);
      if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
      out = line;
      return true;
    }
    return false;
  };
  std::string header;
  if (!nextDataLine(header)) return;
  std::istringstream headerTokens(header);
  std::string keyword;
  headerTokens >> keyword;
  if (keyword.size() < 3 || keyword.compare(keyword.size() - 3, 3, "OFF") != 0) return;
  if (keyword.find('n') != std::string::npos || header.find("BINARY") != std::string::npos) return;
  std::string extra;
  if (headerTokens >> extra)  // the reader would take the next line for the counts
    throw MeshError(MeshErrorKind::Unreadable, path,
                    "OFF header with the counts on the keyword line (put them on the next line)");
  long long vertices = -1, faces = -1;
  std::string counts;
  std::istringstream countTokens(nextDataLine(counts) ? counts : std::string());
  if (!(countTokens >> vertices >> faces))
    throw MeshError(MeshErrorKind::Unreadable, path, "OFF file without vertex and face counts");
  if (vertices < 0 || faces < 0) throw MeshError(MeshErrorKind::Unreadable, path, "negative counts in OFF header");
  long long lines = 0;
  std::string data;
  while (lines < vertices + faces && nextDataLine(data)) ++lines;
  if (lines < vertices + faces)
    throw MeshError(MeshErrorKind::Unreadable, path,
                    "truncated OFF file: the header announces " + std::to_string(vertices) + " vertices and " +
                        std::to_string(faces) + " faces, the file has " + std::to_string(lines) + " data lines");
}

void silenceOpenMesh() {
  static bool done = false;
  if (done) return;
  omlog().disable();
  omout().disable();
  omerr().disable();
  done = true;
}

template <class Mesh>
void addVertices(Mesh& mesh, const PolygonSoup& soup, const SoupAnalysis& analysis) {
  mesh.reserve(static_cast<size_t>(analysis.usedVertices), analysis.report.edges, analysis.report.faces);
  for (size_t v = 0; v < soup.positions.size(); ++v) {
    if (analysis.vertexRemap[v] < 0) continue;
    const auto& p = soup.positions[v];
    mesh.add_vertex(Vec3(p[0], p[1], p[2]));
  }
}

std::vector<std::string> describeRepairs(const ValidationReport& report) {
  std::vector<std::string> repairs;
  for (const auto& p : report.problems) {
    if (p.severity != Severity::Repaired) continue;
    switch (p.kind) {
      case ProblemKind::Polygon:
        repairs.push_back("triangulated " + std::to_string(p.count) + " polygon(s)");
        break;
      case ProblemKind::UnreferencedVertex:
        repairs.push_back("dropped " + std::to_string(p.count) + " unreferenced vertex(es)");
        break;
      case ProblemKind::InconsistentOrientation:
        repairs.push_back("reversed " + std::to_string(p.count) + " face(s) for a consistent orientation");
        break;
      default:
        repairs.push_back(describeProblem(p));
    }
  }
  return repairs;
}

void throwIfErrors(const ValidationReport& report) {
  for (const auto& p : report.problems) {
    if (p.severity != Severity::Error) continue;
    MeshErrorKind kind = MeshErrorKind::Unreadable;
    switch (p.kind) {
      case ProblemKind::NonFiniteCoordinate: kind = MeshErrorKind::NonFiniteCoordinate; break;
      case ProblemKind::IndexOutOfRange: kind = MeshErrorKind::IndexOutOfRange; break;
      case ProblemKind::DegenerateFace: kind = MeshErrorKind::DegenerateFace; break;
      case ProblemKind::DuplicateFace: kind = MeshErrorKind::DuplicateFace; break;
      case ProblemKind::NonManifoldEdge: kind = MeshErrorKind::NonManifoldEdge; break;
      case ProblemKind::NonManifoldVertex: kind = MeshErrorKind::NonManifoldVertex; break;
      case ProblemKind::NonOrientable: kind = MeshErrorKind::NonOrientable; break;
      default: break;
    }
    std::string message = report.firstErrorMessage();
    // firstErrorMessage already starts with the file; MeshError adds it again otherwise.
    std::string prefix = report.file + ": ";
    if (message.rfind(prefix, 0) == 0) message = message.substr(prefix.size());
    throw MeshError(kind, report.file, message);
  }
  if (report.faces == 0) throw MeshError(MeshErrorKind::Empty, report.file, "no faces");
}

template <class Mesh>
void writeMeshImpl(const Mesh& mesh, const std::string& path) {
  silenceOpenMesh();
  if (!isSupportedMeshExtension(path))
    throw MeshError(MeshErrorKind::UnknownFormat, path, "unknown output format (use .obj, .off, .ply or .stl)");
  try {
    writeFileAtomically(path, [&](const std::string& tmp) {
      OpenMesh::IO::Options options;
      if (!OpenMesh::IO::write_mesh(mesh, tmp, options, 17))
        throw MeshError(MeshErrorKind::WriteFailed, path, "cannot write mesh");
    });
  } catch (const MeshError&) {
    throw;
  } catch (const std::exception& e) {
    throw MeshError(MeshErrorKind::WriteFailed, path, e.what());
  }
}

}  // namespace

bool isSupportedMeshExtension(const std::string& path) {
  const std::string ext = lowerExtension(path);
  return ext == ".obj" || ext == ".off" || ext == ".ply" || ext == ".stl";
}

PolygonSoup readPolygonSoup(const std::string& path, const ReadOptions& readOptions) {
  silenceOpenMesh();
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(path, ec)) throw MeshError(MeshErrorKind::FileNotFound, path, "file not found");
  if (fs::is_directory(path, ec)) throw MeshError(MeshErrorKind::Unreadable, path, "is a folder, not a mesh file");
  if (!isSupportedMeshExtension(path))
    throw MeshError(MeshErrorKind::UnknownFormat, path,
                    "unknown mesh format '" + fs::path(path).extension().string() + "' (use .obj, .off, .ply or .stl)");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw MeshError(MeshErrorKind::Unreadable, path, "cannot open file");
    if (probe.peek() == std::ifstream::traits_type::eof()) throw MeshError(MeshErrorKind::Empty, path, "file is empty");
  }
  if (lowerExtension(path) == ".off") checkAsciiOffComplete(path);
  PolygonSoup soup;
  // Only the spelling OpenMesh's reader is known to take the same way.
  if (readOptions.plainObjFastPath && fs::path(path).extension() == ".obj") {
    PolygonSoup plain;
    if (readPlainObj(path, plain)) return plain;
  }
  soup.sourcePath = path;
  PolyMesh scratch;
  SoupImporter importer(scratch, soup);
  OpenMesh::IO::Options options;
  bool ok = false;
  try {
    ok = OpenMesh::IO::IOManager().read(path, importer, options);
  } catch (const std::exception& e) {
    throw MeshError(MeshErrorKind::Unreadable, path, std::string("cannot parse: ") + e.what());
  }
  if (!ok) throw MeshError(MeshErrorKind::Unreadable, path, "cannot parse file (malformed or truncated)");
  if (lowerExtension(path) == ".obj") {
    // OpenMesh skips unparsable vertex lines and faces with repeated indices; the
    // census holds every v/f line, so validation sees (and names) what is wrong.
    PolygonSoup census = readObjCensus(path);
    if (census.positions.size() != soup.positions.size() || census.faces != soup.faces) soup = std::move(census);
  }
  if (soup.faces.empty()) throw MeshError(MeshErrorKind::Empty, path, "no faces in file");
  return soup;
}

TriMeshLoad buildTriMesh(const PolygonSoup& soup, const LoadOptions& options) {
  SoupAnalysis analysis = analyzeSoup(soup, options.validation);
  throwIfErrors(analysis.report);
  if (analysis.untriangulableFace >= 0)
    throw MeshError(MeshErrorKind::NotTriangulable, soup.sourcePath,
                    "polygon cannot be split into triangles without a duplicate triangle or non-manifold edge "
                    "(every diagonal is an edge of the mesh or needed by a neighbouring polygon)",
                    "face", analysis.untriangulableFace);
  TriMeshLoad load;
  addVertices(load.mesh, soup, analysis);
  for (const auto& t : analysis.triangles) {
    std::array<int64_t, 3> v = t.v;
    if (analysis.faceFlipped[t.sourceFace]) std::swap(v[1], v[2]);
    auto fh = load.mesh.add_face(OpenMesh::VertexHandle(static_cast<int>(analysis.vertexRemap[v[0]])),
                                 OpenMesh::VertexHandle(static_cast<int>(analysis.vertexRemap[v[1]])),
                                 OpenMesh::VertexHandle(static_cast<int>(analysis.vertexRemap[v[2]])));
    if (!fh.is_valid())
      throw MeshError(MeshErrorKind::NonManifoldEdge, soup.sourcePath, "face cannot be added to a manifold mesh",
                      "face", t.sourceFace);
  }
  load.report = analysis.report;
  load.repairs = describeRepairs(analysis.report);
  return load;
}

TriMeshLoad loadTriMesh(const std::string& path, const LoadOptions& options) {
  return buildTriMesh(readPolygonSoup(path), options);
}

PolyMeshLoad loadPolyMesh(const std::string& path, const LoadOptions& options) {
  PolygonSoup soup = readPolygonSoup(path);
  SoupAnalysis analysis = analyzeSoup(soup, options.validation);
  throwIfErrors(analysis.report);
  PolyMeshLoad load;
  addVertices(load.mesh, soup, analysis);
  std::vector<OpenMesh::VertexHandle> handles;
  for (size_t f = 0; f < soup.faces.size(); ++f) {
    const auto& face = soup.faces[f];
    handles.clear();
    for (int64_t v : face) handles.emplace_back(static_cast<int>(analysis.vertexRemap[v]));
    if (analysis.faceFlipped[f]) std::reverse(handles.begin(), handles.end());
    if (!load.mesh.add_face(handles).is_valid())
      throw MeshError(MeshErrorKind::NonManifoldEdge, path, "face cannot be added to a manifold mesh", "face",
                      static_cast<int64_t>(f));
  }
  load.report = analysis.report;
  // Polygons are kept here, so only the other repairs are real.
  load.report.problems.erase(std::remove_if(load.report.problems.begin(), load.report.problems.end(),
                                            [](const MeshProblem& p) { return p.kind == ProblemKind::Polygon; }),
                             load.report.problems.end());
  load.repairs = describeRepairs(load.report);
  return load;
}

void writeMesh(const TriMesh& mesh, const std::string& path) { writeMeshImpl(mesh, path); }
void writeMesh(const PolyMesh& mesh, const std::string& path) { writeMeshImpl(mesh, path); }

}  // namespace quadcage
