#pragma once
/// \file
/// The tracking fields of `motion.optimized` (docs/scenarios.md): the reference motion of the cost
/// w_ref int |q - q_ref|^2 (`reference`, `weights.reference`) and the pose goals
/// (`goals.poses`), from YAML to the trajectory layer's TrackingSettings (trajectory/tracking.hpp).
#include <vector>

#include <Eigen/Core>

#include "contacto/io/scenario.hpp"
#include "contacto/io/yaml_field.hpp"
#include "contacto/model/fixed_root.hpp"
#include "contacto/model/model.hpp"
#include "contacto/trajectory/tracking.hpp"

namespace contacto::io {

/// goals.poses: a list of {link, point, time, position | offset, orientation, position_tolerance,
/// orientation_tolerance}; InputError naming the item and field.
std::vector<PoseGoalParams> readPoseGoals(const YamlField& poses, double duration);

/// weights.reference > 0 needs a reference, and a reference needs weights.reference > 0
/// (InputError naming both fields).
void checkReferenceWeight(const YamlField& optimized, const OptimizedMotionParams& params);

/// The tracking settings of a motion.optimized scenario: the reference motion built (a generated
/// or CSV motion, as `motion.generated` / `motion.csv` would give it; same root and duration
/// required) and brought to normalized time; the pose goals' links checked and their targets in
/// the world (an offset is added to the point's position in the posture q0). InputError naming the
/// scenario file and field.
TrackingSettings trackingSettings(const Scenario& scenario, const Model& model, const FixedRoot& root,
                                  const Eigen::VectorXd& q0);

/// The pose goals alone (trackingSettings' part; `contacto check` recomputes them).
std::vector<PoseGoal> poseGoals(const Scenario& scenario, const Model& model, const FixedRoot& root,
                                const Eigen::VectorXd& q0);

}  // namespace contacto::io
