// Contact surfaces and sets: loading the shipped contacts.yaml files, frames, scaling, validation.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "testing/temp_dir.hpp"

#include "contacto/contact/contact_set.hpp"
#include "contacto/contact/contacts_yaml.hpp"
#include "contacto/core/error.hpp"
#include "testing/data.hpp"

using namespace contacto;

namespace {

// Expects fn() to throw InputError whose message contains every fragment.
template <class Fn>
void expectInputError(Fn fn, std::initializer_list<std::string> fragments) {
  try {
    fn();
    ADD_FAILURE() << "expected InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const std::string& frag : fragments)
      EXPECT_NE(msg.find(frag), std::string::npos) << "missing '" << frag << "' in: " << msg;
  }
}

using contacto::testing::TempDir;

const char* kGood = R"(LeftFoot:
  link: LLEG_LINK5
  surface_origin: [0.0, 0.0, -0.105]
  outward_normal: [0.0, 0.0, -1.0]
  corners:
    - [-0.1, -0.056, -0.105]
    - [0.13, -0.056, -0.105]
    - [0.13, 0.075, -0.105]
    - [-0.1, 0.075, -0.105]
RightFoot:
  link: RLEG_LINK5
  surface_origin: [0.0, 0.0, -0.105]
  outward_normal: [0.0, 0.0, -2.0]
  corners:
    - [-0.1, -0.075, -0.105]
    - [0.13, -0.075, -0.105]
    - [0.13, 0.056, -0.105]
    - [-0.1, 0.056, -0.105]
)";

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  return text.replace(pos, from.size(), to);
}

}  // namespace

