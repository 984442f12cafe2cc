// Scenarios, solves, checks and the force parametrization, at the level of the io layer (the CLI's
// `solve` and `check`, without printing): contacto.load_scenario, contacto.solve -> SolveResult,
// SolveResult.write, contacto.check, contacto.ForceParametrization.
//
// A SolveResult holds io::solveScenario's result (the solve sequence of `contacto solve` itself:
// the same function) with its sampled output tables (the numbers of trajectory.csv, forces.csv,
// surface_forces.csv, and torques.csv / com.csv for motion.optimized) and hands them to NumPy as
// views: no copy, the result stays alive as long as an array does. Arrays are declared in one
// table (kResultArrays): adding one is one line there.
#include <pybind11/functional.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>

#include <nlohmann/json.hpp>

#include "common.hpp"
#include "contacto/contact/fed_parametrization.hpp"
#include "contacto/io/check_outputs.hpp"
#include "contacto/io/scenario.hpp"
#include "contacto/io/scenario_problem.hpp"
#include "contacto/io/solve_outputs.hpp"
#include "contacto/io/solve_scenario.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/fixed_root.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/viewer/html_page.hpp"
#include "contacto/viewer/view_data.hpp"
#include "contacto/core/atomic_file.hpp"
#include "contacto/core/output_folder.hpp"
#include "model_handle.hpp"

