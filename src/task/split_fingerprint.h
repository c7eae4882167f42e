#pragma once
// The content fingerprint of one split folder of a dataset (<dataset>/<split>/): every regular file in
// it, by name and decompressed bytes (gzip framing is not content), in name order. An experiment's records
// carry it (eval/experiment.cpp), so that a record kept from an earlier session is resumed only on the data
// it was measured on; the default dataset's test pins it (tests/synth/default_dataset_integration_test.cpp).
#include <string>

namespace rvinav {

// 16 hex digits. Throws Error naming the folder when it does not exist.
std::string split_fingerprint(const std::string& dataset_dir, const std::string& split);

}  // namespace rvinav