TEST(ContactsYaml, LoadsShippedHrp2SolesWithInwardNormalAndLinkAlignedFrame) {
  const auto surfaces = loadContactSurfaces(contacto::testing::robotFile("hrp2", "contacts.yaml"), 0.7);
  ASSERT_EQ(surfaces.size(), 2u);
  EXPECT_EQ(surfaces[0].name, "LeftFoot");
  EXPECT_EQ(surfaces[0].link, "LLEG_LINK5");
  EXPECT_EQ(surfaces[1].name, "RightFoot");
  EXPECT_EQ(surfaces[1].link, "RLEG_LINK5");
  for (const ContactSurface& s : surfaces) {
    EXPECT_EQ(s.mu, 0.7);
    ASSERT_EQ(s.pointCount(), 4);
    // flat sole: every corner in the plane z = -0.105, 0.23 m x 0.131 m (header comment of the file)
    for (Eigen::Index i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(s.points(2, i), -0.105);
    EXPECT_NEAR(s.points.row(0).maxCoeff() - s.points.row(0).minCoeff(), 0.23, 1e-15);
    EXPECT_NEAR(s.points.row(1).maxCoeff() - s.points.row(1).minCoeff(), 0.131, 1e-15);
    // outward -z: inward normal +z; surface axes = link axes ("sole axes = link axes")
    EXPECT_TRUE(s.inwardNormal().isApprox(Eigen::Vector3d::UnitZ()));
    EXPECT_TRUE(s.axes.isApprox(Eigen::Matrix3d::Identity(), 1e-15));
    EXPECT_TRUE(s.origin.isApprox(Eigen::Vector3d(0, 0, -0.105)));
  }
}

TEST(ContactsYaml, LoadsShippedJvrc1Soles) {
  const auto surfaces = loadContactSurfaces(contacto::testing::robotFile("jvrc1", "contacts.yaml"), 0.5);
  ASSERT_EQ(surfaces.size(), 2u);
  EXPECT_EQ(surfaces[0].link, "L_ANKLE_P_S");
  EXPECT_EQ(surfaces[1].link, "R_ANKLE_P_S");
  for (const ContactSurface& s : surfaces) {
    // corners = surface origin + (+-0.1, +-0.04, 0)  (file header)
    const Eigen::Vector3d c = s.points.rowwise().mean();
    EXPECT_TRUE(c.isApprox(s.origin, 1e-12));
    EXPECT_NEAR(s.points.row(0).maxCoeff() - s.points.row(0).minCoeff(), 0.2, 1e-12);
    EXPECT_NEAR(s.points.row(1).maxCoeff() - s.points.row(1).minCoeff(), 0.08, 1e-12);
  }
}

TEST(ContactSurface, AxesAreRightHandedOrthonormalWithZAlongInwardNormal) {
  for (const Eigen::Vector3d& out : {Eigen::Vector3d(0.3, -0.2, -1.0), Eigen::Vector3d(1, 0, 0),
                                    Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(-0.999, 0.01, 0.02)}) {
    const Eigen::Matrix3d R = surfaceAxesFromOutwardNormal(out);
    EXPECT_TRUE((R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-14));
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    EXPECT_TRUE(R.col(2).isApprox(-out.normalized(), 1e-14));
  }
}

TEST(ContactSurface, ScalingAboutCentroidKeepsCentroidAndScalesDistances) {
  const auto surfaces = loadContactSurfaces(contacto::testing::robotFile("hrp2", "contacts.yaml"), 0.7);
  const ContactSurface& s = surfaces[0];
  const ContactSurface h = scaledAboutCentroid(s, 0.5);
  const Eigen::Vector3d c0 = s.points.rowwise().mean();
  EXPECT_TRUE(h.points.rowwise().mean().isApprox(c0, 1e-15));
  for (Eigen::Index i = 0; i < 4; ++i)
    EXPECT_NEAR((h.points.col(i) - c0).norm(), 0.5 * (s.points.col(i) - c0).norm(), 1e-15);
  // x extent 0.23 -> 0.115, still in the sole plane
  EXPECT_NEAR(h.points.row(0).maxCoeff() - h.points.row(0).minCoeff(), 0.115, 1e-15);
  for (Eigen::Index i = 0; i < 4; ++i) EXPECT_NEAR(h.points(2, i), -0.105, 1e-15);
  expectInputError([&] { scaledAboutCentroid(s, 0.0); }, {"scale"});
  expectInputError([&] { scaledAboutCentroid(s, std::nan("")); }, {"scale"});
}

TEST(ContactSet, OrdersRootPointsFirstAndCounts) {
  ContactSetOptions opt;
  opt.mu = 0.7;
  opt.root = "RightFoot";
  const ContactSet set = loadContactSet(contacto::testing::robotFile("hrp2", "contacts.yaml"), opt);
  EXPECT_EQ(set.rootIndex(), 1);
  EXPECT_EQ(set.root().name, "RightFoot");
  EXPECT_EQ(set.pointCount(), 8);
  EXPECT_EQ(set.rootPointCount(), 4);
  EXPECT_EQ(set.movingPointCount(), 4);
  EXPECT_EQ(set.reducedDimension(), 18);  // the paper's HRP-2 double support: dim f~ = 18
  ASSERT_EQ(set.order().size(), 2u);
  EXPECT_EQ(set.order()[0], 1);
  EXPECT_EQ(set.order()[1], 0);
  EXPECT_EQ(set.pointOffset(1), 0);
  EXPECT_EQ(set.pointOffset(0), 4);
  // world positions of the root corners at half-sitting: link origin (0, -0.06, 0.105) + corner
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0, -0.06, 0.105);
  const Eigen::Matrix3Xd p = set.rootPointsWorld(T);
  for (Eigen::Index i = 0; i < 4; ++i) EXPECT_NEAR(p(2, i), 0.0, 1e-15);  // soles flat at z = 0
  EXPECT_NEAR(p(1, 0), -0.135, 1e-15);

  opt.surfaces = {"LeftFoot"};
  opt.root = "LeftFoot";
  opt.scale = 0.5;
  const ContactSet single = loadContactSet(contacto::testing::robotFile("hrp2", "contacts.yaml"), opt);
  EXPECT_EQ(single.pointCount(), 4);
  EXPECT_EQ(single.reducedDimension(), 6);
  EXPECT_NEAR(single.root().points.row(0).maxCoeff() - single.root().points.row(0).minCoeff(), 0.115, 1e-15);
  EXPECT_NEAR(set.scaled(0.5).root().points.row(1).maxCoeff() - set.scaled(0.5).root().points.row(1).minCoeff(),
              0.0655, 1e-15);
}

