"""The statements of ``legval claims static`` in English, beside the Russian quotes of
Bolotnik & Kumakshev (1997) that :mod:`legval.experiments.leg.claims` checks (keyed by the
claim's paper reference). Square brackets mark what the translation adds to the quote."""

from __future__ import annotations

ENGLISH: dict[str, str] = {
    "§1 equilibrium (1.15)–(1.19)": "The system of equations (1.15), (1.16) (or (1.17)) with the "
                                    "inequalities (1.18) and (1.19) is the complete set of conditions of "
                                    "equilibrium of the two-link leg [checked: is the equilibrium at the "
                                    "optimum of Problem 2.1 stable against a slip of the foot?].",
    "§3 1°": "For every 0 < x ≤ x* the force F* is finite, whatever the friction coefficient and "
             "the distance h.",
    "§3 2°": "If μh < x*, F* is finite also for every −x* ≤ x < 0.",
    "§3 3°": "If μh ≥ x*, F* tends to infinity as x → −x* + 0, for any M1⁰ and M2⁰.",
    "§3 3° (3.22)": "As x → −x* + 0 with μh ≥ x*: F* = x*/(2 l1 l2 (x* − |x|)) (M1⁰ l2/(l1+l2) + M2⁰) "
                    "+ O(1/√(x* − |x|)), with M1 = −M1⁰, M2 = M2⁰.",
    "§3 4°": "If M1⁰ l2 ≤ M2⁰ (l1 + l2), then at x = x*, and at x = −x* when μh < x*, F* reaches the "
             "upper bound (3.12).",
    "§4.1 F*(x*)": "At x = x*, F*(x*) < M1⁰μ/(x* + μh) [γ = 1, κ < 1].",
    "§4.1 x1": "Starting from x*, F*(x) increases monotonically as x decreases, and at some x1 ≥ 0 "
               "reaches the upper bound (3.12).",
    "§4.1 x1, x2 vs M2⁰": "For any h, μ, l2, x1 increases and x2 decreases as M2⁰ grows; as "
                          "M2⁰ → M1⁰ l2/(l1+l2), x1 → x*.",
    "§4.1 x < −μh": "For M2⁰ < M1⁰ l2/(l1+l2) the curve F*(x) does not touch the bound (3.12) in the "
                    "region x < −μh.",
    "§4.1 F*(−x*) limit": "If μh < x*, F*(−x*) → M1⁰μ/|μh − x*| as M2⁰ → M1⁰ l2/(l1+l2).",
    "§4.1 extrema": "For \"small\" μ and h, F* first increases [as x decreases], passes a local "
                    "maximum, decreases, passes a minimum and increases again. As h and μ grow the "
                    "maximum moves left and the minimum value rises; the two merge, and beyond these "
                    "critical μ and/or h, F* increases monotonically as x decreases over the whole "
                    "region.",
    "§4.1 x̃": "There is a point x̃ (depending on h, μ and M2⁰) left of which F*(x, l2) decreases "
              "monotonically as l2 grows.",
    "§4.1 Fig. 2 l2": "F*(x, l2) increases monotonically in l2 for every x in ∩[x1, x*] (see e.g. "
                      "Fig. 2) [checked on the Fig. 2 family l2 = 0.15 … 0.22 m].",
    "§4.1 l2 on [x1, x*]": "For some h and μ, F*(x, l2) increases monotonically in l2 for every x in "
                           "∩[x1, x*]; for other h and μ the dependence on l2 changes with x "
                           "[existence of both, on the Fig. 3 panels].",
    "§4.2 F*(x*)": "In case 4.2, F*(x*) = M1⁰μ/(μh + x_*) [read x* for x_*: an OCR slip; x_* of "
                   "(3.14) does not exist under (4.3)].",
    "§4.2 x3": "If μh < x*, F*(−x*) = M1⁰μ/(x* − μh); as x grows from −x*, F*(x) follows the bound "
               "(3.12) up to a point x = x3(l2) < −μh and then leaves it.",
    "§4.2 x3 vs l2": "x3(l2) increases as l2 decreases.",
    "§4.2 x2, x3 vs M2⁰": "As M2⁰ grows, x2(l2) moves left, reaching x = 0 at some M2⁰, and x3(l2) "
                          "moves right; for large enough M2⁰, F*(x) = M1⁰μ/(μh + x) for all x ≥ 0.",
    "§4.2 sensitivity vs h": "For γ = 1, as h grows (μ and M2⁰ fixed) the sensitivity of F*(x, l2) to "
                             "the length l2 increases [sensitivity: median and mean over x of the "
                             "relative l2-spread (max − min)/min of F*].",
    "§4.3 asymptote": "If μh > x_*, the curve F*(x) has the vertical asymptote x = −x_* [γ = −1].",
    "§4.3 below bound": "For μh > x_* [read x*] the curves F*(x) lie everywhere below the bound (3.12).",
    "§4.3 weak in x": "F*(x) depends rather weakly on x for x > 0 [γ = −1, κ < 1; checked as: the "
                      "relative variation (max − min)/max of F* over (0, x*) is smaller than that of "
                      "the bound (3.12) and of F* for γ = +1].",
    "§4.3 l2 if μh > x*": "If μh > x_* [read x*], F*(x, l2) decreases monotonically as l2 grows, at "
                          "every admissible x.",
    "§4.3 x⁽¹⁾, x⁽²⁾": "If μh < x*, the point (−x*, F*(−x*)) lies below (3.12). As x grows, F*(x) "
                       "increases monotonically and reaches (3.12) at x = x⁽¹⁾; it coincides with "
                       "(3.12) on x⁽¹⁾ ≤ x ≤ x⁽²⁾ < −μh, has its maximum at x = x⁽²⁾ and decreases "
                       "monotonically on x⁽²⁾ < x < −μh.",
    "§4.3 x⁽¹⁾, x⁽²⁾ vs M2⁰, l2": "As M2⁰ grows, x⁽¹⁾ moves left and x⁽²⁾ moves right; as l2 grows, "
                                  "both x⁽¹⁾ and x⁽²⁾ move left.",
    "§4.4 x⁽³⁾, x⁽²⁾": "F*(x*) reaches (3.12). If μh < x*, (−x*, F*(−x*)) lies on (3.12). There is an "
                       "x⁽³⁾ such that F* lies on (3.12) for x ∈ [x⁽³⁾, x*], and, if x* > μh, also "
                       "for x ∈ [−x*, x⁽²⁾].",
    "§4.4 vs M2⁰": "As M2⁰ grows, x⁽³⁾ moves left down to x⁽³⁾ = 0 and x⁽²⁾ moves right, for any "
                   "h, μ, l2.",
    "§5 κ ≥ 1 ⇒ l2": "If κ ≥ 1, then at every foot position the largest force the leg develops does not "
                     "increase as the second link gets longer.",
    "§5 max γ = −1": "The largest force (over all admissible foot positions) is greater when the knee is "
                     "bent against the direction of motion (γ = −1).",
    "§5 intervals γ": "The interval of foot positions where the force is greater for γ = −1 than for "
                      "γ = 1 is shorter than the interval where the opposite holds.",
    "§5 x > 0 ⇒ γ = +1": "If the foot is placed forward [x > 0], the greater force is reached with "
                         "γ = 1.",
    "§5 finiteness": "If the leg is not straight, the force is finite. If the leg is straight with the "
                     "foot at its farthest forward, the force is finite too. Straight with the foot "
                     "backward, the force is finite if μh < √((l1+l2)² − h²) and tends to infinity "
                     "otherwise.",
}
