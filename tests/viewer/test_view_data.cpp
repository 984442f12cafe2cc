// The view of real solves (the built CLI solves the flagship and two single-support examples once):
// forward kinematics from trajectory.csv puts the soles where the force layer put the contact
// points (a second, independent kinematic path: the force layer walks from the fixed support foot,
// the viewer from the URDF root), the CoM moves as the scenario asks, and the page embeds it all.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "contacto/core/error.hpp"
#include "contacto/core/output_folder.hpp"
#include "contacto/io/csv.hpp"
#include "contacto/io/json_file.hpp"
#include "contacto/viewer/html_page.hpp"
#include "contacto/viewer/view_data.hpp"
#include "viewer_test_util.hpp"

namespace {

namespace ct = contacto::testing;

namespace fs = std::filesystem;
using namespace contacto;
using namespace contacto::viewer;
using ct::TempDir;

class SolvedRuns : public ::testing::Test {
 protected:
  static void TearDownTestSuite() { scratch_.reset(); }
  void SetUp() override { CONTACTO_REQUIRE_CLI(); }
  /// The output folder of a shipped example, solved once per test process, on first use.
  static fs::path run(const char* name) {
    if (!scratch_) scratch_ = std::make_unique<TempDir>("viewer_solved");
    const fs::path out = scratch_->path / name;
    if (!fs::exists(out)) {
      const auto r = ct::runCliIn(*scratch_, "solve " + ct::shellQuote((ct::examplesDir() / (std::string(name) + ".yaml")).string()) +
                                                 " --out " + ct::shellQuote(out.string()) + " --quiet --no-figures");
      EXPECT_EQ(r.code, 0) << name << ": " << r.err;
    }
    return out;
  }
  static std::unique_ptr<TempDir> scratch_;
};
std::unique_ptr<TempDir> SolvedRuns::scratch_;

TEST_F(SolvedRuns, SolesFromKinematicsMeetTheContactPointsOfForcesCsv) {
  for (const char* name : {"hrp2_double_support", "hrp2_single_support", "jvrc1_single_support"}) {
    const ViewData v = loadViewData(run(name));
    ASSERT_FALSE(v.frame_times.empty());
    // Every contact point is a corner of the sole of the same name.
    double worst = 0.0;
    int matched = 0;
    for (std::size_t k = 0; k < v.points.size(); ++k) {
      Eigen::Index corner = 0;
      for (const SoleView& s : v.soles) {
        if (s.name == v.points[k].contact) {
          corner += v.points[k].index;
          for (Eigen::Index f = 0; f < v.anchors.rows(); ++f)
            worst = std::max(worst, (v.sole_corners.row(f).segment<3>(3 * corner) -
                                     v.positions.row(f).segment<3>(3 * static_cast<Eigen::Index>(k))).cwiseAbs().maxCoeff());
          ++matched;
          break;
        }
        corner += s.corners_in_link.cols();
      }
    }
    EXPECT_EQ(matched, static_cast<int>(v.points.size())) << name;
    EXPECT_LT(worst, 1e-9) << name << ": sole corners (FK from trajectory.csv) vs forces.csv positions [m]";
    // Soles in contact / lifted: the flagship stands on both feet, single support on one.
    int in_contact = 0;
    for (const SoleView& s : v.soles) in_contact += s.in_contact;
    EXPECT_EQ(in_contact, std::string(name).find("double") != std::string::npos ? 2 : 1) << name;
  }
}

TEST_F(SolvedRuns, FramesComAndSupportPolygon) {
  const ViewData v = loadViewData(run("hrp2_double_support"));
  // 2.2 s at the default 50 Hz: t = 0, 0.02, ..., 2.2.
  ASSERT_EQ(v.frame_times.size(), 111u);
  EXPECT_NEAR(v.frame_times.front(), 0.0, 1e-12);
  EXPECT_NEAR(v.frame_times.back(), 2.2, 1e-12);
  EXPECT_NEAR(v.frame_times[1], 0.02, 1e-12);
  // The scenario lowers the CoM by 10 cm (motion.generated.com_offset: -0.10) and keeps it over the
  // feet: inside the support polygon at every frame, by more than 2 cm.
  EXPECT_NEAR(v.com(v.com.rows() - 1, 2) - v.com(0, 2), -0.10, 2e-3);
  for (double d : v.com_support_distance) EXPECT_GT(d, 0.02);
  for (const auto& hull : v.support_hull) EXPECT_GE(hull.size(), 4u);  // two soles of 4 corners: a hull of 4 to 8
  // The ground is the soles' plane.
  double lowest = 1e9;
  for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(v.points.size()); ++k) lowest = std::min(lowest, v.positions(0, 3 * k + 2));
  EXPECT_DOUBLE_EQ(v.ground_z, lowest);
  // The plot keeps every row of forces.csv; its maximum agrees with report.json's dense check
  // (which adds the critical points between rows, so it can only be larger).
  const io::CsvTable forces = io::readCsv(run("hrp2_double_support") / "forces.csv");
  ASSERT_EQ(v.plot_times.size(), static_cast<std::size_t>(forces.values.rows()));
  const double reported = io::readJson(run("hrp2_double_support") / "report.json").at("dense_check").at("max_cone_ratio").get<double>();
  EXPECT_LE(v.plot_ratio.maxCoeff(), reported + 1e-12);
  EXPECT_GT(v.plot_ratio.maxCoeff(), reported - 1e-3);
  // Margins and ratios at frames are the same cone: margin = mu f_n (1 - ratio).
  for (Eigen::Index f = 0; f < v.cone_ratio.rows(); ++f)
    for (Eigen::Index k = 0; k < v.cone_ratio.cols(); ++k) {
      const Eigen::Vector3d force = v.forces.row(f).segment<3>(3 * k).transpose();
      const Eigen::Vector3d n = v.normals.row(f).segment<3>(3 * k).transpose();
      const double mu_fn = v.points[static_cast<std::size_t>(k)].mu * force.dot(n);
      EXPECT_NEAR(v.cone_margin(f, k), mu_fn * (1.0 - v.cone_ratio(f, k)), 1e-9 * std::max(1.0, mu_fn));
    }
}

