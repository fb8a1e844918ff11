//! Invalid input gives the documented typed error, never a panic.

mod common;

use cogrid_dst_core::discount::DiscountRates;
use cogrid_dst_core::rules::{self, categorical, Rule};
use cogrid_dst_core::{
    condition, discount, pignistic, FocalSet, MapMass, MapSet, Mass, MassError, SparseMass,
    MASS_TOLERANCE,
};
use common::config;
use proptest::prelude::*;

#[test]
fn bad_values_are_named() {
    let e = Mass::from_pairs([(FocalSet::F, f32::NAN), (FocalSet::THETA, 1.0)]).unwrap_err();
    assert!(
        matches!(e, MassError::NotFinite { set, .. } if set == FocalSet::F),
        "{e}"
    );
    let e = Mass::from_pairs([(FocalSet::F, f32::INFINITY)]).unwrap_err();
    assert!(matches!(e, MassError::NotFinite { .. }));
    let e = Mass::from_pairs([(FocalSet::P, -0.5), (FocalSet::THETA, 1.5)]).unwrap_err();
    assert!(matches!(e, MassError::Negative { set, value } if set == FocalSet::P && value == -0.5));
    let e = Mass::from_pairs([(FocalSet::P, 0.5)]).unwrap_err();
    assert_eq!(
        e,
        MassError::NotNormalised {
            sum: 0.5,
            tolerance: MASS_TOLERANCE
        }
    );
    assert_eq!(e.to_string(), "masses sum to 0.5, not 1 (tolerance 0.0001)");
    // Within the tolerance is accepted as is, not rescaled.
    let m = Mass::from_pairs([(FocalSet::P, 0.99995)]).unwrap();
    assert_eq!(m.get(FocalSet::P), 0.99995);
    let e = Mass::from_pairs([(FocalSet::from_bits_retain(0x30), 1.0)]).unwrap_err();
    assert_eq!(
        e,
        MassError::InvalidFocalSet {
            index: 0,
            value: 0x30
        }
    );
    let e = Mass::from_pairs([]).unwrap_err();
    assert!(matches!(e, MassError::NotNormalised { .. }));
}

#[test]
fn bad_factors() {
    for w in [-0.1f32, 1.1, f32::NAN, f32::INFINITY] {
        assert!(matches!(
            Mass::simple_support(FocalSet::O, w),
            Err(MassError::FactorOutOfRange(_))
        ));
        assert!(matches!(
            discount(&Mass::vacuous(), w),
            Err(MassError::FactorOutOfRange(_))
        ));
        assert!(matches!(
            DiscountRates::dynamic(0.1, w),
            Err(MassError::FactorOutOfRange(_))
        ));
        let mut r = [0.0f32; 16];
        r[3] = w;
        assert!(matches!(
            DiscountRates::per_set(r),
            Err(MassError::FactorOutOfRange(_))
        ));
    }
    assert_eq!(
        Mass::simple_support(FocalSet::from_bits_retain(0xF0), 0.5),
        Err(MassError::InvalidFocalSet {
            index: 0,
            value: 0xF0
        })
    );
}

#[test]
fn undefined_operations() {
    let f = Mass::categorical(FocalSet::F);
    let o = Mass::categorical(FocalSet::O);
    assert_eq!(rules::dempster(&f, &o), Err(MassError::TotalConflict));
    assert_eq!(
        rules::reference::dempster(&f, &o),
        Err(MassError::TotalConflict)
    );
    assert_eq!(
        rules::Dempster.combine_categorical(FocalSet::F, FocalSet::O),
        Err(MassError::TotalConflict)
    );
    let empty = Mass::categorical(FocalSet::EMPTY);
    assert_eq!(pignistic(&empty), Err(MassError::TotalConflict));
    assert_eq!(empty.normalised(), Err(MassError::TotalConflict));
    assert_eq!(
        condition(&f, FocalSet::O),
        Err(MassError::ZeroPlausibility(FocalSet::O))
    );
    // Near-total conflict is not an error: exact recomputation, then normalisation.
    let a = Mass::from_pairs([(FocalSet::F, 0.999_999), (FocalSet::D, 0.000_001)]).unwrap();
    let m = rules::dempster(&a, &Mass::categorical(FocalSet::M)).unwrap();
    assert_eq!(m.as_categorical(), Some(FocalSet::D));
}

