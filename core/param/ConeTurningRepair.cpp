#include "param/ConeTurningRepair.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "param/VertexFan.h"
#include "quality/ConeTurning.h"

namespace quadcage {

namespace {

using Clock = std::chrono::steady_clock;

// Signed angle of the corner (a, b) seen from q.
double angleAt(const Uv& q, const Uv& a, const Uv& b) {
  const double x1 = a[0] - q[0], y1 = a[1] - q[1], x2 = b[0] - q[0], y2 = b[1] - q[1];
  return std::atan2(x1 * y2 - y1 * x2, x1 * x2 + y1 * y2);
}

struct ConeState {
  int variable = -1;           // the u variable of the cone's corner out[0].prev()
  std::vector<Uv> candidates;  // in that corner's chart
  size_t next = 0;             // the candidate of the current rows
  bool settled = false;        // right in the kept map with its row: the row stays in every trial
  bool exhausted() const { return settled || next >= candidates.size(); }
};

}  // namespace

std::vector<Uv> coneTurningCandidates(const TriMesh& mesh, const IntegerGridMap& map, int cone, int index4,
                                      const Uv* relaxed) {
  auto v = OpenMesh::make_smart(mesh.vertex_handle(unsigned(cone)), mesh);
  const VertexFan fan = makeVertexFan(mesh, map, v);
  if (!fan.usable || fan.open || fan.out.empty()) return {};
  // The ring's corners in the reference chart, face by face.
  std::vector<std::pair<Uv, Uv>> ring;
  Uv centroid{0, 0};
  for (size_t k = 0; k < fan.out.size(); ++k) {
    const GridMap toReference = fan.fromReference[k].inverse();
    const Uv a = toReference.apply(map.cornerUv[fan.out[k].idx()]);
    const Uv b = toReference.apply(map.cornerUv[fan.out[k].next().idx()]);
    ring.push_back({a, b});
    centroid[0] += a[0];
    centroid[1] += a[1];
  }
  centroid[0] /= double(ring.size());
  centroid[1] /= double(ring.size());
  const Uv p = referencePoint(map, fan);
  const double expected = 0.5 * M_PI * (4 - index4);
  struct Scored { Uv q; bool turnsRight; double distance; };
  std::vector<Scored> scored;
  for (int du = -1; du <= 1; ++du)
    for (int dv = -1; dv <= 1; ++dv) {
      if (du == 0 && dv == 0) continue;
      const Uv q{std::round(p[0]) + du, std::round(p[1]) + dv};
      double turning = 0;
      for (const auto& [a, b] : ring) turning += angleAt(q, a, b);
      scored.push_back({q, std::fabs(turning - expected) < 0.5 * M_PI, std::hypot(q[0] - centroid[0], q[1] - centroid[1])});
    }
  std::stable_sort(scored.begin(), scored.end(), [](const Scored& x, const Scored& y) {
    if (x.turnsRight != y.turnsRight) return x.turnsRight;
    return x.distance < y.distance;
  });
  std::vector<Uv> candidates;
  if (relaxed) {  // the corners of the relaxed point's cell, nearest first
    std::vector<std::pair<double, Uv>> corners;
    for (int du = 0; du <= 1; ++du)
      for (int dv = 0; dv <= 1; ++dv) {
        const Uv q{std::floor((*relaxed)[0]) + du, std::floor((*relaxed)[1]) + dv};
        if (q[0] == std::round(p[0]) && q[1] == std::round(p[1])) continue;
        corners.push_back({std::hypot(q[0] - (*relaxed)[0], q[1] - (*relaxed)[1]), q});
      }
    std::stable_sort(corners.begin(), corners.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (const auto& corner : corners) candidates.push_back(corner.second);
  }
  for (const Scored& s : scored)
    if (std::find(candidates.begin(), candidates.end(), s.q) == candidates.end()) candidates.push_back(s.q);
  return candidates;
}

ConeTurningRepairResult repairConeTurning(const ConeTurningRepairInput& input, ConeTurningTrial& current,
                                          const ConeTurningRepairOptions& options) {
  const auto start = Clock::now();
  ConeTurningRepairResult result;
  const TriMesh& mesh = *input.mesh;
  auto wrongCones = [&](const IntegerGridMap& map) {
    return measureConeTurning(mesh, map, input.cones, input.index4).wrongTurning;
  };
  std::vector<int> wrong = wrongCones(current.map);
  const std::vector<int> wrongBefore = wrong;
  result.wrongBefore = int(wrong.size());
  result.flipsBefore = result.flipsAfter = current.flips;

  std::map<int, ConeState> states;  // ordered: the rows come in the same order every run
  // Cones that turned wrong in `map` get their candidates from it. True when one was new.
  auto addStates = [&](const IntegerGridMap& map, const std::vector<int>& cones) {
    bool added = false;
    for (int c : cones) {
      if (states.count(c)) continue;
      auto v = OpenMesh::make_smart(mesh.vertex_handle(unsigned(c)), mesh);
      const VertexFan fan = makeVertexFan(mesh, map, v);
      ConeState state;
      if (fan.usable && !fan.out.empty())
        state.variable = 2 * input.topology->cornerInstance[size_t(fan.out[0].prev().idx())];
      const bool pinned = !input.pinned.empty() && input.pinned[size_t(c)];
      if (state.variable >= 0 && !pinned) {
        const Eigen::VectorXd& rx = current.solution.relaxedX;
        const Uv relaxedPoint = rx.size() > state.variable + 1 ? Uv{rx[state.variable], rx[state.variable + 1]} : Uv{0, 0};
        std::vector<Uv> all = coneTurningCandidates(mesh, map, c, input.index4[size_t(c)],
                                                    rx.size() > state.variable + 1 ? &relaxedPoint : nullptr);
        all.resize(std::min(all.size(), size_t(std::max(0, options.candidatesPerCone))));
        state.candidates = std::move(all);
      }
      states.emplace(c, std::move(state));
      added = true;
    }
    return added;
  };
  std::vector<LinearConstraint> settledRows;
  std::vector<int> settledGroups;
  bool changed = addStates(current.map, wrong);
  while (changed && result.solves < options.maxSolves) {
    std::vector<LinearConstraint> rows = settledRows;
    std::vector<int> inPlay, groups = settledGroups;
    for (const auto& [cone, state] : states) {
      if (state.exhausted()) continue;
      if (int(inPlay.size()) >= options.conesPerSolve) break;
      const int g = input.group ? input.group(cone) : cone;
      if (std::find(groups.begin(), groups.end(), g) != groups.end()) continue;
      groups.push_back(g);
      inPlay.push_back(cone);
      const Uv& q = state.candidates[state.next];
      for (int c = 0; c < 2; ++c) rows.push_back(LinearConstraint{{{state.variable + c, 1.0}}, -q[c]});
    }
    if (inPlay.empty()) break;
    ConeTurningTrial trial = input.solve(rows);
    ++result.solves;
    changed = false;
    if (!trial.solved) {
      // Which row was at fault is unknown: every cone moves on.
      for (int cone : inPlay) ++states[cone].next;
      changed = true;
      continue;
    }
    const std::vector<int> wrongTrial = wrongCones(trial.map);
    const bool kept = trial.flips < current.flips && wrongTrial.size() < wrong.size();
    // A point that gave no better map is used up, as is one the cone is still wrong at.
    for (int cone : inPlay) {
      ConeState& state = states[cone];
      if (!kept || std::find(wrongTrial.begin(), wrongTrial.end(), cone) != wrongTrial.end()) {
        ++state.next;
        changed = true;
      } else {
        state.settled = true;
        settledGroups.push_back(input.group ? input.group(cone) : cone);
        const Uv& q = state.candidates[state.next];
        for (int c = 0; c < 2; ++c) settledRows.push_back(LinearConstraint{{{state.variable + c, 1.0}}, -q[c]});
      }
    }
    if (kept) {
      current = std::move(trial);
      wrong = wrongTrial;
      ++result.acceptedSolves;
      if (addStates(current.map, wrong)) changed = true;
    }
  }
  result.wrongAfter = int(wrong.size());
  for (int c : wrongBefore) {
    if (std::find(wrong.begin(), wrong.end(), c) == wrong.end()) ++result.repaired;
    else ++result.refused;
  }
  result.flipsAfter = current.flips;
  result.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return result;
}

}  // namespace quadcage
