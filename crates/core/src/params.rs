//! Named parameters: a table of [`Param`]s (name, type, default, meaning) and the one parser
//! that turns given `name = value` pairs into checked [`Params`].
//!
//! Stages declare their options this way (`pt render --sampling nee`, `pt bench --variant
//! "iterative-pt --sampling nee"`), and so do the built-in scenes
//! (`furnace-closed:albedo=0.9`): every default is written once, in its table, and every
//! message about a wrong parameter comes from here.
//!
//! A value is resolved as: the one given, else the one the scene suggests (for instance its
//! `max_depth`), else the table's default.

use std::fmt;

/// The value of a depth parameter that means "no cap": only something else (Russian
/// roulette) ends a path.
pub const UNLIMITED: u32 = u32::MAX;

/// The type of a parameter's value, which decides how it is checked.
#[derive(Clone, Copy, Debug)]
pub enum Kind {
    /// One of a fixed list of names.
    Choice(&'static [&'static str]),
    /// A whole number in `min..=max`.
    Count {
        /// Smallest value accepted.
        min: u32,
        /// Largest value accepted.
        max: u32,
    },
    /// A finite real number in `min..=max`.
    Number {
        /// Smallest value accepted.
        min: f64,
        /// Largest value accepted.
        max: f64,
    },
    /// A number of bounces, or `unlimited` ([`UNLIMITED`]).
    Depth,
    /// Free text with its own syntax, checked by `check` (which says what is wrong).
    Text {
        /// The syntax, for help texts (e.g. `none|fixed:Q|throughput`).
        syntax: &'static str,
        /// Accepts a value or says why not.
        check: fn(&str) -> Result<(), String>,
    },
}

impl Kind {
    /// Checks `value` against the type: `Err` says what is wrong.
    fn check(&self, value: &str) -> Result<(), String> {
        match *self {
            Kind::Choice(names) => {
                if names.contains(&value) {
                    Ok(())
                } else {
                    Err(format!("expected one of {}", names.join(", ")))
                }
            }
            Kind::Count { min, max } => match value.parse::<u32>() {
                Ok(n) if (min..=max).contains(&n) => Ok(()),
                _ if max == u32::MAX => Err(format!("expected a whole number of at least {min}")),
                _ => Err(format!("expected a whole number in {min}..={max}")),
            },
            Kind::Number { min, max } => match value.parse::<f64>() {
                Ok(x) if x.is_finite() && (min..=max).contains(&x) => Ok(()),
                Ok(_) => Err(format!("must lie in [{min}, {max}]")),
                Err(_) => Err("not a number".into()),
            },
            Kind::Depth => parse_depth(value)
                .map(|_| ())
                .ok_or_else(|| "expected a number of bounces or `unlimited`".into()),
            Kind::Text { check, .. } => check(value),
        }
    }

    /// The accepted values, for help texts.
    pub fn syntax(&self) -> String {
        match *self {
            Kind::Choice(names) => names.join("|"),
            Kind::Count { min, max } if max == u32::MAX => format!("integer >= {min}"),
            Kind::Count { min, max } => format!("integer {min}..={max}"),
            Kind::Number { min, max } => format!("number in [{min}, {max}]"),
            Kind::Depth => "bounces|unlimited".into(),
            Kind::Text { syntax, .. } => syntax.into(),
        }
    }
}

fn parse_depth(value: &str) -> Option<u32> {
    if value == "unlimited" {
        Some(UNLIMITED)
    } else {
        value.parse::<u32>().ok().filter(|&d| d != UNLIMITED)
    }
}

/// The text of a depth: its number of bounces, or `unlimited`.
pub fn depth_name(depth: u32) -> String {
    if depth == UNLIMITED {
        "unlimited".into()
    } else {
        depth.to_string()
    }
}

/// One parameter: its name, type, default and meaning.
#[derive(Clone, Copy, Debug)]
pub struct Param {
    /// The name, as written on the command line without `--` (`max-depth`).
    pub name: &'static str,
    /// The type of its value.
    pub kind: Kind,
    /// The default value, as it would be written.
    pub default: &'static str,
    /// What it means, in one line.
    pub help: &'static str,
}

/// How parameters are written where they come from, for messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Style {
    /// Command-line options: `--name value`.
    Flags,
    /// `name=value` pairs (built-in scene parameters).
    KeyValue,
}

impl Style {
    fn show(self, name: &str) -> String {
        match self {
            Style::Flags => format!("--{name}"),
            Style::KeyValue => name.to_string(),
        }
    }
}

/// Why given parameters were refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// The owner takes no parameter of this name.
    #[error("{owner} takes no {}; {}", style.show(name), known_list(known, *style))]
    Unknown {
        /// What was given the parameter (`stage 'whitted'`).
        owner: String,
        /// The parameter's name.
        name: String,
        /// The names it does take.
        known: Vec<&'static str>,
        /// How the parameters were written.
        style: Style,
    },
    /// A value that its type refuses.
    #[error("{owner}: {} {value}: {reason}", style.show(name))]
    BadValue {
        /// What was given the parameter.
        owner: String,
        /// The parameter's name.
        name: String,
        /// The value as given.
        value: String,
        /// What is wrong with it.
        reason: String,
        /// How the parameters were written.
        style: Style,
    },
    /// The same parameter given twice.
    #[error("{owner}: {} given twice", style.show(name))]
    Repeated {
        /// What was given the parameter.
        owner: String,
        /// The parameter's name.
        name: String,
        /// How the parameters were written.
        style: Style,
    },
}