TEST(ContactSet, RejectsUnknownRootDuplicatesAndCollinearRoot) {
  const auto surfaces = loadContactSurfaces(contacto::testing::robotFile("hrp2", "contacts.yaml"), 0.7);
  expectInputError([&] { ContactSet(surfaces, "Hand", "scenario.yaml"); }, {"scenario.yaml", "root", "Hand", "LeftFoot"});
  expectInputError([&] { ContactSet(std::vector<ContactSurface>{surfaces[0], surfaces[0]}, "LeftFoot"); }, {"duplicate", "LeftFoot"});
  expectInputError([&] { ContactSet(std::vector<ContactSurface>{}, "LeftFoot"); }, {"at least one"});
  Eigen::Matrix3Xd line(3, 4);
  line << 0, 0.1, 0.2, 0.3, 0, 0.05, 0.1, 0.15, 0, 0, 0, 0;  // collinear
  const ContactSurface bar = makeContactSurface("Bar", "L", 0.5, line, Eigen::Vector3d(0, 0, -1), Eigen::Vector3d::Zero());
  expectInputError([&] { ContactSet(std::vector<ContactSurface>{bar, surfaces[0]}, "Bar"); }, {"Bar", "non-collinear"});
  // a collinear surface is fine when it is not the root (e.g. a hand edge)
  EXPECT_NO_THROW(ContactSet(std::vector<ContactSurface>{bar, surfaces[0]}, "LeftFoot"));
  Eigen::Matrix3Xd two = line.leftCols(2);
  const ContactSurface pair = makeContactSurface("Pair", "L", 0.5, two, Eigen::Vector3d(0, 0, -1), Eigen::Vector3d::Zero());
  expectInputError([&] { ContactSet(std::vector<ContactSurface>{pair}, "Pair"); }, {"Pair", "non-collinear"});
}

TEST(ContactSurface, RejectsBadMuAndNormal) {
  Eigen::Matrix3Xd p = Eigen::Matrix3Xd::Random(3, 4);
  const Eigen::Vector3d n(0, 0, -1), o = Eigen::Vector3d::Zero();
  expectInputError([&] { makeContactSurface("S", "L", 0.0, p, n, o, "f.yaml"); }, {"f.yaml", "'S'", "mu"});
  expectInputError([&] { makeContactSurface("S", "L", -1.0, p, n, o); }, {"mu"});
  expectInputError([&] { makeContactSurface("S", "L", INFINITY, p, n, o); }, {"mu"});
  expectInputError([&] { makeContactSurface("S", "L", 0.5, p, Eigen::Vector3d::Zero(), o); }, {"outward_normal", "non-zero"});
  expectInputError([&] { makeContactSurface("S", "L", 0.5, Eigen::Matrix3Xd(3, 0), n, o); }, {"corners"});
  expectInputError([&] { makeContactSurface("S", "", 0.5, p, n, o); }, {"link"});
  const ContactSurface s = makeContactSurface("S", "L", 0.5, p, Eigen::Vector3d(0, 0, -3), o);
  EXPECT_NEAR(s.outward_normal.norm(), 1.0, 1e-15);
}

