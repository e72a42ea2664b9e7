#include "param/MapIO.h"

#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "io/AtomicFile.h"
#include "mesh/MeshError.h"

namespace quadcage {

void writeMapObj(const TriMesh& mesh, const IntegerGridMap& map, const std::string& path) {
  try {
    writeFileAtomically(path, [&](const std::string& tmp) {
      std::FILE* out = std::fopen(tmp.c_str(), "w");
      if (!out) throw std::runtime_error("cannot open for writing");
      std::fprintf(out, "# quadcage integer-grid map: vt = (u, v) per face corner, grid scale %.17g per unit\n",
                   map.scale);
      for (auto v : mesh.vertices()) {
        const auto& p = mesh.point(v);
        std::fprintf(out, "v %.17g %.17g %.17g\n", p[0], p[1], p[2]);
      }
      for (auto f : mesh.faces())
        for (auto h : f.halfedges()) std::fprintf(out, "vt %.17g %.17g\n", map.cornerUv[h.idx()][0], map.cornerUv[h.idx()][1]);
      long corner = 1;
      for (auto f : mesh.faces()) {
        std::fprintf(out, "f");
        for (auto h : f.halfedges()) std::fprintf(out, " %d/%ld", h.to().idx() + 1, corner++);
        std::fprintf(out, "\n");
      }
      bool ok = std::ferror(out) == 0;
      ok = std::fclose(out) == 0 && ok;
      if (!ok) throw std::runtime_error("write error (disk full?)");
    });
  } catch (const std::exception& e) {
    throw MeshError(MeshErrorKind::WriteFailed, path, e.what());
  }
}

}  // namespace quadcage
