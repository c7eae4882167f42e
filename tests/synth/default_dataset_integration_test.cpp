// The embedded default dataset (`scenes generate --count 40 --seed 0`, `episodes generate --per-scene 90
// --seed 0 --phrase-bank 1`: the data of every protocol v3 experiment record, docs/RESULTS.md) comes out
// byte for byte as the records' fingerprints say. A generator change fails it on purpose (the records
// would silently stop resuming: raise the experiments' versions with it); so does a machine whose kernels
// differ, which is what it caught first: Embree's AVX-512 ray kernels changed the train split's landmark
// visibility until the renderer pinned AVX2 (docs/DECISIONS.md "Embree pinned to AVX2").
#include <gtest/gtest.h>

#include <filesystem>

#include "cli_runner.h"
#include "task/split_fingerprint.h"
#include "test_support.h"

namespace rvinav {
namespace {

namespace fs = std::filesystem;

TEST(DefaultDataset, RegeneratesTheSplitsEveryExperimentRecordWasMeasuredOn) {
  const fs::path root = test::scratch_dir("default_dataset");
  const fs::path log = root / "log.txt";
  const std::string scenes = (root / "scene_datasets/synth").string(), out = (root / "datasets/r2r_synth").string();
  ASSERT_EQ(test::run_cli("scenes generate --out " + scenes + " --count 40 --seed 0", log), 0) << test::read_text(log);
  ASSERT_EQ(test::run_cli("episodes generate --task vln --scenes " + scenes + " --out " + out +
                              " --per-scene 90 --seed 0 --phrase-bank 1",
                          log),
            0)
      << test::read_text(log);
  const char* why = "differs from the data the experiment records were measured on: a generator change (raise the "
                    "experiments' versions) or kernels of this CPU that other machines lack (libm's FMA paths, Embree)";
  EXPECT_EQ(split_fingerprint(out, "val_unseen"), "f00033cd614389f2") << why;
  EXPECT_EQ(split_fingerprint(out, "train"), "f64175bd89f18153") << why;
}

}  // namespace
}  // namespace rvinav