namespace contacto::python {

namespace fs = std::filesystem;

namespace {

/// nlohmann::json -> Python objects (json.loads of the dump: numbers parse to the same doubles).
py::object toPython(const nlohmann::json& j) {
  // Not a static: a py::object must not outlive the interpreter.
  return py::module_::import("json").attr("loads")(j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
}

struct ScenarioHandle {
  io::Scenario scenario;
  io::ScenarioOverrides overrides;
};

ScenarioHandle loadScenario(const std::string& path, const py::kwargs& overrides) {
  ScenarioHandle h;
  for (const auto& [key, value] : overrides) {
    const std::string k = py::str(key);
    const std::string type = py::str(py::type::of(value).attr("__name__"));
    if (k == "formulation") {
      if (!py::isinstance<py::str>(value)) throw InputError("formulation: expected a formulation name (a str), got a " + type);
      h.overrides.formulation = value.cast<std::string>();
    } else if (k == "mu") {
      // bool is an int in Python: mu=True is a mistake, not 1.
      if (py::isinstance<py::bool_>(value) || (!py::isinstance<py::float_>(value) && !py::isinstance<py::int_>(value)))
        throw InputError("mu: expected a number (a friction coefficient > 0), got a " + type);
      h.overrides.mu = value.cast<double>();
    } else {
      throw InputError("load_scenario: unknown override '" + k + "' (expected formulation, mu: the CLI's --formulation, --mu)");
    }
  }
  h.scenario = io::applyOverrides(io::loadScenario(path), h.overrides);
  return h;
}

/// Everything one solve produced: io::solveScenario's result (the CLI's sequence), owned here.
struct SolveResult {
  std::unique_ptr<io::ScenarioSolve> solve;
};

std::shared_ptr<SolveResult> solve(const ScenarioHandle& h, const std::function<py::object(py::dict)>& progress) {
  auto r = std::make_shared<SolveResult>();
  io::SolveScenarioOptions options;
  if (progress)
    options.progress = [&progress](const IterationInfo& it) {
      py::dict d;
      d["iteration"] = it.iteration;
      d["objective"] = it.objective;
      d["inf_pr"] = it.inf_pr;
      d["inf_du"] = it.inf_du;
      d["round"] = it.round;
      d["restoration"] = it.restoration;
      // Only an explicit False stops (a printing callback returns None).
      return !progress(d).is(py::bool_(false));
    };
  std::optional<py::gil_scoped_release> release;
  if (!progress) release.emplace();  // no Python to call back: other threads may run meanwhile
  r->solve = io::solveScenario(h.scenario, h.overrides, options);
  return r;
}

/// A NumPy view of columns of a column-major table: rows x groups x width, group g's column c at
/// first + g * stride + c; rows x groups when `width` is 0; the single column `first` when
/// `groups` is 0.
py::array tableView(const py::object& owner, const io::CsvTable& table, Eigen::Index first, Eigen::Index groups,
                    Eigen::Index stride, Eigen::Index width) {
  const auto rows = table.values.rows();
  const double* base = table.values.data() + first * rows;
  const auto s = static_cast<py::ssize_t>(sizeof(double));
  py::array a;
  if (groups == 0)
    a = py::array(py::dtype::of<double>(), {rows}, {s}, base, owner);
  else if (width == 0)
    a = py::array(py::dtype::of<double>(), {rows, groups}, {s, s * rows * stride}, base, owner);
  else
    a = py::array(py::dtype::of<double>(), {rows, groups, width}, {s, s * rows * stride, s * rows}, base, owner);
  a.attr("setflags")(py::arg("write") = false);  // a view of the results: read-only
  return a;
}

struct ArraySpec {
  const char* name;
  const char* doc;
  py::array (*make)(const py::object& owner, const io::ScenarioSolve& r);
  bool (*present)(const io::ScenarioSolve& r);  ///< nullptr: every result has it
};

Eigen::Index pointCount(const io::ScenarioSolve& r) { return static_cast<Eigen::Index>(r.tables.points.size()); }
Eigen::Index jointCount(const io::ScenarioSolve& r) { return r.tables.trajectory.values.cols() - 8; }
bool optimized(const io::ScenarioSolve& r) { return r.optimized(); }

// The arrays of a SolveResult, N = number of output times (scenario output.rate), P = contact points.
const ArraySpec kResultArrays[] = {
    {"t", "(N,) output times [s]",
     [](const py::object& o, const io::ScenarioSolve& r) { return tableView(o, r.tables.trajectory, 0, 0, 1, 0); }, nullptr},
    {"base_pose", "(N, 7) world pose of the URDF root link: x, y, z [m], qw, qx, qy, qz",
     [](const py::object& o, const io::ScenarioSolve& r) { return tableView(o, r.tables.trajectory, 1, 7, 1, 0); }, nullptr},
    {"q", "(N, J) every non-fixed URDF joint (mimic included) [rad or m], columns joint_names",
     [](const py::object& o, const io::ScenarioSolve& r) { return tableView(o, r.tables.trajectory, 8, jointCount(r), 1, 0); },
     nullptr},
    {"points", "(N, P, 3) world positions of the contact points [m]",
     [](const py::object& o, const io::ScenarioSolve& r) { return tableView(o, r.tables.forces, 1, pointCount(r), 9, 3); }, nullptr},
    {"forces", "(N, P, 3) force the environment applies on the robot at each point, world [N]",
     [](const py::object& o, const io::ScenarioSolve& r) { return tableView(o, r.tables.forces, 4, pointCount(r), 9, 3); }, nullptr},
    {"normals", "(N, P, 3) unit contact normals pointing into the robot, world",
     [](const py::object& o, const io::ScenarioSolve& r) { return tableView(o, r.tables.forces, 7, pointCount(r), 9, 3); }, nullptr},
    {"surface_forces", "(N, P, 3) the forces in their contact surface frames: t1, t2, n [N]",
     [](const py::object& o, const io::ScenarioSolve& r) { return tableView(o, r.tables.surface_forces, 1, pointCount(r), 3, 3); },
     nullptr},
    {"torques",
     "(N, nq) joint torques of an optimized motion (motion.optimized; None otherwise) [N m or N], columns\n"
     "torque_joint_names (the independent joints), URDF sign convention: torques.csv's",
     [](const py::object& o, const io::ScenarioSolve& r) {
       return tableView(o, *r.torques, 1, r.torques->values.cols() - 1, 1, 0);
     },
     optimized},
    {"com", "(N, 3) whole-body centre of mass of an optimized motion, world [m] (motion.optimized; None otherwise): com.csv's",
     [](const py::object& o, const io::ScenarioSolve& r) { return tableView(o, *r.com, 1, 3, 1, 0); }, optimized},
};

/// plot_forces.py and plot_trajectory.py (the source tree's: the module is used from the build tree).
fs::path scriptsDir() {
  if (const char* d = std::getenv("CONTACTO_SCRIPTS_DIR"); d && *d) return fs::path(d);
  return (fs::path(CONTACTO_SOURCE_DATA_DIR) / ".." / "scripts").lexically_normal();
}

py::dict checkToPython(const io::OutputCheck& c) {
  py::dict d;
  d["status"] = c.status;
  d["agrees"] = c.agrees;
  d["valid"] = c.valid;
  d["passed"] = c.agrees && c.valid;
  d["problems"] = c.problems;
  d["csv_samples"] = c.csv_samples;
  d["dense_samples"] = c.dense_samples;
  py::list rows;
  for (const io::CheckRow& row : c.rows) {
    py::dict rd;
    rd["quantity"] = row.quantity;
    rd["reported"] = row.reported;
    rd["recomputed"] = row.recomputed;
    rd["from_csv"] = row.from_csv;
    rd["limit"] = row.limit;
    rd["verdict"] = row.verdict;
    rd["ok"] = row.ok;
    rows.append(rd);
  }
  d["rows"] = rows;
  d["table"] = io::formatCheckTable(c);
  return d;
}

/// Y and Z(q) of eq. (11) for a scenario's contacts and fixed root (at the reference posture, as
/// `solve` places it), without generating its motion.
struct ForceParametrizationHandle {
  std::shared_ptr<const Model> model;
  std::string root_link;
  Eigen::Isometry3d root_pose = Eigen::Isometry3d::Identity();
  std::vector<std::string> point_names;        // parametrization order: root surface first
  std::vector<LinkPoint> moving_points;        // the other surfaces' points
  std::optional<FedParametrization> fed;
  Eigen::VectorXd reference_posture;

  explicit ForceParametrizationHandle(const io::Scenario& scenario) {
    io::ScenarioSetup setup = io::buildScenarioSetup(scenario);
    model = setup.model;
    reference_posture = setup.reference_posture;
    const ContactSet& contacts = setup.contacts;
    const ContactSurface& root = contacts.root();
    root_link = root.link;
    root_pose = linkPoseFromBase(*model, model->linkIndex(root_link), scenario.robot.base_pose, reference_posture);
    for (Eigen::Index s : contacts.order()) {
      const ContactSurface& surface = contacts.surface(s);
      for (Eigen::Index k = 0; k < surface.pointCount(); ++k) {
        point_names.push_back(surface.name + "." + std::to_string(k));
        if (s != contacts.rootIndex()) moving_points.push_back(model->linkPoint(surface.link, surface.points.col(k)));
      }
    }
    fed.emplace(contacts.rootPointsWorld(root_pose), static_cast<Eigen::Index>(moving_points.size()));
  }

  Eigen::Matrix3Xd movingPositions(const Eigen::VectorXd& q) const {
    const FixedRoot root(*model, root_link, root_pose);
    Data<double> data(*model);
    forwardKinematics(*model, root, data, q);
    Eigen::Matrix3Xd p(3, static_cast<Eigen::Index>(moving_points.size()));
    for (std::size_t k = 0; k < moving_points.size(); ++k)
      p.col(static_cast<Eigen::Index>(k)) = pointPosition(*model, data, moving_points[k]);
    return p;
  }
};

}  // namespace

void bindRuns(py::module_& m) {
  py::class_<ScenarioHandle>(m, "Scenario", "A validated scenario (YAML, docs/scenarios.md) with the overrides applied.")
      .def_property_readonly("name", [](const ScenarioHandle& h) { return h.scenario.name; })
      .def_property_readonly("description", [](const ScenarioHandle& h) { return h.scenario.description; })
      .def_property_readonly("path", [](const ScenarioHandle& h) { return h.scenario.path.string(); })
      .def_property_readonly("urdf", [](const ScenarioHandle& h) { return h.scenario.robot.urdf.string(); })
      .def_property_readonly("formulation", [](const ScenarioHandle& h) { return h.scenario.constraints.formulation; })
      .def_property_readonly("output_rate", [](const ScenarioHandle& h) { return h.scenario.output.rate; })
      .def_property_readonly("overrides",
                             [](const ScenarioHandle& h) {
                               py::dict d;
                               if (h.overrides.formulation) d["formulation"] = *h.overrides.formulation;
                               if (h.overrides.mu) d["mu"] = *h.overrides.mu;
                               return d;
                             })
      .def("model", [](const ScenarioHandle& h) {
        return ModelHandle{std::make_shared<const Model>(Model::fromUrdfFile(h.scenario.robot.urdf.string()))};
      }, "The scenario's robot model.")
      .def("__repr__", [](const ScenarioHandle& h) { return "<contacto.Scenario " + h.scenario.name + ">"; });

  m.def("load_scenario", &loadScenario, py::arg("path"),
        "Loads and validates a scenario file; keyword overrides as the CLI's: formulation=..., mu=...\n"
        "(InputError naming the file, the field and the line on bad input).");

  auto result = py::class_<SolveResult, std::shared_ptr<SolveResult>>(
      m, "SolveResult", "What `contacto solve` computes, in memory: status, report, and the output tables as NumPy views.");
  result.def_property_readonly("status", [](const SolveResult& r) { return std::string(nlp::toString(r.solve->result->solver.status)); })
      .def_property_readonly("solved", [](const SolveResult& r) { return r.solve->solved(); },
                             "True only for solved and solved_to_acceptable_level")
      .def_property_readonly("message", [](const SolveResult& r) { return r.solve->result->solver.message; })
      .def_property_readonly("report", [](const SolveResult& r) { return toPython(r.solve->report); },
                             "report.json's content (without `figures` and `view`, which only a written folder has)")
      .def_property_readonly("dense_check", [](const SolveResult& r) { return toPython(r.solve->report.at("dense_check")); },
                             "report.json's dense_check (with the trajectory's entries for motion.optimized)")
      .def_property_readonly("dense_check_passed", [](const SolveResult& r) { return r.solve->denseCheckPassed(); },
                             "the force layer's dense check (friction, Newton-Euler) passed")
      .def_property_readonly("optimized", [](const SolveResult& r) { return r.solve->optimized(); },
                             "True for a motion.optimized scenario (trajectory optimization)")
      .def_property_readonly("optimized_duration",
                             [](const SolveResult& r) -> std::optional<double> {
                               if (!r.solve->optimized()) return std::nullopt;
                               return r.solve->trajectory->trajectory.duration;
                             },
                             "the optimized motion's duration [s] (report motion.optimized_duration_s; None for a given motion)")
      .def_property_readonly("trajectory_check_passed",
                             [](const SolveResult& r) -> std::optional<bool> {
                               if (!r.solve->optimized()) return std::nullopt;
                               return r.solve->trajectory->check_passed;
                             },
                             "the dense trajectory check (limits, drift, CoM goal; report dense_check.trajectory_passed)")
      .def_property_readonly("timings",
                             [](const SolveResult& r) {
                               const io::SolveTimings& t = r.solve->timings;
                               py::dict d;
                               d["problem_s"] = t.problem_s;
                               d["solve_s"] = t.solve_s;
                               d["check_s"] = t.check_s;
                               d["certify_s"] = t.certify_s;
                               d["tables_s"] = t.tables_s;
                               d["total_s"] = t.total_s;
                               return d;
                             },
                             "wall times of the phases [s]: problem_s (given motion built), solve_s, check_s, certify_s,\n"
                             "tables_s (output tables and report), total_s")
      .def_property_readonly("joint_names",
                             [](const SolveResult& r) {
                               const io::CsvTable& t = r.solve->tables.trajectory;
                               return std::vector<std::string>(t.columns.begin() + 8, t.columns.end());
                             },
                             "columns of q: every non-fixed URDF joint (mimic included)")
      .def_property_readonly("torque_joint_names",
                             [](const SolveResult& r) -> std::optional<std::vector<std::string>> {
                               if (!r.solve->torques) return std::nullopt;
                               const io::CsvTable& t = *r.solve->torques;
                               return std::vector<std::string>(t.columns.begin() + 1, t.columns.end());
                             },
                             "columns of torques (the model's independent joints; None for a given motion)")
      .def_property_readonly("point_names",
                             [](const SolveResult& r) {
                               std::vector<std::string> names;
                               for (const auto& [c, i] : r.solve->tables.points) names.push_back(c + "." + std::to_string(i));
                               return names;
                             })
      .def_property_readonly("array_names",
                             [](const SolveResult& r) {
                               std::vector<std::string> names;
                               for (const ArraySpec& a : kResultArrays)
                                 if (!a.present || a.present(*r.solve)) names.emplace_back(a.name);
                               return names;
                             },
                             "the arrays this result has (torques and com only for motion.optimized)")
      .def(
          "write",
          [](const SolveResult& r, const std::string& out, std::optional<bool> figures, bool view) {
            io::ExtraOutputs extra;
            if (view)
              extra = [](const fs::path& tmp, nlohmann::json& report) {
                const std::string html = viewer::viewerHtml(viewer::viewJson(viewer::loadViewData(tmp)));
                writeFileAtomically(tmp / "view.html", [&](std::ostream& o) { o << html; });
                report["view"] = {{"made", true}, {"file", "view.html"}, {"note", ""}};
              };
            validateOutputFolder(out, {"out", {r.solve->scenario.path.parent_path()}});
            const io::ScenarioOutputsWritten w = io::writeScenarioOutputs(out, *r.solve, scriptsDir(), figures, extra);
            std::vector<std::string> files = w.figures.files;
            files.insert(files.end(), w.trajectory_figures.files.begin(), w.trajectory_figures.files.end());
            std::string note = w.figures.note;
            if (r.solve->optimized() && !w.trajectory_figures.made && w.trajectory_figures.note != note)
              note += (note.empty() ? "" : "; ") + w.trajectory_figures.note;
            py::dict d;
            d["figures_made"] = w.figures.made && (!r.solve->optimized() || w.trajectory_figures.made);
            d["figures"] = files;
            d["note"] = note;
            return d;
          },
          py::arg("out"), py::arg("figures") = py::none(), py::arg("view") = false,
          "Writes the output folder `contacto solve` writes (same rules: a new or empty folder, or one contacto\n"
          "wrote; torques.csv and com.csv for motion.optimized). figures: draw the figures (default: the scenario's\n"
          "output.figures); view: also view.html.");
  for (const ArraySpec& spec : kResultArrays)
    result.def_property_readonly(
        spec.name,
        [spec](const py::object& self) -> py::object {
          const io::ScenarioSolve& r = *self.cast<const SolveResult&>().solve;
          if (spec.present && !spec.present(r)) return py::none();
          return spec.make(self, r);
        },
        spec.doc);
  result.def("__repr__", [](const SolveResult& r) {
    return "<contacto.SolveResult " + r.solve->scenario.name + ": " + std::string(nlp::toString(r.solve->result->solver.status)) + ">";
  });

  m.def("solve", &solve, py::arg("scenario"), py::arg("progress") = nullptr,
        "Solves the scenario as `contacto solve` does, without writing: its motion (given, or optimized with the\n"
        "forces for motion.optimized), the contact forces, the dense check, the certificate if asked.\n"
        "progress(dict) is called once per IPOPT iteration (iteration, objective, inf_pr, inf_du, round,\n"
        "restoration); returning False stops the solve (status user_stop). An unsolved run is returned, not\n"
        "raised: look at .status.");

  m.def("check", [](const std::string& dir) { return checkToPython(io::checkOutputDirectory(dir)); }, py::arg("out_dir"),
        "`contacto check`: recomputes an output folder from its files; a dict with passed, agrees, valid,\n"
        "problems, rows and the printed table.");

  py::class_<ForceParametrizationHandle>(m, "ForceParametrization",
                                         "f = Y d_f + Z(q) f~ (paper eq. 11) for a scenario's contacts, with its root surface fixed\n"
                                         "where `solve` fixes it (at the reference posture).")
      .def(py::init([](const ScenarioHandle& h) { return ForceParametrizationHandle(h.scenario); }), py::arg("scenario"))
      .def_property_readonly("point_names", [](const ForceParametrizationHandle& p) { return p.point_names; },
                             "parametrization order (the root surface's points first): rows of Y and Z are 3 per point")
      .def_property_readonly("root_link", [](const ForceParametrizationHandle& p) { return p.root_link; })
      .def_property_readonly("root_pose", [](const ForceParametrizationHandle& p) { return Eigen::Matrix4d(p.root_pose.matrix()); })
      .def_property_readonly("reference_posture", [](const ForceParametrizationHandle& p) { return p.reference_posture; })
      .def_property_readonly("model", [](const ForceParametrizationHandle& p) { return ModelHandle{p.model}; })
      .def_property_readonly("Y", [](const ForceParametrizationHandle& p) { return p.fed->Y(); }, "(3k, 6), constant")
      .def(
          "Z",
          [](const ForceParametrizationHandle& p, const py::object& q) {
            const Eigen::Matrix3Xd moving = p.movingPositions(vectorArgument(q, p.model->nq(), "q"));
            Eigen::MatrixXd Z(p.fed->forceDimension(), p.fed->reducedDimension());
            p.fed->nullSpaceMatrix(moving, Z);
            return Z;
          },
          py::arg("q"), "(3k, 3k - 6) at the posture q (the model's joint order)")
      .def(
          "points",
          [](const ForceParametrizationHandle& p, const py::object& q) {
            const Eigen::Matrix3Xd moving = p.movingPositions(vectorArgument(q, p.model->nq(), "q"));
            Eigen::MatrixXd all(3, p.fed->pointCount());
            all << p.fed->rootPoints(), moving;
            return Eigen::MatrixXd(all.transpose());
          },
          py::arg("q"), "(k, 3) world positions of the points at q, parametrization order");
}

}  // namespace contacto::python
