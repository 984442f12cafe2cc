// contacto.Model: the immutable robot model (model/model.hpp) with the kinematics and the
// Newton-Euler wrench d_f (paper eq. 8) at a state. Joint vectors q are the model's independent
// coordinates (Model.joint_names order); poses are world poses (4 x 4 or x, y, z, qw, qx, qy, qz).
#include <memory>

#include "common.hpp"
#include "contacto/model/data.hpp"
#include "contacto/model/dynamics.hpp"
#include "contacto/model/fixed_root.hpp"
#include "contacto/model/kinematics.hpp"
#include "contacto/model/model.hpp"
#include "contacto/model/posture.hpp"
#include "model_handle.hpp"

namespace contacto::python {

namespace {

Eigen::Matrix4d matrix(const Eigen::Isometry3d& T) { return T.matrix(); }

std::size_t linkArgument(const Model& model, const py::handle& link, const std::string& what) {
  if (link.is_none()) return model.urdfRootLinkIndex();
  if (!py::isinstance<py::str>(link)) throw InputError(what + ": expected a link name");
  return model.linkIndex(link.cast<std::string>());
}

}  // namespace

void bindModel(py::module_& m) {
  py::class_<ModelHandle>(m, "Model", "An immutable robot model loaded from a URDF (links joined by fixed joints are merged).")
      .def_static(
          "from_urdf", [](const std::string& path) { return ModelHandle{std::make_shared<const Model>(Model::fromUrdfFile(path))}; },
          py::arg("path"), "Loads a URDF file (InputError naming the file, link or joint on bad input).")
      .def_property_readonly("name", [](const ModelHandle& h) { return h.model->name(); })
      .def_property_readonly("nq", [](const ModelHandle& h) { return h.model->nq(); }, "number of independent joint coordinates")
      .def_property_readonly("mass", [](const ModelHandle& h) { return h.model->totalMass(); }, "total mass [kg]")
      .def_property_readonly("gravity", [](const ModelHandle& h) { return Eigen::Vector3d(h.model->gravity()); },
                             "gravity acceleration in the world frame [m/s^2], (0, 0, -9.81)")
      .def_property_readonly("weight", [](const ModelHandle& h) { return h.model->weight(); },
                             "mass * |gravity| [N] (report.json's weight_n; the dense check's scale)")
      .def_property_readonly("joint_names", [](const ModelHandle& h) { return h.model->jointNames(); },
                             "independent joints, the order of q")
      .def_property_readonly("link_names",
                             [](const ModelHandle& h) {
                               std::vector<std::string> names;
                               for (const LinkInfo& l : h.model->links()) names.push_back(l.name);
                               return names;
                             })
      .def_property_readonly("urdf_root_link", [](const ModelHandle& h) { return h.model->urdfRootLink(); })
      .def_property_readonly("lower_limits", [](const ModelHandle& h) { return Eigen::VectorXd(h.model->lowerLimits()); })
      .def_property_readonly("upper_limits", [](const ModelHandle& h) { return Eigen::VectorXd(h.model->upperLimits()); })
      .def("neutral", [](const ModelHandle& h) { return h.model->neutral(); }, "the all-zero posture")
      .def("load_posture", [](const ModelHandle& h, const std::string& path) { return loadPosture(*h.model, path); },
           py::arg("path"), "q from a posture YAML file (joint: angle), unlisted joints at 0")
      .def(
          "link_pose",
          [](const ModelHandle& h, const std::string& link, const py::object& q, const py::object& base_pose) {
            const Model& model = *h.model;
            return matrix(linkPoseFromBase(model, model.linkIndex(link), poseArgument(base_pose, "base_pose"),
                                           vectorArgument(q, model.nq(), "q")));
          },
          py::arg("link"), py::arg("q"), py::arg("base_pose") = py::none(),
          "World pose (4 x 4) of a link when the URDF root link is at base_pose (default: identity).")
      .def(
          "com",
          [](const ModelHandle& h, const py::object& q, const py::object& base_pose) {
            const Model& model = *h.model;
            const FixedRoot root(model, model.urdfRootLinkIndex(), poseArgument(base_pose, "base_pose"));
            Data<double> data(model);
            forwardKinematics(model, root, data, vectorArgument(q, model.nq(), "q"));
            return Eigen::Vector3d(centerOfMass(model, data));
          },
          py::arg("q"), py::arg("base_pose") = py::none(),
          "Centre of mass in the world [m] when the URDF root link is at base_pose (default: identity).")
      .def(
          "d_f",
          [](const ModelHandle& h, const py::object& q, const py::object& qd, const py::object& qdd, const py::object& root_link,
             const py::object& root_pose) {
            const Model& model = *h.model;
            const FixedRoot root(model, linkArgument(model, root_link, "root_link"), poseArgument(root_pose, "root_pose"));
            Data<double> data(model);
            const Eigen::VectorXd qv = vectorArgument(q, model.nq(), "q"), qdv = vectorArgument(qd, model.nq(), "qd"),
                                  qddv = vectorArgument(qdd, model.nq(), "qdd");
            return Eigen::Matrix<double, 6, 1>(newtonEulerWrench(model, root, data, qv, qdv, qddv));
          },
          py::arg("q"), py::arg("qd"), py::arg("qdd"), py::arg("root_link") = py::none(), py::arg("root_pose") = py::none(),
          "The Newton-Euler wrench d_f = [F; M_O] (paper eq. 8, N and N m, moments about the world origin) that the\n"
          "contact forces must provide, with root_link (default: the URDF root) fixed at root_pose (default: identity)\n"
          "and the joints at q, qd, qdd.")
      .def("__repr__", [](const ModelHandle& h) {
        return "<contacto.Model " + h.model->name() + ": " + std::to_string(h.model->nq()) + " joints, " +
               std::to_string(h.model->totalMass()) + " kg>";
      });
}

}  // namespace contacto::python
