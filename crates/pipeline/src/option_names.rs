//! The names of the option values of [`crate::MatchOptions`]: one table per
//! option, read by `adjmap match`'s argument parser, the Python package's
//! `adjmap.match` and the JSON reports (`Serialize`), so the three spell
//! every value the same way.
//!
//! ```
//! use adjmap_pipeline::{Method, OptionValue};
//! assert_eq!("paper-adjoint".parse::<Method>().unwrap(), Method::PaperAdjoint);
//! assert_eq!("pipeline".parse::<Method>().unwrap(), Method::Standard); // an alias
//! assert_eq!(Method::Ergb16.name(), "ergb16");
//! let e = "adjont".parse::<Method>().unwrap_err();
//! assert_eq!(
//!     e.to_string(),
//!     r#"method = "adjont": expected "adjoint", "standard", "ergb16" or "paper-adjoint""#
//! );
//! ```

use std::fmt;

/// One value of an option: its name, other accepted spellings, the value
/// and a one-line help (the CLI's `--help`).
#[derive(Clone, Copy, Debug)]
pub struct ValueName<T: 'static> {
    /// The name (kebab-case), the one written in reports.
    pub name: &'static str,
    /// Other accepted spellings.
    pub aliases: &'static [&'static str],
    /// The value.
    pub value: T,
    /// One line for `--help`.
    pub help: &'static str,
}

impl<T> ValueName<T> {
    /// `name` for `value`, no aliases.
    pub const fn new(name: &'static str, value: T, help: &'static str) -> Self {
        Self {
            name,
            aliases: &[],
            value,
            help,
        }
    }

    /// The same with other accepted spellings.
    pub const fn aliases(mut self, aliases: &'static [&'static str]) -> Self {
        self.aliases = aliases;
        self
    }
}

/// An option whose values have names ([`ValueName`]).
pub trait OptionValue: Copy + PartialEq + Sized + 'static {
    /// The option's name in messages, as the CLI flag without dashes and
    /// the Python keyword (`"method"`).
    const OPTION: &'static str;
    /// Every value, in the order `--help` lists them.
    const VALUES: &'static [ValueName<Self>];

    /// The name of `self`. Cost: a scan of [`OptionValue::VALUES`].
    fn name(self) -> &'static str {
        Self::VALUES
            .iter()
            .find(|v| v.value == self)
            .map_or("", |v| v.name)
    }

    /// The value named (or aliased) `s`, exactly (case-sensitive).
    fn from_name(s: &str) -> Result<Self, UnknownValue> {
        Self::VALUES
            .iter()
            .find(|v| v.name == s || v.aliases.contains(&s))
            .map(|v| v.value)
            .ok_or_else(|| UnknownValue {
                option: Self::OPTION,
                got: s.to_owned(),
                expected: Self::VALUES.iter().map(|v| v.name).collect(),
            })
    }
}

/// A name that is none of an option's values.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct UnknownValue {
    /// The option ([`OptionValue::OPTION`]).
    pub option: &'static str,
    /// The name given.
    pub got: String,
    /// The names it could have been.
    pub expected: Vec<&'static str>,
}

impl fmt::Display for UnknownValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} = {:?}: expected ", self.option, self.got)?;
        let n = self.expected.len();
        for (i, e) in self.expected.iter().enumerate() {
            let sep = match i {
                0 => "",
                _ if i + 1 == n => " or ",
                _ => ", ",
            };
            write!(f, "{sep}{e:?}")?;
        }
        Ok(())
    }
}

impl std::error::Error for UnknownValue {}

/// `FromStr`, `Display` and `Serialize` of an [`OptionValue`] through its
/// table.
macro_rules! named_option {
    ($t:ty) => {
        impl std::str::FromStr for $t {
            type Err = $crate::option_names::UnknownValue;
            fn from_str(s: &str) -> Result<Self, Self::Err> {
                <$t as $crate::option_names::OptionValue>::from_name(s)
            }
        }
        impl std::fmt::Display for $t {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str($crate::option_names::OptionValue::name(*self))
            }
        }
        impl serde::Serialize for $t {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str($crate::option_names::OptionValue::name(*self))
            }
        }
    };
}
pub(crate) use named_option;
