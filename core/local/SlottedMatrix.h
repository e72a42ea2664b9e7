#pragma once
// A sparse matrix re-assembled many times from the same triplet sequence with other
// values (the local map's stiffening rounds: the weights change, the pattern does not).
// The first assembly goes through setFromTriplets and remembers each triplet's slot in
// the value array; later ones write the values into their slots, summing repeated
// entries as setFromTriplets does (the first value, then + each later one in triplet
// order), so the matrix is bit for bit the one setFromTriplets would give.
#include <Eigen/SparseCore>
#include <vector>

namespace quadcage {

class SlottedMatrix {
 public:
  // The pattern and the slots of `triplets` (the matrix holds their values).
  void build(int rows, int cols, const std::vector<Eigen::Triplet<double>>& triplets);
  bool built() const { return !slot_.empty(); }
  size_t triplets() const { return slot_.size(); }

  // Triplet t's new value; call for t = 0, 1, ... in order, every triplet once per assembly.
  void set(size_t t, double value) {
    double& entry = matrix_.valuePtr()[slot_[t]];
    entry = first_[t] ? value : entry + value;
  }

  const Eigen::SparseMatrix<double>& matrix() const { return matrix_; }

 private:
  Eigen::SparseMatrix<double> matrix_;
  std::vector<int> slot_;    // per triplet: its index in matrix_.valuePtr()
  std::vector<char> first_;  // per triplet: the first one of its slot
};

}  // namespace quadcage
