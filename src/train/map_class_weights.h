#pragma once
// The per-class weights of the class-weighted SLI map loss (DESIGN §6.5, issue 20): the unweighted loss
// over 41 channels is minimised by predicting the frequent classes (free floor, walls) everywhere, so each
// class is weighted by how rare it is among the observed cells of the train store's ego-map targets.
#include <cstddef>
#include <vector>

namespace rvinav {

class TrajectoryStore;

// Class frequencies f_c over the observed cells (target ≥ 0) of the store's first `max_records` records in
// key order (the same on every rank), and w_c = clamp(sqrt(median f / f_c), 0.1, 10) for the classes seen
// (the median over the classes seen), 1 for classes never seen (their BCE term only pushes logits down).
// The square root and the clamp keep a class that covers a few cells from outweighing the layout.
std::vector<double> map_class_weights(const TrajectoryStore& store, int classes, size_t max_records = 200);

// The same from counts of observed cells per class (the arithmetic above, testable without a store).
std::vector<double> map_class_weights_from_counts(const std::vector<double>& counts);

}  // namespace rvinav
