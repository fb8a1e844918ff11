//! Transforms: Möbius round trips, q₁₂ = q₁·q₂, belief functions against
//! their definitions, Bel ≤ BetP ≤ Pl, conditioning, pignistic decisions.

mod common;

use cogrid_dst_core::rules::{self, COMBINATION_TOLERANCE};
use cogrid_dst_core::{
    condition, condition_unnormalised, decision, mobius, pignistic, transforms, FocalSet, Mass,
};
use common::*;
use proptest::prelude::*;

proptest! {
    #![proptest_config(config())]

    #[test]
    fn mobius_round_trips(m in mass()) {
        let q = transforms::commonality_function(&m);
        prop_assert!(max_diff_arr(&mobius::superset_mobius(&q), m.as_array()) <= 1e-6);
        let b = transforms::implicability_function(&m);
        prop_assert!(max_diff_arr(&mobius::subset_mobius(&b), m.as_array()) <= 1e-6);
    }

    #[test]
    fn functions_match_definitions(m in mass()) {
        let (bel, pl) = (transforms::belief_function(&m), transforms::plausibility_function(&m));
        let (q, b) = (transforms::commonality_function(&m), transforms::implicability_function(&m));
        for a in FocalSet::subsets() {
            let (mut tb, mut tp, mut tq, mut ti) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
            for c in FocalSet::subsets() {
                let v = m.get(c) as f64;
                if !c.is_empty() && c.is_subset_of(a) { tb += v; }
                if c.intersects(a) { tp += v; }
                if a.is_subset_of(c) { tq += v; }
                if c.is_subset_of(a) { ti += v; }
            }
            let i = a.index();
            prop_assert!((bel[i] as f64 - tb).abs() <= 1e-6);
            prop_assert!((pl[i] as f64 - tp).abs() <= 1e-6);
            prop_assert!((q[i] as f64 - tq).abs() <= 1e-6);
            prop_assert!((b[i] as f64 - ti).abs() <= 1e-6);
            prop_assert!((m.belief(a) as f64 - tb).abs() <= 1e-6);
            prop_assert!((m.plausibility(a) as f64 - tp).abs() <= 1e-6);
            prop_assert!((m.commonality(a) as f64 - tq).abs() <= 1e-6);
            prop_assert!((m.implicability(a) as f64 - ti).abs() <= 1e-6);
            prop_assert_eq!(m.belief(a), decision::belief(&m, a));
        }
    }

    #[test]
    fn commonalities_multiply(a in mass(), b in mass()) {
        let q = transforms::commonality_function(&rules::conjunctive(&a, &b));
        let (qa, qb) = (transforms::commonality_function(&a), transforms::commonality_function(&b));
        for i in 0..16 {
            prop_assert!((q[i] - qa[i] * qb[i]).abs() <= 4.0 * COMBINATION_TOLERANCE);
        }
        // The same law holds for implicabilities and the disjunctive rule.
        let bb = transforms::implicability_function(&rules::disjunctive(&a, &b));
        let (ba, bbb) = (transforms::implicability_function(&a), transforms::implicability_function(&b));
        for i in 0..16 {
            prop_assert!((bb[i] - ba[i] * bbb[i]).abs() <= 4.0 * COMBINATION_TOLERANCE);
        }
    }

    #[test]
    fn pignistic_lies_between_belief_and_plausibility(m in normal_mass()) {
        let p = pignistic(&m).unwrap();
        prop_assert!((p.as_array().iter().sum::<f32>() - 1.0).abs() <= 1e-5);
        for a in FocalSet::ATOMS {
            let b = p.get(a);
            prop_assert!(m.belief(a) <= b + 1e-6, "Bel {} > BetP {}", m.belief(a), b);
            prop_assert!(b <= m.plausibility(a) + 1e-6, "BetP {} > Pl {}", b, m.plausibility(a));
        }
    }

    #[test]
    fn pignistic_normalises_conflict(m in mass()) {
        // With m(∅) > 0, BetP is the pignistic of the normalised mass.
        match (pignistic(&m), m.normalised()) {
            (Ok(p), Ok(n)) => {
                let pn = pignistic(&n).unwrap();
                for a in FocalSet::ATOMS {
                    prop_assert!((p.get(a) - pn.get(a)).abs() <= 1e-5);
                    prop_assert!(n.belief(a) <= p.get(a) + 1e-5 && p.get(a) <= n.plausibility(a) + 1e-5);
                }
                let best = decision::most_probable_atom(&m).unwrap();
                prop_assert!(FocalSet::ATOMS.iter().all(|&a| p.get(a) <= p.get(best)));
            }
            (Err(_), Err(_)) => prop_assert_eq!(m.conflict(), 1.0),
            (p, n) => prop_assert!(false, "pignistic {p:?} vs normalised {n:?}"),
        }
    }

    #[test]
    fn conditioning_is_dempster_with_a_categorical(m in mass(), b in focal()) {
        let c = Mass::categorical(b);
        let u = condition_unnormalised(&m, b);
        prop_assert!(u.max_abs_diff(&rules::reference::conjunctive(&m, &c)) <= 1e-6);
        match (condition(&m, b), rules::reference::dempster(&m, &c)) {
            (Ok(x), Ok(y)) => prop_assert!(x.max_abs_diff(&y) <= 1e-5),
            (Err(_), Err(_)) => prop_assert!(m.plausibility(b) == 0.0),
            (x, y) => prop_assert!(false, "condition {x:?} vs dempster {y:?}"),
        }
    }

    #[test]
    fn mostly_is_belief_above_one_half(m in mass(), a in focal()) {
        prop_assert_eq!(decision::mostly(&m, a), m.belief(a) > decision::MOSTLY_THRESHOLD);
        // Two disjoint sets cannot both be "mostly".
        let na = a.complement_in_theta();
        prop_assert!(!(decision::mostly(&m, a) && decision::mostly(&m, na)));
    }
}
