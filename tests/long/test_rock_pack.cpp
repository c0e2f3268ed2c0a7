// The shipped rocks (issue 12): `hfdem pack cases/rock_2d.yaml` and
// `cases/rock_3d.yaml`, as they are, reach the targets with
// R_max/R_min = 1.66: solid fraction >= 0.84 (2-D) / 0.62 (3-D), floaters
// <= 1 %, fabric anisotropy <= 0.05, in the interior window of summary.json.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace fs = std::filesystem;

namespace {

nlohmann::json pack(const std::string& name) {
  const fs::path out = fs::path(HFDEM_BINARY_DIR) / "test_rock_pack" / name;
  fs::remove_all(out);
  fs::create_directories(out.parent_path());
  const std::string cmd = std::string(HFDEM_BINARY_DIR) + "/hfdem pack " + HFDEM_SOURCE_DIR + "/cases/" + name +
                          ".yaml --out " + out.string();
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream in(out / "summary.json");
  return nlohmann::json::parse(in);
}

}  // namespace

TEST(RockPack, Rock2dReachesTargets) {
  auto j = pack("rock_2d");
  const auto& p = j.at("packing");
  EXPECT_GE(j.at("particles").get<double>(), 9000);
  EXPECT_GE(p.at("solid_fraction").get<double>(), 0.84);
  EXPECT_LE(p.at("floaters_fraction").get<double>(), 0.01);
  EXPECT_LE(p.at("fabric_anisotropy").get<double>(), 0.05);
}

TEST(RockPack, Rock3dReachesTargets) {
  auto j = pack("rock_3d");
  const auto& p = j.at("packing");
  EXPECT_GE(j.at("particles").get<double>(), 18000);
  EXPECT_GE(p.at("solid_fraction").get<double>(), 0.62);
  EXPECT_LE(p.at("floaters_fraction").get<double>(), 0.01);
  EXPECT_LE(p.at("fabric_anisotropy").get<double>(), 0.05);
}
