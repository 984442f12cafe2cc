// The page: slots filled, data escaped so that no string can end the <script>; the output rules
// (a new file is never written over anything; a run folder is rewritten only if contacto wrote it).
#include <gtest/gtest.h>

#include "contacto/core/error.hpp"
#include "contacto/core/output_folder.hpp"
#include "contacto/viewer/html_page.hpp"
#include "viewer_test_util.hpp"

namespace {

namespace ct = contacto::testing;

namespace fs = std::filesystem;
using namespace contacto;
using namespace contacto::viewer;
using ct::TempDir;

TEST(ViewerHtml, DataCannotCloseTheScriptAndTitleIsEscaped) {
  const nlohmann::json view = {{"scenario", "a</script><b>&\"{{SCRIPT}}"}, {"description", "</SCRIPT>--><!--"}};
  const std::string html = viewerHtml(view);
  EXPECT_NE(html.find(kViewerGenerator), std::string::npos);
  EXPECT_NE(html.find("<title>contacto view: a&lt;/script&gt;&lt;b&gt;&amp;&quot;{{SCRIPT}}</title>"), std::string::npos);
  // Exactly the page's own script elements close: the inline error handler, the data, the viewer.
  std::size_t closes = 0;
  for (std::size_t at = 0; (at = html.find("</script>", at)) != std::string::npos; ++at) ++closes;
  EXPECT_EQ(closes, 3u);
  const std::string open = "<script type=\"application/json\" id=\"contacto-data\">";
  const auto a = html.find(open) + open.size();
  const nlohmann::json back = nlohmann::json::parse(html.substr(a, html.find("</script>", a) - a));
  EXPECT_EQ(back, view);
  // The viewer's script is in the page, after the data.
  EXPECT_GT(html.find("contacto's run viewer"), a);
  EXPECT_EQ(html.find("{{"), html.find("{{SCRIPT}}"));  // the only braces left are the scenario name's
}

TEST(ViewerHtml, NewFileIsNeverWrittenOverAnything) {
  TempDir dir("viewer_rule");
  const std::string page = viewerHtml({{"scenario", "x"}});
  const fs::path fresh = dir / "view.html";
  writeViewerAsNewFile(fresh, page);
  EXPECT_EQ(ct::readText(fresh), page);
  EXPECT_THROW(writeViewerAsNewFile(fresh, page + "<!-- again -->"), InputError);  // even its own page
  EXPECT_EQ(ct::readText(fresh), page);

  const fs::path foreign = dir / "foreign.html";
  ct::writeText(foreign, "<!DOCTYPE html><p>somebody's page</p>");
  EXPECT_THROW(writeViewerAsNewFile(foreign, page), InputError);
  EXPECT_EQ(ct::readText(foreign), "<!DOCTYPE html><p>somebody's page</p>");
  fs::create_symlink(foreign, dir / "link.html");
  EXPECT_THROW(writeViewerAsNewFile(dir / "link.html", page), InputError);
  EXPECT_EQ(ct::readText(foreign), "<!DOCTYPE html><p>somebody's page</p>");
  fs::create_directory(dir / "folder.html");
  EXPECT_THROW(writeViewerAsNewFile(dir / "folder.html", page), InputError);
  EXPECT_THROW(writeViewerAsNewFile(dir / "missing" / "view.html", page), InputError);
  // Nothing but the files above: no temporary left behind.
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir.path)) ++entries;
  EXPECT_EQ(entries, 4);
}

TEST(ViewerHtml, OnlyFoldersContactoWroteReceiveThePage) {
  TempDir dir("viewer_folder");
  const std::string page = viewerHtml({{"scenario", "x"}});
  // A folder of the user's with a report.json: refused, untouched.
  const fs::path mine = dir / "mine";
  fs::create_directory(mine);
  ct::writeText(mine / "report.json", "{}");
  EXPECT_THROW(writeViewerIntoOutputFolder(mine, page), InputError);
  EXPECT_FALSE(fs::exists(mine / "view.html"));
  EXPECT_EQ(ct::readText(mine / "report.json"), "{}");
  // A folder contacto wrote: the page is added, the other files kept byte for byte, and the folder
  // stays replaceable (its marker lists the page).
  const fs::path run = dir / "run";
  writeDirectoryAtomically(run, {}, [](const fs::path& d) { ct::writeText(d / "report.json", "{\"status\": \"solved\"}"); });
  writeViewerIntoOutputFolder(run, page);
  EXPECT_EQ(ct::readText(run / "view.html"), page);
  EXPECT_EQ(ct::readText(run / "report.json"), "{\"status\": \"solved\"}");
  writeViewerIntoOutputFolder(run, page + "<!-- again -->");
  EXPECT_EQ(ct::readText(run / "view.html"), page + "<!-- again -->");
  EXPECT_EQ(validateOutputFolder(run), OutputFolderState::PreviousOutput);
  // A file the user dropped into it since: the folder is no longer contacto's alone; refused.
  ct::writeText(run / "notes.txt", "mine");
  EXPECT_THROW(writeViewerIntoOutputFolder(run, page), InputError);
  EXPECT_EQ(ct::readText(run / "notes.txt"), "mine");
}

}  // namespace