TEST_F(SolvedRuns, FrameRateOption) {
  const ViewData v = loadViewData(run("hrp2_double_support"), {10.0});
  ASSERT_EQ(v.frame_times.size(), 23u);  // 0, 0.1, ..., 2.2
  EXPECT_NEAR(v.frame_times[7], 0.7, 1e-12);
  EXPECT_THROW(loadViewData(run("hrp2_double_support"), {0.0}), InputError);
  EXPECT_THROW(loadViewData(run("hrp2_double_support"), {-5.0}), InputError);
}

TEST_F(SolvedRuns, SingleSupportLiftsTheFreeFoot) {
  const ViewData v = loadViewData(run("hrp2_single_support"));
  // The lifted sole (not in contact) rises above the ground; the support sole stays on it.
  for (std::size_t s = 0, corner = 0; s < v.soles.size(); corner += static_cast<std::size_t>(v.soles[s].corners_in_link.cols()), ++s) {
    const Eigen::Index c = static_cast<Eigen::Index>(3 * corner + 2);
    const double lift = v.sole_corners.col(c).maxCoeff() - v.ground_z;
    if (v.soles[s].in_contact) EXPECT_LT(std::abs(lift), 1e-9) << v.soles[s].name;
    else EXPECT_GT(lift, 0.02) << v.soles[s].name;
  }
}

/// The JSON inside the page's data <script>.
nlohmann::json embeddedData(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"contacto-data\">";
  const auto a = html.find(open);
  const auto b = html.find("</script>", a);
  EXPECT_NE(a, std::string::npos);
  return nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
}