TEST(ContactsYaml, ErrorsNameTheFileAndField) {
  TempDir dir;
  // baseline: the template loads, and the non-unit normal is normalized
  const auto ok = loadContactSurfaces(dir.write("ok.yaml", kGood), 0.6);
  EXPECT_TRUE(ok[1].outward_normal.isApprox(Eigen::Vector3d(0, 0, -1)));

  const std::string nonNumeric = dir.write("nonnum.yaml", replaced(kGood, "[0.13, 0.075, -0.105]", "[0.13, abc, -0.105]"));
  expectInputError([&] { loadContactSurfaces(nonNumeric, 0.6); }, {nonNumeric, "LeftFoot.corners[2][1]", "line 8", "abc"});

  const std::string nanEntry = dir.write("nan.yaml", replaced(kGood, "surface_origin: [0.0, 0.0, -0.105]", "surface_origin: [.nan, 0.0, -0.105]"));
  expectInputError([&] { loadContactSurfaces(nanEntry, 0.6); }, {"LeftFoot.surface_origin[0]", "finite"});

  const std::string zeroNormal = dir.write("zero.yaml", replaced(kGood, "[0.0, 0.0, -2.0]", "[0.0, 0.0, 0.0]"));
  expectInputError([&] { loadContactSurfaces(zeroNormal, 0.6); }, {zeroNormal, "RightFoot.outward_normal", "non-zero"});

  const std::string shortVec = dir.write("short.yaml", replaced(kGood, "[0.0, 0.0, -2.0]", "[0.0, -1.0]"));
  expectInputError([&] { loadContactSurfaces(shortVec, 0.6); }, {"RightFoot.outward_normal", "3 numbers"});

  const std::string missing = dir.write("missing.yaml", replaced(kGood, "  link: RLEG_LINK5\n", ""));
  expectInputError([&] { loadContactSurfaces(missing, 0.6); }, {"RightFoot.link", "missing"});

  const std::string unknown = dir.write("unknown.yaml", replaced(kGood, "  link: RLEG_LINK5\n", "  link: RLEG_LINK5\n  mu: 0.3\n"));
  expectInputError([&] { loadContactSurfaces(unknown, 0.6); }, {"RightFoot.mu", "unknown field"});

  const std::string dup = dir.write("dup.yaml", replaced(kGood, "RightFoot:", "LeftFoot:"));
  expectInputError([&] { loadContactSurfaces(dup, 0.6); }, {dup, "LeftFoot", "duplicate"});

  const std::string syntax = dir.write("syntax.yaml", replaced(kGood, "[0.13, -0.056, -0.105]", "[0.13, -0.056, -0.105"));
  expectInputError([&] { loadContactSurfaces(syntax, 0.6); }, {syntax, "syntax"});

  expectInputError([&] { loadContactSurfaces(dir.write("list.yaml", "- 1\n- 2\n"), 0.6); }, {"map of contact surfaces"});
  expectInputError([&] { loadContactSurfaces((std::filesystem::temp_directory_path() / "no_such_contacto.yaml").string(), 0.6); },
                   {"no_such_contacto.yaml", "cannot open"});
  expectInputError([&] { loadContactSurfaces(nonNumeric, 0.0); }, {"mu", "> 0"});
  expectInputError([&] { loadContactSurfaces(nonNumeric, std::nan("")); }, {"mu"});

  // collinear root corners in a file: reported at set construction, naming the file
  const std::string collinear = dir.write(
      "collinear.yaml", replaced(replaced(kGood, "[0.13, 0.056, -0.105]", "[0.13, -0.075, -0.105]"),
                                 "[-0.1, 0.056, -0.105]", "[0.0, -0.075, -0.105]"));
  ContactSetOptions opt;
  opt.mu = 0.6;
  opt.root = "RightFoot";
  expectInputError([&] { loadContactSet(collinear, opt); }, {collinear, "RightFoot", "non-collinear"});
  opt.root = "LeftFoot";
  EXPECT_NO_THROW(loadContactSet(collinear, opt));
  opt.surfaces = {"LeftFoot", "Hand"};
  expectInputError([&] { loadContactSet(collinear, opt); }, {"Hand"});
  opt.surfaces = {};
  opt.scale = -1;
  expectInputError([&] { loadContactSet(collinear, opt); }, {"scale"});
}
