#include "local/SlottedMatrix.h"

#include <algorithm>

namespace quadcage {

void SlottedMatrix::build(int rows, int cols, const std::vector<Eigen::Triplet<double>>& triplets) {
  matrix_.resize(rows, cols);
  matrix_.setFromTriplets(triplets.begin(), triplets.end());
  matrix_.makeCompressed();
  slot_.resize(triplets.size());
  first_.assign(triplets.size(), 0);
  std::vector<char> seen(static_cast<size_t>(matrix_.nonZeros()), 0);
  const int* outer = matrix_.outerIndexPtr();
  const int* inner = matrix_.innerIndexPtr();
  for (size_t t = 0; t < triplets.size(); ++t) {
    const int col = triplets[t].col(), row = triplets[t].row();
    slot_[t] = static_cast<int>(std::lower_bound(inner + outer[col], inner + outer[col + 1], row) - inner);
    if (!seen[size_t(slot_[t])]) first_[t] = seen[size_t(slot_[t])] = 1;
  }
}

}  // namespace quadcage