fn known_list(known: &[&str], style: Style) -> String {
    if known.is_empty() {
        "it takes none".into()
    } else {
        let names: Vec<String> = known.iter().map(|n| style.show(n)).collect();
        format!("it takes {}", names.join(", "))
    }
}

/// Checked parameter values, one per parameter of the table they were parsed against.
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    values: Vec<(&'static str, String, Origin)>,
}

/// Where a resolved value came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Origin {
    /// Given explicitly.
    Given,
    /// Suggested by the scene.
    Scene,
    /// The table's default.
    Default,
}

impl Params {
    /// Checks `given` (name, value) pairs against `table` for `owner` (e.g. `stage
    /// 'whitted'`, used in messages): unknown names, repeated names and values their type
    /// refuses are errors. Parameters not given take the value `suggested` names for them,
    /// if any (and if it is valid), else their default.
    pub fn parse(
        owner: &str,
        table: &[Param],
        given: &[(String, String)],
        suggested: &[(&str, String)],
        style: Style,
    ) -> Result<Params, ParamError> {
        for (i, (name, value)) in given.iter().enumerate() {
            let Some(param) = table.iter().find(|p| p.name == name) else {
                return Err(ParamError::Unknown {
                    owner: owner.into(),
                    name: name.clone(),
                    known: table.iter().map(|p| p.name).collect(),
                    style,
                });
            };
            if given[..i].iter().any(|(n, _)| n == name) {
                return Err(ParamError::Repeated {
                    owner: owner.into(),
                    name: name.clone(),
                    style,
                });
            }
            param
                .kind
                .check(value)
                .map_err(|reason| ParamError::BadValue {
                    owner: owner.into(),
                    name: name.clone(),
                    value: value.clone(),
                    reason,
                    style,
                })?;
        }
        let values = table
            .iter()
            .map(|p| {
                let given = given.iter().find(|(n, _)| n == p.name);
                let suggested = suggested
                    .iter()
                    .find(|(n, v)| *n == p.name && p.kind.check(v).is_ok());
                match (given, suggested) {
                    (Some((_, v)), _) => (p.name, v.clone(), Origin::Given),
                    (None, Some((_, v))) => (p.name, v.clone(), Origin::Scene),
                    (None, None) => (p.name, p.default.to_string(), Origin::Default),
                }
            })
            .collect();
        Ok(Params { values })
    }

    /// The value of parameter `name` as written.
    ///
    /// # Panics
    /// If the table had no parameter `name` (a programming error, not bad input).
    pub fn text(&self, name: &str) -> &str {
        self.values
            .iter()
            .find(|(n, _, _)| *n == name)
            .map(|(_, v, _)| v.as_str())
            .unwrap_or_else(|| panic!("no parameter '{name}' in the table"))
    }

    /// Where the value of `name` came from.
    ///
    /// # Panics
    /// If the table had no parameter `name`.
    pub fn origin(&self, name: &str) -> Origin {
        self.values
            .iter()
            .find(|(n, _, _)| *n == name)
            .map(|(_, _, o)| *o)
            .unwrap_or_else(|| panic!("no parameter '{name}' in the table"))
    }

    /// The value of a [`Kind::Count`] parameter.
    ///
    /// # Panics
    /// If `name` is not in the table or is not a count.
    pub fn count(&self, name: &str) -> u32 {
        self.text(name)
            .parse()
            .unwrap_or_else(|_| panic!("parameter '{name}' is not a count"))
    }

    /// The value of a [`Kind::Number`] parameter.
    ///
    /// # Panics
    /// If `name` is not in the table or is not a number.
    pub fn number(&self, name: &str) -> f64 {
        self.text(name)
            .parse()
            .unwrap_or_else(|_| panic!("parameter '{name}' is not a number"))
    }

    /// The value of a [`Kind::Depth`] parameter, [`UNLIMITED`] for `unlimited`.
    ///
    /// # Panics
    /// If `name` is not in the table or is not a depth.
    pub fn depth(&self, name: &str) -> u32 {
        parse_depth(self.text(name)).unwrap_or_else(|| panic!("parameter '{name}' is not a depth"))
    }

    /// Every parameter with its value, in table order.
    pub fn iter(&self) -> impl Iterator<Item = (&'static str, &str)> {
        self.values.iter().map(|(n, v, _)| (*n, v.as_str()))
    }
}

impl fmt::Display for Params {
    /// The parameters as `name=value` pairs separated by spaces.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut first = true;
        for (name, value) in self.iter() {
            if !first {
                f.write_str(" ")?;
            }
            first = false;
            write!(f, "{name}={value}")?;
        }
        Ok(())
    }
}

