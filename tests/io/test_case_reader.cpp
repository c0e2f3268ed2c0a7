#include <gtest/gtest.h>

#include "io/case_reader.hpp"

using namespace hfdem;

TEST(Units, ParsesPrefixedAndCompoundUnits) {
  std::string err;
  auto q = parse_quantity("10 MPa", &err);
  ASSERT_TRUE(q);
  EXPECT_DOUBLE_EQ(q->value, 1e7);
  EXPECT_EQ(q->dimension, dim::stress);
  q = parse_quantity("1 mPa*s", &err);
  ASSERT_TRUE(q);
  EXPECT_DOUBLE_EQ(q->value, 1e-3);
  EXPECT_EQ(q->dimension, dim::viscosity);
  q = parse_quantity("2650 kg/m^3", &err);
  ASSERT_TRUE(q);
  EXPECT_DOUBLE_EQ(q->value, 2650);
  EXPECT_EQ(q->dimension, dim::density);
  EXPECT_FALSE(parse_quantity("10 furlongs", &err));
  EXPECT_NE(err.find("furlongs"), std::string::npos);
}

TEST(Units, NormalisedSystemHasUnitModulusDiameterDensity) {
  // d = 1 mm, E = 50 GPa, rho = 2500 kg/m^3: c = sqrt(E/rho) = 4472.1 m/s.
  auto u = UnitSystem::normalised(1e-3, 50e9, 2500);
  EXPECT_NEAR(u.from_si(50e9, dim::stress), 1.0, 1e-12);
  EXPECT_NEAR(u.from_si(1e-3, dim::length), 1.0, 1e-12);
  EXPECT_NEAR(u.from_si(2500, dim::density), 1.0, 1e-12);
  EXPECT_NEAR(u.time_scale(), 1e-3 / std::sqrt(50e9 / 2500), 1e-18);
}

TEST(CaseReader, ErrorNamesKeyPathAndLine) {
  auto doc = CaseDocument::from_string("a:\n  b: 1\n  c: hello\n", "t.yaml");
  auto r = doc.root();
  auto a = r.child("a");
  EXPECT_EQ(a.number("b"), 1.0);
  try {
    a.number("c");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_EQ(e.key_path(), "a.c");
    EXPECT_EQ(e.mark().line, 3);
    EXPECT_NE(std::string(e.what()).find("t.yaml:3"), std::string::npos);
  }
}

TEST(CaseReader, UnknownKeySuggestsNearest) {
  auto doc = CaseDocument::from_string("damping: 0.7\nseeed: 3\n", "t.yaml");
  auto r = doc.root();
  r.number_or("damping", 0.7);
  r.integer_or("seed", 1);
  try {
    doc.reject_unknown_keys();
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.key_path(), "seeed");
    EXPECT_NE(std::string(e.what()).find("did you mean 'seed'"), std::string::npos);
  }
}

TEST(CaseReader, WrongDimensionIsRejected) {
  auto doc = CaseDocument::from_string("E: 10 m\n", "t.yaml");
  EXPECT_THROW(doc.root().number("E", dim::stress), InputError);
}

TEST(CaseReader, BrokenYamlAndEmptyFileAreInputErrors) {
  EXPECT_THROW(CaseDocument::from_string("a: [1, 2\n"), InputError);
  EXPECT_THROW(CaseDocument::from_string(""), InputError);
  EXPECT_THROW(CaseDocument::from_string(std::string("a\0b", 3)), InputError);
}
