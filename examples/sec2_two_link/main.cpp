// Sec. II of the paper on a planar two-link arm (unit links, absolute angles q1, q2) whose end
// effector must stay on the line x = 1, i.e. h = cos q1 + cos q2 - 1 = 0 over the motion. The arm
// starts at q1 = -0.5 and is asked to raise its end effector by 0.3 m in T = 1 s. Prints what the
// optimizer finds when h = 0 is held over the intervals with both joints cubic B-splines, when q2
// is eliminated, and with the eps band (through each constraint formulation); then a sweep of eps.
//
// Usage: example_sec2_two_link [intervals]   (default 5)
#include <cstdio>
#include <cstdlib>
#include <string>

#include "contacto/nlp/solver_status.hpp"
#include "contacto/study/two_link_arm.hpp"

using contacto::ConstraintFormulation;
using contacto::study::TwoLinkResult;
using contacto::study::TwoLinkSettings;
using contacto::study::TwoLinkVariant;

namespace {

void print(const std::string& label, const TwoLinkResult& r) {
  std::printf("%-44s %-16s %4d it  rise %+.4f of %+.3f  max|q-q(0)| %.2e rad  max|h| %.2e m\n", label.c_str(),
              std::string(contacto::nlp::toString(r.status)).c_str(), r.iterations, r.y_end - r.y_start,
              r.y_target - r.y_start, r.max_excursion, r.max_abs_h);
}

std::string name(ConstraintFormulation k) { return contacto::toString(k); }

}  // namespace

int main(int argc, char** argv) {
  TwoLinkSettings s;
  if (argc > 1) s.intervals = std::atoi(argv[1]);
  std::printf("Sec. II: two-link arm on x = 1, %d intervals of %.3f s, cubic B-splines, Taylor order 5\n",
              s.intervals, s.duration / s.intervals);
  std::printf("(rise = y(T) - y(0) reached, of the one asked; max|h| checked densely at %d instants)\n\n",
              s.dense_samples);

  std::printf("1. equality held over every interval, both joints B-splines\n");
  s.variant = TwoLinkVariant::BothJointsTaylorEquality;
  const TwoLinkResult eq = solveTwoLinkArm(s);
  print("   Taylor coefficients of h = 0 (" + std::to_string(eq.equalities) + " eq, " +
            std::to_string(eq.variables) + " unknowns)",
        eq);
  s.variant = TwoLinkVariant::BothJointsBand;
  s.formulation = ConstraintFormulation::Hull;
  s.band = 0.0;
  print("   Bernstein coefficients of h = 0 (hull, eps 0)", solveTwoLinkArm(s));

  std::printf("2. q2 = acos(1 - cos q1) eliminated, |q1| <= pi/2 held continuously\n");
  s.variant = TwoLinkVariant::Eliminated;
  s.formulation = ConstraintFormulation::ContinuousMin;
  print("   q1 B-spline, bound by continuous-min", solveTwoLinkArm(s));

  std::printf("3. band -1e-4 <= h <= 1e-4, both joints B-splines\n");
  s.variant = TwoLinkVariant::BothJointsBand;
  s.band = 1e-4;
  for (ConstraintFormulation k : {ConstraintFormulation::ContinuousMin, ConstraintFormulation::ContinuousCritical,
                            ConstraintFormulation::Hull, ConstraintFormulation::Sampled}) {
    s.formulation = k;
    print("   band by " + name(k) + (k == ConstraintFormulation::Sampled ? " (3 points)" : ""), solveTwoLinkArm(s));
  }

  std::printf("\n4. band width sweep (hull formulation): how far the end effector can rise\n");
  s.formulation = ConstraintFormulation::Hull;
  for (double eps : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 0.0}) {
    s.band = eps;
    char l[64];
    std::snprintf(l, sizeof l, "   eps = %.0e", eps);
    print(l, solveTwoLinkArm(s));
  }
  return 0;
}
