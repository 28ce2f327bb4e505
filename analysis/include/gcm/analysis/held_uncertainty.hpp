#pragma once
// The uncertainty of a held parameter carried into the fit that holds it.
//
// The pressure and alpha_PP laws hold rho_c, and the neighbours law Z_c, at the value of
// the coordination fit; their least-squares intervals are conditional on that value. Each
// free parameter's interval is widened to the union of its conditional intervals with the
// held parameter at the two ends of its own 95 % interval and at its value: the union of
// conditional intervals over a confidence set of the nuisance parameter (Berger & Boos,
// J. Am. Stat. Assoc. 89, 1012 (1994)), which covers with probability at least
// 1 - 0.05 - 0.05 = 0.90, and in practice about 95 % when the held parameter's uncertainty
// dominates (the estimates move monotonically with it). The value, the standard error and
// the covariance stay those of the fit at the held value; only ci95_low, ci95_high and
// ci95_percent (half the interval's width in percent of |value|) change, so the interval
// may be asymmetric about the value.
#include <functional>
#include <string>

#include "gcm/fitting/fit_result.hpp"

namespace gcm::analysis {

/// A held parameter and the interval it is known to.
struct HeldInterval {
  std::string name{};  ///< e.g. "rho_c"
  double low = 0.0;    ///< low <= the held value <= high, finite
  double high = 0.0;
};

/// `central` is the fit with the held parameter at its value; `fit_at(v)` refits with it
/// held at v (called for held.low and held.high). Returns `central` with every free
/// parameter's interval widened as above and the message saying so. A `central` that is not
/// converged, or an empty interval (low == high), comes back unchanged; if a refit at an end
/// does not converge, `central`'s intervals stay conditional and the message says which end
/// failed. Cost: two refits.
fitting::FitResult widen_by_held(fitting::FitResult central, const HeldInterval& held,
                                 const std::function<fitting::FitResult(double)>& fit_at);

}  // namespace gcm::analysis
