// `contacto view DIR [--out FILE] [--frame-rate HZ]`: writes one self-contained HTML page showing
// a `contacto solve` output in 3D (the robot, contact forces, friction cones, CoM and support
// polygon, a time slider, play / pause, the cone-ratio plot). Default: DIR/view.html, added to the
// run's output folder (rewritten atomically); --out FILE: a new file. Exit codes: 0 written, 2 bad
// input (missing / malformed files, a DIR that contacto did not write, an --out that exists).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "command.hpp"
#include "contacto/core/error.hpp"
#include "contacto/core/output_folder.hpp"
#include "contacto/viewer/html_page.hpp"
#include "contacto/viewer/view_data.hpp"

namespace contacto::cli {
namespace {

namespace fs = std::filesystem;

struct ViewCommandOptions {
  std::string dir, out;
  double frame_rate = viewer::ViewOptions{}.frame_rate;
};

int runView(const ViewCommandOptions& o) {
  // The destination is checked before any work (README, "Output folders"): the run's own folder
  // (a contacto output, rewritten with the page added) or a new file.
  if (o.out.empty()) {
    // The page joins the run's folder only if that folder is contacto's (it is rewritten whole).
    OutputFolderRules rules;
    rules.option = "DIR";
    std::string why;
    try {
      if (validateOutputFolder(o.dir, rules) != OutputFolderState::PreviousOutput) why = "it is missing or empty";
    } catch (const InputError& e) {
      why = e.what();
    }
    if (!why.empty())
      throw InputError(displayPath(o.dir) + ": cannot add view.html to it (" + why +
                       "); write the page to a new file with --out FILE");
  } else {
    validateNewOutputFile(o.out, "--out");
  }
  const viewer::ViewData view = viewer::loadViewData(o.dir, {o.frame_rate});
  const std::string html = viewer::viewerHtml(viewer::viewJson(view));
  const fs::path out = o.out.empty() ? fs::path(o.dir) / "view.html" : fs::path(o.out);
  if (o.out.empty())
    viewer::writeViewerIntoOutputFolder(o.dir, html);
  else
    viewer::writeViewerAsNewFile(out, html);
  std::printf("view          %s (%.0f kB, %zu frames over %.3f s, %zu contact points)\n", out.string().c_str(),
              static_cast<double>(html.size()) / 1024.0, view.frame_times.size(), view.duration_s, view.points.size());
  if (!view.geometry.mesh_links.empty())
    std::printf("note          %zu links have mesh visuals, drawn as solids (meshes are not loaded)\n",
                view.geometry.mesh_links.size());
  return kExitSolved;
}

const CommandRegistrar registrar{Command{
    "view", "Write a self-contained HTML page showing a `contacto solve` output in 3D",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<ViewCommandOptions>();
      sub.add_option("dir", o->dir, "Output directory written by `contacto solve`")->required();
      sub.add_option("--out,-o", o->out,
                     "New HTML file to write (never overwritten; default: DIR/view.html, added to the run's folder)");
      sub.add_option("--frame-rate", o->frame_rate, "Frames per second of motion embedded in the page (> 0)")
          ->capture_default_str();
      return [o] { return runView(*o); };
    }}};

}  // namespace
}  // namespace contacto::cli
