#pragma once
// The face walk of a half-edge graph given as per-vertex link lists (link[v][e] is the
// e-th outgoing edge of v, with .vertex its far end, < 0 when dead, and .edge the
// index of the way back in the far end's list). The face to the left of (q, i) is
// walked by turning to the previous link at each far end, as QEx builds its faces.
#include <vector>

namespace quadcage::extract {

// Walks from link (q, i), marking each link used and handing it to visit(v, e), until
// it closes at (q, i) (returns true), meets a used or dead link or a far end without a
// previous link (previous(v, e) < 0), or has walked maxFaceSize + 1 links (false).
template <class Links, class Previous, class Visit>
bool walkFace(const Links& link, std::vector<std::vector<char>>& used, int q, int i, int maxFaceSize,
              const Previous& previous, const Visit& visit) {
  int cv = q, ce = i;
  for (int steps = 0; steps <= maxFaceSize; ++steps) {
    if (used[cv][ce] || link[cv][ce].vertex < 0) return false;
    used[cv][ce] = 1;
    visit(cv, ce);
    const auto& l = link[cv][ce];
    const int next = previous(l.vertex, l.edge);
    if (next < 0) return false;
    cv = l.vertex;
    ce = next;
    if (cv == q && ce == i) return true;
  }
  return false;
}

}  // namespace quadcage::extract
