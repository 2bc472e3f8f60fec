//! One spelling per value for the small enums that files and the command line name
//! (`"modified"`, `"z"`, `"rrt-connect"`, `"min-jerk"`): `name`, `Display`, `FromStr` and serde
//! all read it from the one list given to `spelled!`; and how a number is spelled in a message
//! or the window.

/// `a, b or c`: the names an unknown one is told about.
pub(crate) fn either(names: &[&str]) -> String {
    match names {
        [] => String::new(),
        [only] => (*only).to_string(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    }
}

/// A number for a message: as Display writes it, but in exponent notation where Display would
/// spell out hundreds of digits (1e300) or leading zeros (1e-300).
pub(crate) fn shown(v: f64) -> String {
    if v != 0.0 && v.is_finite() && !(1e-6..1e15).contains(&v.abs()) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Numbers as people read them: up to `digits` decimals, trailing zeros dropped.
pub(crate) fn fmt_num(v: f64, digits: usize) -> String {
    let s = format!("{v:.digits$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.')
    } else {
        &s
    };
    if s == "-0" { "0".into() } else { s.into() }
}

/// `v` with exactly `digits` decimals, never "-0.0": a value that rounds to zero has no sign.
pub(crate) fn fmt_fixed(v: f64, digits: usize) -> String {
    unsigned_zero(format!("{v:.digits$}"))
}

/// A formatted number that reads as zero ("-0", "-0.000") without its minus sign.
pub(crate) fn unsigned_zero(s: String) -> String {
    match s.strip_prefix('-') {
        Some(unsigned) if unsigned.chars().all(|c| c == '0' || c == '.') => unsigned.to_string(),
        _ => s,
    }
}

/// Gives a unit-only enum its spellings: `ALL`, `NAMES`, `name`, `Display`, `FromStr` (the
/// error names `$what`: "unknown planner `x`, expected …") and serde as a string (the error
/// as serde's derive words it: "unknown variant `x`, expected one of …").
macro_rules! spelled {
    ($ty:ident, $what:literal, [$($variant:ident = $name:literal),+ $(,)?]) => {
        impl $ty {
            /// Every value, in the order of `NAMES`.
            pub const ALL: [$ty; [$($name),+].len()] = [$($ty::$variant),+];
            /// How files and the command line spell each value.
            pub const NAMES: [&'static str; [$($name),+].len()] = [$($name),+];

            pub const fn name(self) -> &'static str {
                match self {
                    $($ty::$variant => $name,)+
                }
            }

            fn named(name: &str) -> Option<$ty> {
                Self::ALL.into_iter().find(|value| value.name() == name)
            }
        }

        impl ::std::fmt::Display for $ty {
            fn fmt(&self, f: &mut ::std::fmt::Formatter<'_>) -> ::std::fmt::Result {
                f.write_str(self.name())
            }
        }

        impl ::std::str::FromStr for $ty {
            type Err = String;

            fn from_str(s: &str) -> Result<Self, Self::Err> {
                Self::named(s).ok_or_else(|| {
                    format!(
                        "unknown {} `{s}`, expected {}",
                        $what,
                        $crate::names::either(&Self::NAMES)
                    )
                })
            }
        }

        impl ::serde::Serialize for $ty {
            fn serialize<S: ::serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
                serializer.serialize_str(self.name())
            }
        }

        impl<'de> ::serde::Deserialize<'de> for $ty {
            fn deserialize<D: ::serde::Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
                let name = <String as ::serde::Deserialize>::deserialize(deserializer)?;
                Self::named(&name).ok_or_else(|| {
                    <D::Error as ::serde::de::Error>::unknown_variant(&name, &Self::NAMES)
                })
            }
        }
    };
}

pub(crate) use spelled;

#[cfg(test)]
mod tests {
    use super::{either, fmt_fixed, fmt_num, unsigned_zero};

    #[derive(Debug, Clone, Copy, PartialEq)]
    enum Shape {
        Ball,
        RoundedBox,
    }

    spelled!(Shape, "shape", [Ball = "ball", RoundedBox = "rounded-box"]);

    #[test]
    fn every_spelling_comes_from_the_one_list() {
        assert_eq!(Shape::RoundedBox.name(), "rounded-box");
        assert_eq!(Shape::RoundedBox.to_string(), "rounded-box");
        assert_eq!("ball".parse::<Shape>(), Ok(Shape::Ball));
        assert_eq!(
            "cube".parse::<Shape>(),
            Err("unknown shape `cube`, expected ball or rounded-box".to_string())
        );
        let json = serde_json::to_string(&Shape::ALL).expect("encodes");
        assert_eq!(json, r#"["ball","rounded-box"]"#);
        let back: Vec<Shape> = serde_json::from_str(&json).expect("decodes");
        assert_eq!(back, Shape::ALL);
        let error = serde_json::from_str::<Shape>(r#""cube""#).expect_err("unknown");
        assert!(
            error
                .to_string()
                .starts_with("unknown variant `cube`, expected `ball` or `rounded-box`"),
            "{error}"
        );
    }

    #[test]
    fn either_lists_the_names_as_a_sentence() {
        assert_eq!(either(&[]), "");
        assert_eq!(either(&["x"]), "x");
        assert_eq!(either(&["x", "y"]), "x or y");
        assert_eq!(either(&["x", "y", "z"]), "x, y or z");
    }

    #[test]
    fn numbers_that_read_as_zero_have_no_sign() {
        assert_eq!(fmt_fixed(-0.0, 1), "0.0");
        assert_eq!(fmt_fixed(-0.00004, 3), "0.000");
        assert_eq!(fmt_fixed(-0.0006, 3), "-0.001");
        assert_eq!(fmt_num(-0.0, 2), "0");
        assert_eq!(fmt_num(-0.004, 2), "0");
        assert_eq!(fmt_num(-1.25, 1), "-1.2");
        assert_eq!(unsigned_zero("-0".into()), "0");
        assert_eq!(unsigned_zero("-10".into()), "-10");
    }
}
