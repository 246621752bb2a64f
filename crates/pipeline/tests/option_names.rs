//! The option tables of `MatchOptions` (`OptionValue`): every variant has
//! exactly one name, names and aliases parse back to their value, and the
//! reports (`Serialize`) write the same name.

use adjmap_pipeline::{
    CloudSmoothing, LandmarkRestart, LaplacianOption, Method, OptionValue, PointRecovery, Refine,
};

fn check<T: OptionValue + std::fmt::Debug + serde::Serialize + std::fmt::Display>(all: &[T]) {
    assert_eq!(
        T::VALUES.len(),
        all.len(),
        "{}: one row per variant",
        T::OPTION
    );
    let mut names = Vec::new();
    for &v in all {
        let n = v.name();
        assert!(
            !n.is_empty()
                && n.chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-'),
            "{}: {v:?} has no kebab-case name ({n:?})",
            T::OPTION
        );
        assert_eq!(T::from_name(n), Ok(v));
        assert_eq!(v.to_string(), n);
        assert_eq!(serde_json::to_value(v).unwrap(), serde_json::json!(n));
        names.push(n);
    }
    for row in T::VALUES {
        for a in row.aliases {
            assert_eq!(T::from_name(a), Ok(row.value), "{}: alias {a}", T::OPTION);
            names.push(a);
        }
    }
    let mut unique = names.clone();
    unique.sort_unstable();
    unique.dedup();
    assert_eq!(unique.len(), names.len(), "{}: a name twice", T::OPTION);
    let e = T::from_name("no-such-value").unwrap_err();
    assert_eq!(e.option, T::OPTION);
    assert_eq!(e.expected.len(), all.len());
}

#[test]
fn every_option_value_has_one_name_that_parses_back_and_serialises_the_same() {
    check(&[
        Method::Adjoint,
        Method::Standard,
        Method::Ergb16,
        Method::PaperAdjoint,
    ]);
    check(&[Refine::Zoomout, Refine::Icp, Refine::None]);
    check(&[PointRecovery::Nn, PointRecovery::BasisChange]);
    check(&[
        LandmarkRestart::Auto,
        LandmarkRestart::Always,
        LandmarkRestart::Never,
    ]);
    check(&[
        LaplacianOption::Auto,
        LaplacianOption::Cotan,
        LaplacianOption::Robust,
    ]);
    check(&[CloudSmoothing::Mls, CloudSmoothing::None]);
    assert_eq!(Method::from_name("pipeline"), Ok(Method::Standard));
    assert_eq!(Method::PaperAdjoint.name(), "paper-adjoint");
    assert_eq!(PointRecovery::BasisChange.name(), "basis-change");
}
