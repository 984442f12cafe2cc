// Sec. II of the paper on a planar two-link arm (unit links, absolute angles q1, q2) whose end
// effector must stay on the line x = 1, i.e. h = cos q1 + cos q2 - 1 = 0 over the motion. The arm
// starts at rest at q1 = -0.5 and is asked to raise its end effector by 0.3 m in T = 1 s.
// Prints what the optimizer finds when h = 0 is held over the intervals with both joints as
// cubic B-splines, when q2 is eliminated, and with the eps band; then the band-width sweep.
//
// Usage: example_sec2_two_link [intervals]   (default 5)
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "contacto/nlp/solver_status.hpp"
#include "contacto/study/two_link_arm.hpp"

using contacto::study::TwoLinkResult;
using contacto::study::TwoLinkSettings;
using contacto::study::TwoLinkVariant;

namespace {

void print(const char* label, const TwoLinkResult& r) {
  std::printf("%-34s %-22s %4d it  y(T)-y(0) = %+.5f (asked %+.3f)  max|q-q(0)| = %.2e rad  max|h| = %.2e\n",
              label, std::string(contacto::nlp::toString(r.status)).c_str(), r.iterations, r.y_end - r.y_start,
              r.y_target - r.y_start, r.max_excursion, r.max_abs_h);
}

}  // namespace

int main(int argc, char** argv) {
  TwoLinkSettings s;
  if (argc > 1) s.intervals = std::atoi(argv[1]);
  std::printf("two-link arm on x = 1: %d intervals of %.3f s, cubic B-splines, Taylor order 5\n\n", s.intervals,
              s.duration / s.intervals);

  s.variant = TwoLinkVariant::BothJointsTaylorEquality;
  const TwoLinkResult eq = solveTwoLinkArm(s);
  char label[96];
  std::snprintf(label, sizeof label, "h Taylor coefs = 0 (%d eq / %d var)", eq.equalities, eq.variables);
  print(label, eq);

  s.variant = TwoLinkVariant::BothJointsBand;
  s.band = 0.0;
  print("|h| <= 0 held continuously", solveTwoLinkArm(s));

  s.variant = TwoLinkVariant::Eliminated;
  print("q2 = acos(1 - cos q1), |q1|<=pi/2", solveTwoLinkArm(s));

  s.variant = TwoLinkVariant::BothJointsBand;
  s.band = 1e-4;
  print("|h| <= 1e-4 held continuously", solveTwoLinkArm(s));

  std::printf("\nband sweep (both joints B-splines): reachable rise vs eps\n");
  for (double eps : {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8, 1e-9, 1e-10}) {
    s.band = eps;
    char l[64];
    std::snprintf(l, sizeof l, "eps = %.0e", eps);
    print(l, solveTwoLinkArm(s));
  }
  return 0;
}