#[test]
fn slice_lengths_must_match() {
    let a = [FocalSet::F; 3];
    let mut out = [FocalSet::EMPTY; 2];
    let want = MassError::LengthMismatch { a: 3, b: 3, out: 2 };
    assert_eq!(
        categorical::conjunctive_slice(&a, &a, &mut out),
        Err(want.clone())
    );
    assert_eq!(
        categorical::disjunctive_slice(&a, &a, &mut out),
        Err(want.clone())
    );
    assert_eq!(
        categorical::map_priority_slice(&a, &a, &mut out),
        Err(want.clone())
    );
    assert_eq!(
        categorical::combine_slice(&rules::Yager, &a, &a, &mut out),
        Err(want)
    );
    let mut acc = [FocalSet::F; 2];
    assert!(categorical::conjunctive_assign(&mut acc, &a).is_err());
    let m = [Mass::vacuous(); 3];
    let mut mo = [Mass::vacuous(); 4];
    assert!(matches!(
        rules::conjunctive_slice(&m, &m, &mut mo),
        Err(MassError::LengthMismatch { .. })
    ));
    assert!(rules::conjunctive_assign(&mut mo, &m).is_err());
    // Dempster on disjoint categorical cells: the first error stops the batch.
    let mut o3 = [FocalSet::EMPTY; 3];
    assert_eq!(
        categorical::combine_slice(
            &rules::Dempster,
            &[FocalSet::F; 3],
            &[FocalSet::I; 3],
            &mut o3
        ),
        Err(MassError::TotalConflict)
    );
}

#[test]
fn bytes_outside_theta() {
    assert_eq!(
        FocalSet::try_from_bytes(&[1, 2, 200]),
        Err(MassError::InvalidFocalSet {
            index: 2,
            value: 200
        })
    );
    let ok = FocalSet::try_from_bytes(&[0, 9, 15]).unwrap();
    assert_eq!(FocalSet::as_bytes(ok), &[0, 9, 15]);
}

#[test]
fn map_frame_validation() {
    assert!(
        matches!(MapMass::from_pairs([(MapSet::P, f32::NAN)]), Err(MassError::NotFinite { set, .. }) if set == FocalSet::P)
    );
    assert!(matches!(
        MapMass::from_array([0.5; 8]),
        Err(MassError::NotNormalised { .. })
    ));
    assert_eq!(
        MapMass::from_pairs([(MapSet::from_bits_retain(8), 1.0)]),
        Err(MassError::InvalidFocalSet { index: 0, value: 8 })
    );
    assert!(SparseMass::from_pairs([(FocalSet::F, -1.0), (FocalSet::D, 2.0)]).is_err());
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn arbitrary_arrays_are_checked_not_fixed(v in proptest::array::uniform16(proptest::num::f32::ANY)) {
        let valid = v.iter().all(|x| x.is_finite() && *x >= 0.0)
            && (v.iter().sum::<f32>() - 1.0).abs() <= MASS_TOLERANCE;
        match Mass::from_array(v) {
            Ok(m) => { prop_assert!(valid); prop_assert_eq!(m.as_array(), &v); }
            Err(_) => prop_assert!(!valid),
        }
    }

    #[test]
    fn arbitrary_pairs_never_panic(
        pairs in proptest::collection::vec((any::<u8>(), proptest::num::f32::ANY), 0..6),
        mpairs in proptest::collection::vec((any::<u8>(), proptest::num::f32::ANY), 0..6),
        w in proptest::num::f32::ANY,
        bytes in proptest::collection::vec(any::<u8>(), 0..20),
    ) {
        let p: Vec<_> = pairs.iter().map(|&(s, v)| (FocalSet::from_bits_retain(s), v)).collect();
        let _ = Mass::from_pairs(p.iter().copied());
        let _ = SparseMass::from_pairs(p.iter().copied());
        let _ = MapMass::from_pairs(mpairs.iter().map(|&(s, v)| (MapSet::from_bits_retain(s), v)));
        for &(s, _) in &p {
            let _ = Mass::categorical(s).get(s);
            let _ = Mass::simple_support(s, w);
            let _ = MapMass::categorical(MapSet::from_bits_retain(s.bits())).get(MapSet::from_bits_retain(s.bits()));
        }
        let _ = discount(&Mass::vacuous(), w);
        let _ = FocalSet::try_from_bytes(&bytes);
    }
}
