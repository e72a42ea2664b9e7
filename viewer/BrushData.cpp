#include "BrushData.h"

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "Style.h"
#include "OverlayData.h"

namespace quadcage::viewer {

std::vector<std::array<int, 2>> bresenhamLine(int x0, int y0, int x1, int y1) {
  std::vector<std::array<int, 2>> out;
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (;;) {
    out.push_back({x0, y0});
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
    }
  }
  return out;
}

Ray screenRay(const Eigen::Matrix4f& view, const Eigen::Matrix4f& projection, double x, double y, int width, int height) {
  const Eigen::Matrix4d inverse = (projection.cast<double>() * view.cast<double>()).inverse();
  const double ndcX = 2.0 * (x + 0.5) / width - 1.0;
  const double ndcY = 1.0 - 2.0 * (y + 0.5) / height;  // window y grows downward
  auto unproject = [&](double z) {
    const Eigen::Vector4d p = inverse * Eigen::Vector4d(ndcX, ndcY, z, 1.0);
    return Eigen::Vector3d(p.head<3>() / p[3]);
  };
  const Eigen::Vector3d nearPoint = unproject(-1.0), farPoint = unproject(1.0);
  return {nearPoint, farPoint - nearPoint};
}

TrianglePicker::TrianglePicker(const TriMesh& mesh) {
  corners_.reserve(mesh.n_faces());
  for (auto f : mesh.faces()) {
    auto h = OpenMesh::make_smart(mesh.halfedge_handle(f), mesh);
    auto e = [&](const Vec3& p) { return Eigen::Vector3d(p[0], p[1], p[2]); };
    corners_.push_back({e(mesh.point(h.from())), e(mesh.point(h.to())), e(mesh.point(h.next().to()))});
  }
}

std::optional<PickHit> TrianglePicker::pick(const Ray& ray) const {
  std::optional<PickHit> best;
  double bestT = std::numeric_limits<double>::infinity();
  for (size_t f = 0; f < corners_.size(); ++f) {
    const auto& c = corners_[f];
    const Eigen::Vector3d e1 = c[1] - c[0], e2 = c[2] - c[0];
    const Eigen::Vector3d p = ray.direction.cross(e2);
    const double det = e1.dot(p);
    if (std::abs(det) < 1e-300) continue;  // parallel (both sides count: meshes may be open)
    const double inv = 1.0 / det;
    const Eigen::Vector3d s = ray.origin - c[0];
    const double u = s.dot(p) * inv;
    if (u < 0 || u > 1) continue;
    const Eigen::Vector3d q = s.cross(e1);
    const double v = ray.direction.dot(q) * inv;
    if (v < 0 || u + v > 1) continue;
    const double t = e2.dot(q) * inv;
    if (t < 0 || t >= bestT) continue;
    bestT = t;
    PickHit hit;
    hit.sample.face = static_cast<int>(f);
    hit.sample.bary = {1.0 - u - v, u, v};
    hit.t = t;
    best = hit;
  }
  return best;
}

namespace {
void push3(std::vector<float>& out, const Vec3& p) {
  for (int k = 0; k < 3; ++k) out.push_back(static_cast<float>(p[k]));
}
}  // namespace

std::vector<float> strokeSegments(const TriMesh& mesh, const std::vector<SurfaceSample>& samples) {
  std::vector<float> out;
  for (size_t i = 1; i < samples.size(); ++i) {
    push3(out, samplePoint(mesh, samples[i - 1]));
    push3(out, samplePoint(mesh, samples[i]));
    for (int k = 0; k < 3; ++k) out.push_back(style::kBrushStrokeRGB8[k] / 255.0f);
    out.push_back(1.0f);
  }
  return out;
}

std::vector<float> regionTriangles(const TriMesh& mesh, const std::vector<int>& faces) {
  std::vector<float> out;
  out.reserve(faces.size() * 9);
  for (int f : faces) {
    auto h = OpenMesh::make_smart(mesh.halfedge_handle(TriMesh::FaceHandle(f)), mesh);
    push3(out, mesh.point(h.from()));
    push3(out, mesh.point(h.to()));
    push3(out, mesh.point(h.next().to()));
  }
  return out;
}

std::vector<ReplayEvent> parseReplay(const std::string& text) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("not JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("events") || !j["events"].is_array())
    throw std::invalid_argument("a replay file is {\"events\": [...]}");
  std::vector<ReplayEvent> out;
  int frame = 0;
  const auto& events = j["events"];
  for (size_t i = 0; i < events.size(); ++i) {
    const auto& e = events[i];
    const std::string where = "event " + std::to_string(i);
    if (!e.is_object() || !e.contains("type") || !e["type"].is_string()) throw std::invalid_argument(where + ": no \"type\"");
    auto integer = [&](const char* name, int fallback) {
      if (!e.contains(name)) return fallback;
      if (!e[name].is_number_integer()) throw std::invalid_argument(where + ": \"" + name + "\" is not an integer");
      return e[name].get<int>();
    };
    auto number = [&](const char* name) {
      if (!e.contains(name) || !e[name].is_number() || !std::isfinite(e[name].get<double>()))
        throw std::invalid_argument(where + ": \"" + name + "\" is not a number");
      return e[name].get<double>();
    };
    ReplayEvent r;
    const int f = integer("frame", frame);
    if (f < frame) throw std::invalid_argument(where + ": frame goes back");
    frame = r.frame = f;
    const std::string type = e["type"].get<std::string>();
    if (type == "move") {
      r.type = ReplayEvent::Type::Move;
      r.x = number("x");
      r.y = number("y");
    } else if (type == "press" || type == "release") {
      r.type = type == "press" ? ReplayEvent::Type::Press : ReplayEvent::Type::Release;
      r.button = integer("button", 0);
      if (r.button < 0 || r.button > 2) throw std::invalid_argument(where + ": button is 0, 1 or 2");
      r.mods = integer("mods", 0);
    } else if (type == "key") {
      r.type = ReplayEvent::Type::Key;
      if (!e.contains("key")) throw std::invalid_argument(where + ": no \"key\"");
      if (e["key"].is_string() && e["key"].get<std::string>().size() == 1) {
        const char c = e["key"].get<std::string>()[0];
        if (!std::isalnum(static_cast<unsigned char>(c))) throw std::invalid_argument(where + ": key is a letter or digit");
        r.key = std::toupper(static_cast<unsigned char>(c));
      } else {
        r.key = integer("key", 0);
      }
      r.mods = integer("mods", 0);
    } else if (type == "wait_idle") {
      r.type = ReplayEvent::Type::WaitIdle;
    } else {
      throw std::invalid_argument(where + ": unknown type \"" + type + "\" (move, press, release, key, wait_idle)");
    }
    out.push_back(r);
  }
  return out;
}

}  // namespace quadcage::viewer
