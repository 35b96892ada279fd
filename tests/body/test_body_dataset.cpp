#include "vfit/body/body_dataset.hpp"
#include "vfit/core/error.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

using namespace vfit;
using namespace vfit::body;
namespace fs = std::filesystem;

namespace {
BodyDatasetOptions small_options(std::uint64_t seed) {
  BodyDatasetOptions o;
  o.seed = seed;
  o.per_class = 4;
  o.test_per_class = 1;
  return o;
}
}  // namespace

TEST(BodyDataset, CountsPerClassAndSplitAndClassesMatchTheChart) {
  const BodyDataset ds = generate_body_dataset(small_options(11));
  ASSERT_EQ(ds.bodies.size(), 12u);
  int count[3][2] = {};
  for (const auto& b : ds.bodies) {
    ++count[static_cast<int>(b.size)][b.split == "test"];
    const auto& row = kSizeChart[static_cast<int>(b.size)];
    EXPECT_GE(b.measurements.bust, row.bust_lo);
    EXPECT_LT(b.measurements.bust, row.bust_hi);
    EXPECT_EQ(classify(b.measurements), b.size);
  }
  for (auto& c : count) {
    EXPECT_EQ(c[0], 3);
    EXPECT_EQ(c[1], 1);
  }
}

TEST(BodyDataset, DeterministicFromTheSeed) {
  const BodyDataset a = generate_body_dataset(small_options(5)), b = generate_body_dataset(small_options(5)),
                    c = generate_body_dataset(small_options(6));
  ASSERT_EQ(a.bodies.size(), b.bodies.size());
  for (size_t i = 0; i < a.bodies.size(); ++i) {
    EXPECT_EQ(a.bodies[i].params.weight, b.bodies[i].params.weight);
    EXPECT_EQ(a.bodies[i].split, b.bodies[i].split);
  }
  EXPECT_NE(a.bodies[0].params.weight, c.bodies[0].params.weight);
}

TEST(BodyDataset, WriteAndReadBackTheManifest) {
  const fs::path dir = fs::temp_directory_path() / ("vfit_bodies_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  BodyDatasetOptions o = small_options(3);
  o.per_class = 1;
  o.test_per_class = 0;
  const BodyDataset ds = generate_body_dataset(o);
  write_body_dataset(ds, dir);
  const BodyDataset back = read_body_manifest(dir);
  ASSERT_EQ(back.bodies.size(), 3u);
  for (size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back.bodies[i].id, ds.bodies[i].id);
    EXPECT_TRUE(fs::exists(dir / (ds.bodies[i].id + ".obj.json")));
    const Body b = load_dataset_body(dir, back.bodies[i]);
    const Body ref = BodyModel::shipped().build(ds.bodies[i].params);
    EXPECT_LT((b.skin.V - ref.skin.V).cwiseAbs().maxCoeff(), 1e-5);
    EXPECT_NEAR((b.joint("l-shoulder") - ref.joint("l-shoulder")).norm(), 0.0, 1e-9);
  }
  // A broken manifest is refused with its path.
  std::ofstream(dir / "manifest.json") << "{\"format\": \"vfit-body-dataset\", \"seed\": 1}";
  try {
    read_body_manifest(dir);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("manifest.json"), std::string::npos);
  }
}
