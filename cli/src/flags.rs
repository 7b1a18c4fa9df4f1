//! A small command-line parser shared by the `stereo`, `train` and `eval` subcommands: positional
//! arguments and `--name value` flags (a flag may repeat), every flag checked against the
//! command's list so that a typo is a one-line error, not a silent default.

use std::str::FromStr;

/// Parsed arguments of one subcommand.
#[derive(Debug, Default)]
pub struct Flags {
    /// Arguments that are not flags or flag values, in order.
    pub positional: Vec<String>,
    values: Vec<(String, String)>,
}

impl Flags {
    /// Parses `args`, accepting only the flags named in `known` (without `--`); each takes a value.
    pub fn parse(args: &[String], known: &[&str]) -> Result<Self, String> {
        let mut flags = Self::default();
        let mut iter = args.iter();
        while let Some(arg) = iter.next() {
            let Some(name) = arg.strip_prefix("--") else {
                flags.positional.push(arg.clone());
                continue;
            };
            if !known.contains(&name) {
                return Err(format!(
                    "unknown option --{name} (expected one of --{})",
                    known.join(", --")
                ));
            }
            let value = iter
                .next()
                .ok_or_else(|| format!("--{name} needs a value"))?;
            flags.values.push((name.to_string(), value.clone()));
        }
        Ok(flags)
    }

    /// Every value given for `--name`, in order.
    pub fn all<'a>(&'a self, name: &'a str) -> impl Iterator<Item = &'a str> + 'a {
        self.values
            .iter()
            .filter(move |(n, _)| n == name)
            .map(|(_, v)| v.as_str())
    }

    /// The value of `--name` parsed as `T`, or `None` when absent; an error when given twice or
    /// unparsable.
    pub fn get<T: FromStr>(&self, name: &str) -> Result<Option<T>, String> {
        let mut values = self.all(name);
        let (Some(first), None) = (values.next(), values.next()) else {
            return match self.all(name).count() {
                0 => Ok(None),
                _ => Err(format!("--{name} given more than once")),
            };
        };
        first
            .parse()
            .map(Some)
            .map_err(|_| format!("--{name} {first:?} is not a valid value"))
    }

    /// The value of `--name`, which must be given.
    pub fn required<T: FromStr>(&self, name: &str) -> Result<T, String> {
        self.get(name)?
            .ok_or_else(|| format!("--{name} is required"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn parses_positionals_repeats_and_errors() {
        let f = Flags::parse(
            &args("kitti DIR --boxes truth --region 1,2 --region 3,4"),
            &["boxes", "region"],
        )
        .unwrap();
        assert_eq!(f.positional, ["kitti", "DIR"]);
        assert_eq!(f.all("region").collect::<Vec<_>>(), ["1,2", "3,4"]);
        assert_eq!(f.get::<String>("boxes").unwrap().as_deref(), Some("truth"));
        assert!(f.get::<String>("region").is_err());
        assert_eq!(f.get::<f64>("fx").unwrap(), None);
        assert!(f.required::<f64>("fx").is_err());
        assert!(Flags::parse(&args("--nope 1"), &["boxes"]).is_err());
        assert!(Flags::parse(&args("--boxes"), &["boxes"]).is_err());
        let f = Flags::parse(&args("--fx abc"), &["fx"]).unwrap();
        assert!(f.get::<f64>("fx").is_err());
    }
}
