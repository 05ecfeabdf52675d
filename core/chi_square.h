// The chi-square distribution's tail, once for the toolkit: the p-value of a
// chi-square statistic (handeye verify's tests) and the threshold of a test
// at a given false-alarm rate (the camera-or-robot choice, a held value's
// check).
#ifndef HANDEYE_CORE_CHI_SQUARE_H_
#define HANDEYE_CORE_CHI_SQUARE_H_

namespace handeye {

// P(chi2(dof) >= x) = Q(dof / 2, x / 2), the regularised upper incomplete
// gamma function (series below a + 1, Lentz's continued fraction above;
// Numerical Recipes 6.2). 1 for x <= 0; dof > 0. Relative accuracy ~1e-14
// down to the smallest double.
double ChiSquareSurvival(double x, double dof);

// The x with P(chi2(dof) >= x) = alpha, 0 < alpha < 1, dof > 0: the
// threshold of a test with false-alarm rate alpha (bisection of
// ChiSquareSurvival, to 1e-12 relative).
double ChiSquareUpperQuantile(double alpha, double dof);

}  // namespace handeye

#endif  // HANDEYE_CORE_CHI_SQUARE_H_