/// A parameter table as markdown: name, values, default, meaning (as `pt stages --params`
/// prints it).
pub fn table_markdown(table: &[Param], style: Style) -> String {
    let mut s = String::from("| parameter | values | default | meaning |\n|---|---|---|---|\n");
    for p in table {
        s.push_str(&format!(
            "| `{}` | {} | `{}` | {} |\n",
            style.show(p.name),
            p.kind.syntax().replace('|', "\\|"),
            p.default,
            p.help
        ));
    }
    s
}

/// Splits an option string such as `--sampling nee --max-depth=5` into (name, value) pairs.
///
/// Each option is `--name value` or `--name=value`; anything else is an error naming it.
pub fn split_flags(text: &str) -> Result<Vec<(String, String)>, String> {
    let mut words = text.split_whitespace();
    let mut pairs = Vec::new();
    while let Some(word) = words.next() {
        let Some(flag) = word.strip_prefix("--").filter(|f| !f.is_empty()) else {
            return Err(format!("expected an option `--name value`, got `{word}`"));
        };
        match flag.split_once('=') {
            Some((name, value)) => pairs.push((name.to_string(), value.to_string())),
            None => {
                let value = words
                    .next()
                    .ok_or_else(|| format!("option `--{flag}` needs a value"))?;
                pairs.push((flag.to_string(), value.to_string()));
            }
        }
    }
    Ok(pairs)
}

#[cfg(test)]
mod tests {
    use super::*;

    const TABLE: &[Param] = &[
        Param {
            name: "glass",
            kind: Kind::Choice(&["both", "stochastic"]),
            default: "both",
            help: "glass branching",
        },
        Param {
            name: "light-samples",
            kind: Kind::Count {
                min: 1,
                max: u32::MAX,
            },
            default: "1",
            help: "light samples",
        },
        Param {
            name: "max-depth",
            kind: Kind::Depth,
            default: "8",
            help: "bounces",
        },
    ];

    fn given(pairs: &[(&str, &str)]) -> Vec<(String, String)> {
        pairs
            .iter()
            .map(|(n, v)| (n.to_string(), v.to_string()))
            .collect()
    }

    #[test]
    fn given_beats_suggested_beats_default() {
        let suggested = [("max-depth", "10".to_string())];
        let p = Params::parse("t", TABLE, &given(&[]), &suggested, Style::Flags).unwrap();
        assert_eq!(p.depth("max-depth"), 10);
        assert_eq!(p.origin("max-depth"), Origin::Scene);
        assert_eq!(p.text("glass"), "both");
        assert_eq!(p.origin("glass"), Origin::Default);
        let g = given(&[("max-depth", "unlimited"), ("light-samples", "4")]);
        let p = Params::parse("t", TABLE, &g, &suggested, Style::Flags).unwrap();
        assert_eq!(p.depth("max-depth"), UNLIMITED);
        assert_eq!(p.count("light-samples"), 4);
        assert_eq!(
            p.to_string(),
            "glass=both light-samples=4 max-depth=unlimited"
        );
    }

    #[test]
    fn errors_name_the_parameter_and_what_is_taken() {
        let e = Params::parse(
            "stage 'whitted'",
            TABLE,
            &given(&[("sampling", "nee")]),
            &[],
            Style::Flags,
        )
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            "stage 'whitted' takes no --sampling; it takes --glass, --light-samples, --max-depth"
        );
        let e =
            Params::parse("s", TABLE, &given(&[("glass", "x")]), &[], Style::KeyValue).unwrap_err();
        assert_eq!(
            e.to_string(),
            "s: glass x: expected one of both, stochastic"
        );
        let e = Params::parse(
            "s",
            TABLE,
            &given(&[("light-samples", "0")]),
            &[],
            Style::Flags,
        )
        .unwrap_err();
        assert!(e.to_string().contains("at least 1"), "{e}");
        let twice = given(&[("glass", "both"), ("glass", "both")]);
        let e = Params::parse("s", TABLE, &twice, &[], Style::Flags).unwrap_err();
        assert!(matches!(e, ParamError::Repeated { .. }));
        let e = Params::parse("s", &[], &given(&[("x", "1")]), &[], Style::KeyValue).unwrap_err();
        assert_eq!(e.to_string(), "s takes no x; it takes none");
    }

    #[test]
    fn depths_and_numbers_are_checked() {
        for bad in ["-1", "many", "4294967295", ""] {
            assert!(Kind::Depth.check(bad).is_err(), "{bad}");
        }
        let unit = Kind::Number { min: 0.0, max: 1.0 };
        assert!(unit.check("0.5").is_ok());
        for bad in ["1.5", "NaN", "inf", "x"] {
            assert!(unit.check(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn flags_are_split() {
        assert_eq!(
            split_flags("--sampling nee --max-depth=5").unwrap(),
            given(&[("sampling", "nee"), ("max-depth", "5")])
        );
        assert!(split_flags("sampling nee").is_err());
        assert!(split_flags("--sampling").is_err());
        assert_eq!(split_flags("  ").unwrap(), vec![]);
    }
}
