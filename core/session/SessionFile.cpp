#include "session/SessionFile.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "io/AtomicFile.h"
#include "io/InputFileError.h"

namespace quadcage {

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the session format is little endian");

namespace {
const char kMagic[8] = {'\x89', 'Q', 'C', 'S', 'E', 'S', 'S', '\n'};
constexpr size_t kHeaderSize = 8 + 4 + 8 + 8;

uint64_t fnv1a(const char* data, size_t n) {
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < n; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}

struct Writer {
  std::string out;
  template <class T>
  void put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out.append(b, sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    put<uint64_t>(v.size());
    for (const T& x : v) put(x);
  }
};

struct Reader {
  const std::string& in;
  size_t at;
  const std::string& name;
  [[noreturn]] void fail(const std::string& what) const { throw InputFileError(name, what); }
  template <class T>
  T get() {
    if (in.size() - at < sizeof(T)) fail("truncated session file (ends inside the data)");
    T v;
    std::memcpy(&v, in.data() + at, sizeof(T));
    at += sizeof(T);
    return v;
  }
  // A count of elements of `elementSize` bytes that must fit in what is left.
  size_t count(size_t elementSize, const char* what) {
    const uint64_t n = get<uint64_t>();
    if (elementSize > 0 && n > (in.size() - at) / elementSize)
      fail(std::string("damaged session file: ") + what + " count " + std::to_string(n) + " exceeds the file");
    return static_cast<size_t>(n);
  }
  template <class T>
  std::vector<T> vec(const char* what) {
    std::vector<T> v(count(sizeof(T), what));
    for (T& x : v) x = get<T>();
    return v;
  }
};

void putConstraints(Writer& w, const FieldConstraints& c) {
  w.put<uint64_t>(c.directions.size());
  for (const FaceDirection& d : c.directions) {
    w.put<int32_t>(d.face);
    w.put<double>(d.theta);
    w.put<uint8_t>(static_cast<uint8_t>(d.source));
  }
  w.vec(c.featureEdge);
  w.put<uint64_t>(c.indexTargets.size());
  for (const IndexTarget& t : c.indexTargets) w.put<int32_t>(t.vertex), w.put<int32_t>(t.index4);
  w.vec(c.lineEdge);
}
}  // namespace

std::string serializeSession(const Session& s) {
  Writer w;
  w.put<int32_t>(s.settings.targetFaces);
  w.put<double>(s.settings.edgeLength);
  w.put<uint8_t>(s.settings.features);
  w.put<uint8_t>(s.settings.boundaryIsoLines);
  w.put<uint64_t>(s.points.size());
  for (const Vec3& p : s.points) w.put(p[0]), w.put(p[1]), w.put(p[2]);
  w.put<uint64_t>(s.triangles.size());
  for (const auto& t : s.triangles) w.put<int32_t>(t[0]), w.put<int32_t>(t[1]), w.put<int32_t>(t[2]);
  const LocalState& st = s.state;
  putConstraints(w, st.constraints);
  w.vec(st.field.theta);
  w.vec(st.field.periodJump);
  w.vec(st.singularVertices);
  w.put<uint64_t>(st.cut.edgeKind.size());
  for (CutKind k : st.cut.edgeKind) w.put<uint8_t>(static_cast<uint8_t>(k));
  w.put<int32_t>(st.cut.diskCutEdges);
  w.put<int32_t>(st.cut.singularityCutEdges);
  w.vec(st.combed.theta);
  w.vec(st.combed.periodJump);
  w.put<uint64_t>(st.map.cornerUv.size());
  for (const Uv& uv : st.map.cornerUv) w.put(uv[0]), w.put(uv[1]);
  w.put<double>(st.map.scale);
  w.put<int32_t>(st.nonQuadFaces);
  w.put<uint8_t>(st.extractionClean);
  w.put<uint64_t>(s.quads.n_vertices());
  for (auto v : s.quads.vertices()) {
    const Vec3& p = s.quads.point(v);
    w.put(p[0]), w.put(p[1]), w.put(p[2]);
  }
  w.put<uint64_t>(s.quads.n_faces());
  for (auto f : s.quads.faces()) {
    w.put<uint32_t>(static_cast<uint32_t>(f.valence()));
    for (auto v : f.vertices()) w.put<int32_t>(v.idx());
  }
  w.put<double>(s.settings.cancelPairs);
  w.put<uint64_t>(s.cancellationTargets.size());
  for (const IndexTarget& t : s.cancellationTargets) w.put<int32_t>(t.vertex);
  std::string file(kMagic, 8);
  Writer h;
  h.put<uint32_t>(kSessionFormatVersion);
  h.put<uint64_t>(w.out.size());
  h.put<uint64_t>(fnv1a(w.out.data(), w.out.size()));
  return file + h.out + w.out;
}

Session deserializeSession(const std::string& bytes, const std::string& name) {
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kMagic, 8) != 0)
    throw InputFileError(name, "not a quadcage session file (no session header)");
  if (bytes.size() < kHeaderSize) throw InputFileError(name, "truncated session file (ends inside the header)");
  Reader header{bytes, 8, name};
  const uint32_t version = header.get<uint32_t>();
  if (version < kOldestSessionFormatVersion || version > kSessionFormatVersion)
    throw InputFileError(name, "session format version " + std::to_string(version) + ", this build reads versions " +
                                   std::to_string(kOldestSessionFormatVersion) + " to " +
                                   std::to_string(kSessionFormatVersion) +
                                   " (re-create it with quadcage remesh --save-session)");
  const uint64_t size = header.get<uint64_t>();
  const uint64_t hash = header.get<uint64_t>();
  if (bytes.size() - kHeaderSize < size)
    throw InputFileError(name, "truncated session file (" + std::to_string(bytes.size() - kHeaderSize) + " of " +
                                   std::to_string(size) + " payload bytes)");
  if (bytes.size() - kHeaderSize > size) throw InputFileError(name, "damaged session file (bytes after the payload)");
  if (fnv1a(bytes.data() + kHeaderSize, size) != hash) throw InputFileError(name, "damaged session file (checksum mismatch)");

  Reader r{bytes, kHeaderSize, name};
  Session s;
  s.settings.targetFaces = r.get<int32_t>();
  s.settings.edgeLength = r.get<double>();
  s.settings.features = r.get<uint8_t>() != 0;
  s.settings.boundaryIsoLines = r.get<uint8_t>() != 0;
  s.points.resize(r.count(24, "vertex"));
  for (Vec3& p : s.points) p[0] = r.get<double>(), p[1] = r.get<double>(), p[2] = r.get<double>();
  s.triangles.resize(r.count(12, "triangle"));
  for (auto& t : s.triangles) t[0] = r.get<int32_t>(), t[1] = r.get<int32_t>(), t[2] = r.get<int32_t>();
  try {
    s.mesh = buildSessionMesh(s.points, s.triangles);
  } catch (const std::invalid_argument& e) {
    r.fail(std::string("damaged session file: ") + e.what());
  }
  const size_t nf = s.mesh.n_faces(), ne = s.mesh.n_edges(), nh = s.mesh.n_halfedges(), nv = s.mesh.n_vertices();
  LocalState& st = s.state;
  auto expect = [&](size_t got, size_t want, const char* what) {
    if (got != want)
      r.fail(std::string("damaged session file: ") + std::to_string(got) + " " + what + " for " + std::to_string(want));
  };
  const size_t nc = r.count(13, "constraint");
  for (size_t i = 0; i < nc; ++i) {
    FaceDirection d;
    d.face = r.get<int32_t>();
    d.theta = r.get<double>();
    const uint8_t source = r.get<uint8_t>();
    if (d.face < 0 || static_cast<size_t>(d.face) >= nf || source > static_cast<uint8_t>(ConstraintSource::FeatureLine))
      r.fail("damaged session file: constraint " + std::to_string(i) + " out of range");
    d.source = static_cast<ConstraintSource>(source);
    st.constraints.directions.push_back(d);
  }
  st.constraints.featureEdge = r.vec<char>("feature edge");
  if (!st.constraints.featureEdge.empty()) expect(st.constraints.featureEdge.size(), ne, "feature flags");
  st.constraints.indexTargets.resize(r.count(8, "index target"));
  for (size_t i = 0; i < st.constraints.indexTargets.size(); ++i) {
    IndexTarget& t = st.constraints.indexTargets[i];
    t.vertex = r.get<int32_t>();
    t.index4 = r.get<int32_t>();
    if (t.vertex < 0 || static_cast<size_t>(t.vertex) >= nv || (i > 0 && st.constraints.indexTargets[i - 1].vertex >= t.vertex))
      r.fail("damaged session file: index target " + std::to_string(i) + " out of range or out of order");
  }
  st.constraints.lineEdge = r.vec<char>("feature line edge");
  if (!st.constraints.lineEdge.empty()) expect(st.constraints.lineEdge.size(), ne, "feature line flags");
  for (char c : st.constraints.lineEdge)
    if (c != 0 && c != 1) r.fail("damaged session file: a feature line flag is neither 0 nor 1");
  st.field.theta = r.vec<double>("angle");
  expect(st.field.theta.size(), nf, "angles");
  st.field.periodJump = r.vec<int>("period jump");
  expect(st.field.periodJump.size(), ne, "period jumps");
  st.singularVertices = r.vec<int>("singularity");
  for (int v : st.singularVertices)
    if (v < 0 || static_cast<size_t>(v) >= nv) r.fail("damaged session file: singular vertex out of range");
  st.cut.edgeKind.resize(r.count(1, "cut flag"));
  expect(st.cut.edgeKind.size(), ne, "cut flags");
  for (CutKind& k : st.cut.edgeKind) {
    const uint8_t b = r.get<uint8_t>();
    if (b > static_cast<uint8_t>(CutKind::Singularity)) r.fail("damaged session file: unknown cut kind");
    k = static_cast<CutKind>(b);
  }
  st.cut.diskCutEdges = r.get<int32_t>();
  st.cut.singularityCutEdges = r.get<int32_t>();
  st.combed.theta = r.vec<double>("combed angle");
  expect(st.combed.theta.size(), nf, "combed angles");
  st.combed.periodJump = r.vec<int>("combed period jump");
  expect(st.combed.periodJump.size(), ne, "combed period jumps");
  st.map.cornerUv.resize(r.count(16, "corner"));
  expect(st.map.cornerUv.size(), nh, "corner uvs");
  for (Uv& uv : st.map.cornerUv) uv[0] = r.get<double>(), uv[1] = r.get<double>();
  st.map.scale = r.get<double>();
  st.nonQuadFaces = r.get<int32_t>();
  st.extractionClean = r.get<uint8_t>() != 0;
  const size_t qv = r.count(24, "quad vertex");
  std::vector<PolyMesh::VertexHandle> handles;
  for (size_t i = 0; i < qv; ++i) {
    const double x = r.get<double>(), y = r.get<double>(), z = r.get<double>();
    handles.push_back(s.quads.add_vertex(Vec3(x, y, z)));
  }
  const size_t qf = r.count(4, "quad face");
  for (size_t i = 0; i < qf; ++i) {
    const uint32_t k = r.get<uint32_t>();
    if (k < 3 || k > (bytes.size() - r.at) / 4) r.fail("damaged session file: quad face " + std::to_string(i));
    std::vector<PolyMesh::VertexHandle> face;
    for (uint32_t j = 0; j < k; ++j) {
      const int v = r.get<int32_t>();
      if (v < 0 || static_cast<size_t>(v) >= qv) r.fail("damaged session file: quad vertex index out of range");
      face.push_back(handles[v]);
    }
    if (!s.quads.add_face(face).is_valid()) r.fail("damaged session file: quad face " + std::to_string(i) + " is not manifold");
  }
  if (version >= 3) {
    s.settings.cancelPairs = r.get<double>();
    if (!(s.settings.cancelPairs >= 0) || !std::isfinite(s.settings.cancelPairs))
      r.fail("damaged session file: pair cancellation distance " + std::to_string(s.settings.cancelPairs));
    s.cancellationTargets.resize(r.count(4, "cancellation target"));
    for (size_t i = 0; i < s.cancellationTargets.size(); ++i) {
      IndexTarget& t = s.cancellationTargets[i];
      t.vertex = r.get<int32_t>();
      t.index4 = 0;
      if (t.vertex < 0 || static_cast<size_t>(t.vertex) >= nv || (i > 0 && s.cancellationTargets[i - 1].vertex >= t.vertex))
        r.fail("damaged session file: cancellation target " + std::to_string(i) + " out of range or out of order");
    }
  } else {
    // Written by a build without the pair cancellation: its field was made with none,
    // whatever SessionSettings defaults to now (a later global run must not cancel).
    s.settings.cancelPairs = 0;
  }
  if (r.at != bytes.size()) r.fail("damaged session file (payload longer than its content)");
  s.geometry = computeSurfaceGeometry(s.mesh);
  return s;
}

void saveSession(const Session& session, const std::string& path) {
  const std::string bytes = serializeSession(session);
  writeFileAtomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) throw std::runtime_error(path + ": cannot write the session file");
  });
}

Session loadSession(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputFileError(path, "cannot open the session file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputFileError(path, "cannot read the session file");
  return deserializeSession(buffer.str(), path);
}

}  // namespace quadcage