TEST_F(SolvedRuns, CliAddsThePageToTheRunFolder) {
  TempDir scratch("viewer_cli");
  const fs::path copy = scratch / "run";
  writeDirectoryAtomically(copy, {}, [&](const fs::path& d) {  // a run folder of its own, as solve writes it
    for (const auto& e : fs::directory_iterator(run("hrp2_double_support")))
      if (e.path().filename() != kOutputMarkerName) fs::copy_file(e.path(), d / e.path().filename());
  });
  const std::string forces = ct::readText(copy / "forces.csv");
  const auto r = ct::runCliIn(scratch, "view " + ct::shellQuote(copy.string()));
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path page = copy / "view.html";
  ASSERT_TRUE(fs::is_regular_file(page));
  EXPECT_EQ(ct::readText(copy / "forces.csv"), forces);
  EXPECT_EQ(validateOutputFolder(copy), OutputFolderState::PreviousOutput) << "the marker must list view.html";
  const std::string html = ct::readText(page);
  EXPECT_EQ(html.find("http://"), std::string::npos) << "the page must not load anything";
  EXPECT_EQ(html.find("https://"), std::string::npos) << "the page must not load anything";
  const nlohmann::json j = embeddedData(html);
  const ViewData v = loadViewData(copy);
  EXPECT_EQ(j.at("frames").at("t").size(), v.frame_times.size());
  EXPECT_EQ(j.at("points").size(), v.points.size());
  // Positions are embedded to 0.01 mm.
  EXPECT_NEAR(j.at("frames").at("com").at(50).at(2).get<double>(), v.com(50, 2), 0.5e-5 + 1e-12);
  EXPECT_EQ(j.at("status"), "solved");
  // A solve may replace the folder afterwards (the page is contacto's, listed in the marker).
  const auto again = ct::runCliIn(scratch, "solve " + ct::shellQuote((ct::examplesDir() / "hrp2_double_support.yaml").string()) +
                                               " --out " + ct::shellQuote(copy.string()) + " --quiet --no-figures");
  EXPECT_EQ(again.code, 0) << again.err;
  EXPECT_FALSE(fs::exists(page));
}

TEST_F(SolvedRuns, CliNeverOverwrites) {
  TempDir scratch("viewer_refuse");
  const fs::path foreign = scratch / "notes.html";
  ct::writeText(foreign, "<html>my notes</html>");
  auto r = ct::runCliIn(scratch, "view " + ct::shellQuote(run("hrp2_double_support").string()) + " --out " + ct::shellQuote(foreign.string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("notes.html"), std::string::npos) << r.err;
  EXPECT_EQ(ct::readText(foreign), "<html>my notes</html>");
  // A new file: written; a second time: refused (it exists), with the frame rate option honoured.
  const fs::path page = scratch / "v.html";
  r = ct::runCliIn(scratch, "view " + ct::shellQuote(run("hrp2_double_support").string()) + " --out " + ct::shellQuote(page.string()) +
                                " --frame-rate 5");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(embeddedData(ct::readText(page)).at("frames").at("t").size(), 12u);  // 5 Hz: 0, 0.2, ..., 2.2
  r = ct::runCliIn(scratch, "view " + ct::shellQuote(run("hrp2_double_support").string()) + " --out " + ct::shellQuote(page.string()));
  EXPECT_EQ(r.code, 2);
  // A folder that is not contacto's: exit 2, nothing written.
  const fs::path mine = scratch / "mine";
  fs::create_directory(mine);
  for (const char* f : {"report.json", "solution.json", "trajectory.csv", "forces.csv"})
    fs::copy_file(run("hrp2_double_support") / f, mine / f);
  scratch.handToUnprivilegedUser();
  r = ct::runCliIn(scratch, "view " + ct::shellQuote(mine.string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cannot add view.html"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--out FILE"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(mine / "view.html"));
  // Not a solve output at all.
  r = ct::runCliIn(scratch, "view " + ct::shellQuote(scratch.path.string()) + " --out " + ct::shellQuote((scratch / "x.html").string()));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("report.json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(scratch / "x.html"));
}

TEST_F(SolvedRuns, MalformedFilesNameTheFile) {
  TempDir scratch("viewer_malformed");
  const fs::path copy = scratch / "run";
  fs::copy(run("hrp2_double_support"), copy);
  // A joint column missing from trajectory.csv.
  std::string traj = ct::readText(copy / "trajectory.csv");
  traj.replace(traj.find("RLEG_JOINT2"), 11, "RLEG_JOINTX");
  ct::writeText(copy / "trajectory.csv", traj);
  try {
    loadViewData(copy);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("trajectory.csv"), std::string::npos) << e.what();
  }
  fs::copy_file(run("hrp2_double_support") / "trajectory.csv", copy / "trajectory.csv", fs::copy_options::overwrite_existing);
  // forces.csv with a row less.
  std::string forces = ct::readText(copy / "forces.csv");
  forces.erase(forces.rfind('\n', forces.size() - 2) + 1);
  ct::writeText(copy / "forces.csv", forces);
  try {
    loadViewData(copy);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("forces.csv"), std::string::npos) << e.what();
  }
  fs::remove(copy / "forces.csv");
  EXPECT_THROW(loadViewData(copy), InputError);
}

}  // namespace
