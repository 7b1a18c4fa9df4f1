//! The words of a warning: distances rounded the way people say them, in the user's units,
//! directions as sides or clock hours, in the user's language. Written into caller-owned
//! buffers: phrasing allocates nothing.

use std::fmt;

use serde::{Deserialize, Serialize, Serializer};

/// Half-width of the "ahead" sector (degrees).
pub const AHEAD_HALF_WIDTH_DEG: f64 = 10.0;
/// Metres in a foot.
const FOOT_M: f64 = 0.3048;

/// How directions are said.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DirectionStyle {
    /// "left", "ahead", "right".
    #[default]
    Sides,
    /// Clock hours, 12 o'clock straight ahead (30° an hour).
    Clock,
}

/// The unit distances are said in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Units {
    /// Metres: under 1, halves up to 5, whole metres beyond.
    #[default]
    Metres,
    /// Feet: under 3, whole feet up to 20, fives beyond.
    Feet,
    /// The user's steps (of a set length): under 1, whole steps.
    Steps,
}

/// Where the obstacle is, in words.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// More than [`AHEAD_HALF_WIDTH_DEG`] to the left.
    Left,
    /// Within [`AHEAD_HALF_WIDTH_DEG`] of straight ahead.
    Ahead,
    /// More than [`AHEAD_HALF_WIDTH_DEG`] to the right.
    Right,
}

impl Direction {
    /// The direction of a bearing (degrees, positive right).
    #[must_use]
    pub fn from_bearing_deg(bearing_deg: f64) -> Self {
        if bearing_deg < -AHEAD_HALF_WIDTH_DEG {
            Self::Left
        } else if bearing_deg > AHEAD_HALF_WIDTH_DEG {
            Self::Right
        } else {
            Self::Ahead
        }
    }
}

/// The clock hour of a bearing (degrees, positive right): 12 ahead, 30° an hour, 1–12.
#[must_use]
pub fn clock_hour(bearing_deg: f64) -> u32 {
    // In whole hours, so that the remainder is an integer's: a float remainder (`fmod`) is
    // 2.6 KB of the page's module.
    let hours = ((bearing_deg / 30.0).round() as i64).rem_euclid(12) as u32;
    if hours == 0 {
        12
    } else {
        hours
    }
}

/// A distance as said: "under" a threshold, or about a number of units (halves counted in
/// `halves`, so that 2 and a half is 5).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Spoken {
    /// Under this many units.
    Under(u32),
    /// About this many half units.
    About {
        /// Twice the number said.
        halves: u32,
    },
}

/// `distance_m` rounded the way people say it in `units` (`step_m`: the user's step, metres).
#[must_use]
pub fn spoken(distance_m: f64, units: Units, step_m: f64) -> Spoken {
    let (value, under, half_up_to, round_to) = match units {
        Units::Metres => (distance_m, 0.75, 5.25, 1.0),
        Units::Feet => (
            distance_m / FOOT_M,
            2.5,
            0.0,
            if distance_m / FOOT_M < 20.5 { 1.0 } else { 5.0 },
        ),
        Units::Steps => (distance_m / step_m, 0.75, 0.0, 1.0),
    };
    if !value.is_finite() || value < under {
        return Spoken::Under(if units == Units::Feet { 3 } else { 1 });
    }
    let halves = if value < half_up_to {
        (value * 2.0).round()
    } else {
        (value / round_to).round() * round_to * 2.0
    };
    Spoken::About {
        halves: halves.min(1e6) as u32,
    }
}

impl Spoken {
    /// The distance the words say (metres) in `units` (`step_m`: the user's step, metres): 0 for
    /// "under …", so that any "under" is nearer than any "about".
    #[must_use]
    pub fn said_m(self, units: Units, step_m: f64) -> f64 {
        let unit_m = match units {
            Units::Metres => 1.0,
            Units::Feet => FOOT_M,
            Units::Steps => step_m,
        };
        match self {
            Self::Under(_) => 0.0,
            Self::About { halves } => f64::from(halves) / 2.0 * unit_m,
        }
    }
}

/// The words of one language.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Locale {
    /// Its BCP 47 tag ("en", "de").
    pub tag: &'static str,
    /// The word for an obstacle of unknown class.
    pub obstacle: &'static str,
    /// "about", before a rounded distance.
    pub about: &'static str,
    /// "under", before a threshold.
    pub under: &'static str,
    /// How a half is said after a whole number: " and a half", or a decimal separator (",5").
    pub half: &'static str,
    /// Singular and plural of metre, foot, step.
    pub units: [(&'static str, &'static str); 3],
    /// Singular and plural of the small units a measured length is said in: centimetre, inch.
    pub small_units: [(&'static str, &'static str); 2],
    /// The decimal separator of a measured length ("2.4", "2,4").
    pub decimal: char,
    /// Between a measured length and its uncertainty: ", give or take ".
    pub give_or_take: &'static str,
    /// "left", "ahead", "right".
    pub sides: [&'static str; 3],
    /// The clock-hour phrase: `{}` is the hour ("{} o'clock").
    pub clock: (&'static str, &'static str),
    /// The distance bands said in place of a number (the `bands` verbosity): within the warning
    /// distance, within the close-warning distance ("near", "very close").
    pub bands: [&'static str; 2],
    /// The detector's class labels and their words.
    pub labels: &'static [(&'static str, &'static str)],
}

/// English.
pub const EN: Locale = Locale {
    tag: "en",
    obstacle: "Obstacle",
    about: "about",
    under: "under",
    half: " and a half",
    units: [("metre", "metres"), ("foot", "feet"), ("step", "steps")],
    small_units: [("centimetre", "centimetres"), ("inch", "inches")],
    decimal: '.',
    give_or_take: ", give or take ",
    sides: ["left", "ahead", "right"],
    clock: ("", " o'clock"),
    bands: ["near", "very close"],
    labels: &[],
};

/// German.
pub const DE: Locale = Locale {
    tag: "de",
    obstacle: "Hindernis",
    about: "etwa",
    under: "unter",
    half: ",5",
    units: [("Meter", "Meter"), ("Fuß", "Fuß"), ("Schritt", "Schritte")],
    small_units: [("Zentimeter", "Zentimeter"), ("Zoll", "Zoll")],
    decimal: ',',
    give_or_take: ", plus minus ",
    sides: ["links", "geradeaus", "rechts"],
    clock: ("auf ", " Uhr"),
    bands: ["nah", "sehr nah"],
    labels: &[
        ("Person", "Person"),
        ("Car", "Auto"),
        ("Vehicle", "Fahrzeug"),
        ("Bicycle", "Fahrrad"),
        ("Chair", "Stuhl"),
        ("Table", "Tisch"),
        ("Desk", "Schreibtisch"),
        ("Dog", "Hund"),
        ("Cat", "Katze"),
        ("Box", "Kiste"),
        ("Bottle", "Flasche"),
        ("Laptop", "Laptop"),
    ],
};

/// Every locale, for look-up by tag.
pub const LOCALES: [Locale; 2] = [EN, DE];

/// The user's choices about how warnings are worded.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wording {
    /// The language.
    pub locale: Locale,
    /// Units.
    pub units: Units,
    /// Sides or clock hours.
    pub directions: DirectionStyle,
    /// The user's step (metres), for [`Units::Steps`].
    pub step_m: f64,
}

impl Locale {
    /// The locale of `tag` ("en", "de"), if there is one.
    #[must_use]
    pub fn by_tag(tag: &str) -> Option<Self> {
        LOCALES
            .into_iter()
            .find(|l| l.tag.eq_ignore_ascii_case(tag))
    }

    /// The word for an obstacle of class `label` (the detector's English label), or the generic
    /// word for an obstacle of unknown class.
    #[must_use]
    pub fn object_name<'a>(&'a self, label: Option<&'a str>) -> &'a str {
        match label {
            None => self.obstacle,
            Some(l) => self
                .labels
                .iter()
                .find(|(k, _)| *k == l)
                .map_or(l, |(_, w)| *w),
        }
    }

    fn write_distance(
        &self,
        out: &mut impl fmt::Write,
        spoken: Spoken,
        units: Units,
    ) -> fmt::Result {
        let (one, many) = self.units[units as usize];
        match spoken {
            Spoken::Under(n) => write!(
                out,
                "{} {n} {}",
                self.under,
                if n == 1 { one } else { many }
            ),
            Spoken::About { halves } => {
                let (whole, half) = (halves / 2, halves % 2 == 1);
                let unit = if halves == 2 { one } else { many };
                let half = if half { self.half } else { "" };
                write!(out, "{} {whole}{half} {unit}", self.about)
            }
        }
    }

    fn write_direction(
        &self,
        out: &mut impl fmt::Write,
        bearing_deg: f64,
        style: DirectionStyle,
    ) -> fmt::Result {
        match style {
            DirectionStyle::Sides => {
                out.write_str(self.sides[Direction::from_bearing_deg(bearing_deg) as usize])
            }
            DirectionStyle::Clock => write!(
                out,
                "{}{}{}",
                self.clock.0,
                clock_hour(bearing_deg),
                self.clock.1
            ),
        }
    }
}

impl Wording {
    /// Writes "Obstacle, about 2 and a half metres, ahead" (or "Person, …" for a known class)
    /// into `out`, cleared first.
    pub fn write_phrase(
        &self,
        out: &mut impl PhraseBuffer,
        label: Option<&str>,
        distance_m: f64,
        bearing_deg: f64,
    ) {
        let spoken = spoken(distance_m, self.units, self.step_m);
        self.write_with(out, label, bearing_deg, |l, out| {
            l.write_distance(out, spoken, self.units)
        });
    }

    /// Writes the phrase with its distance band in place of the number: "Obstacle, near,
    /// ahead", or "…, very close, …" when `close` (within the close-warning distance).
    pub fn write_band_phrase(
        &self,
        out: &mut impl PhraseBuffer,
        label: Option<&str>,
        close: bool,
        bearing_deg: f64,
    ) {
        self.write_with(out, label, bearing_deg, |l, out| {
            out.write_str(l.bands[usize::from(close)])
        });
    }

    /// "Label, ‹distance›, direction" into `out`, cleared first, `distance` writing the middle.
    fn write_with<B: PhraseBuffer>(
        &self,
        out: &mut B,
        label: Option<&str>,
        bearing_deg: f64,
        distance: impl FnOnce(&Locale, &mut B) -> fmt::Result,
    ) {
        out.clear();
        let l = &self.locale;
        // Buffers never refuse a write (a full `Phrase` truncates).
        let _ = write!(out, "{}, ", l.object_name(label))
            .and_then(|()| distance(l, out))
            .and_then(|()| out.write_str(", "))
            .and_then(|()| l.write_direction(out, bearing_deg, self.directions));
    }
}

/// A measured length as said: a count of a unit (in tenths, so that 2.4 is 24).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Measured {
    /// Ten times the number said.
    tenths: u64,
    /// The unit: `(singular, plural)`.
    unit: (&'static str, &'static str),
}

impl Wording {
    /// A measured length (the single-shot methods' answers), to a tenth of the user's unit: under
    /// a metre in whole centimetres; in feet, under a foot in whole inches when `small` (an
    /// uncertainty); in steps, at least a tenth. None for a length that is not finite or is
    /// negative.
    fn measured(&self, metres: f64, small: bool) -> Option<Measured> {
        if !metres.is_finite() || metres < 0.0 {
            return None;
        }
        let [centimetre, inch] = self.locale.small_units;
        let [metre, foot, step] = self.locale.units;
        let whole = |n: f64, unit| Measured {
            tenths: n.round().max(1.0) as u64 * 10,
            unit,
        };
        let tenths = |n: f64, unit| Measured {
            tenths: (n * 10.0).round() as u64,
            unit,
        };
        Some(match self.units {
            Units::Feet if small && metres < FOOT_M => whole(metres / FOOT_M * 12.0, inch),
            Units::Feet => tenths(metres / FOOT_M, foot),
            Units::Steps => Measured {
                tenths: ((metres / self.step_m * 10.0).round() as u64).max(1),
                unit: step,
            },
            Units::Metres if metres < 1.0 => whole(metres * 100.0, centimetre),
            Units::Metres => tenths(metres, metre),
        })
    }

    fn write_measured(&self, out: &mut impl fmt::Write, m: Measured) -> fmt::Result {
        let (whole, tenth) = (m.tenths / 10, m.tenths % 10);
        write!(out, "{whole}")?;
        if tenth != 0 {
            write!(out, "{}{tenth}", self.locale.decimal)?;
        }
        let (one, many) = m.unit;
        write!(out, " {}", if m.tenths == 10 { one } else { many })
    }

    /// Writes a measured length in the user's units and language, small ones in small units:
    /// "2.4 metres", "46 centimetres", "7.9 feet", "3 inches", "3.4 steps" (`metres`: the
    /// length in metres).
    ///
    /// # Errors
    /// [`fmt::Error`] for a length that is not finite or is negative (nothing is written), or
    /// from `out`.
    pub fn write_length(&self, out: &mut impl fmt::Write, metres: f64) -> fmt::Result {
        let m = self.measured(metres, true).ok_or(fmt::Error)?;
        self.write_measured(out, m)
    }

    /// Writes a single-shot distance with its uncertainty: "2.4 metres, give or take 10
    /// centimetres"; "7.9 feet, give or take 4 inches" (`distance_m`, `sigma_m`: metres; an
    /// uncertainty is said as at least a centimetre).
    ///
    /// # Errors
    /// [`fmt::Error`] for a distance or uncertainty that is not finite or is negative (nothing
    /// is written), or from `out`.
    pub fn write_measurement(
        &self,
        out: &mut impl fmt::Write,
        distance_m: f64,
        sigma_m: f64,
    ) -> fmt::Result {
        let distance = self.measured(distance_m, false).ok_or(fmt::Error)?;
        let sigma = self
            .measured(
                if sigma_m >= 0.0 {
                    sigma_m.max(0.01)
                } else {
                    sigma_m
                },
                true,
            )
            .ok_or(fmt::Error)?;
        self.write_measured(out, distance)?;
        out.write_str(self.locale.give_or_take)?;
        self.write_measured(out, sigma)
    }
}

/// A text buffer a phrase can be written into.
pub trait PhraseBuffer: fmt::Write {
    /// Empties it.
    fn clear(&mut self);
}

impl PhraseBuffer for String {
    fn clear(&mut self) {
        String::clear(self);
    }
}

/// Bytes a [`Phrase`] holds.
const PHRASE_BYTES: usize = 96;

/// A short text held inline (no allocation), serialized as a string: one obstacle's phrase.
#[derive(Clone, Copy, PartialEq, Eq)]
pub struct Phrase {
    bytes: [u8; PHRASE_BYTES],
    len: usize,
}

impl Default for Phrase {
    fn default() -> Self {
        Self {
            bytes: [0; PHRASE_BYTES],
            len: 0,
        }
    }
}

impl Phrase {
    /// The text.
    #[must_use]
    pub fn as_str(&self) -> &str {
        // Only whole UTF-8 strings are ever copied in (see `write_str`).
        std::str::from_utf8(&self.bytes[..self.len]).unwrap_or_default()
    }
}

impl fmt::Debug for Phrase {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(self.as_str(), f)
    }
}

impl fmt::Write for Phrase {
    /// Appends `s`, or as much of it as fits, cut at a character boundary.
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let room = PHRASE_BYTES - self.len;
        let mut take = s.len().min(room);
        while !s.is_char_boundary(take) {
            take -= 1;
        }
        self.bytes[self.len..self.len + take].copy_from_slice(&s.as_bytes()[..take]);
        self.len += take;
        Ok(())
    }
}

impl PhraseBuffer for Phrase {
    fn clear(&mut self) {
        self.len = 0;
    }
}

impl Serialize for Phrase {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.as_str())
    }
}

#[cfg(test)]
mod tests {
    use std::fmt::Write as _;

    use super::*;

    fn say(w: &Wording, label: Option<&str>, d: f64, b: f64) -> String {
        let mut s = String::new();
        w.write_phrase(&mut s, label, d, b);
        s
    }

    const METRES: Wording = Wording {
        locale: EN,
        units: Units::Metres,
        directions: DirectionStyle::Sides,
        step_m: 0.7,
    };

    #[test]
    fn metres_as_people_say_them() {
        assert_eq!(
            say(&METRES, None, 2.5, 0.0),
            "Obstacle, about 2 and a half metres, ahead"
        );
        assert_eq!(
            say(&METRES, None, 1.04, -20.0),
            "Obstacle, about 1 metre, left"
        );
        assert_eq!(
            say(&METRES, Some("Person"), 0.6, 30.0),
            "Person, under 1 metre, right"
        );
        assert_eq!(
            say(&METRES, Some("Car"), 7.3, 0.0),
            "Car, about 7 metres, ahead"
        );
        assert_eq!(
            say(&METRES, None, 2.24, 0.0),
            "Obstacle, about 2 metres, ahead"
        );
    }

    #[test]
    fn the_distance_said_in_each_unit() {
        let said = |d: f64, units: Units| spoken(d, units, 0.7).said_m(units, 0.7);
        assert_eq!(said(2.26, Units::Metres), 2.5);
        assert_eq!(said(6.4, Units::Metres), 6.0);
        assert_eq!(said(0.7, Units::Metres), 0.0);
        assert!((said(2.0, Units::Feet) - 7.0 * FOOT_M).abs() < 1e-12);
        assert_eq!(said(0.7, Units::Feet), 0.0);
        assert!((said(2.1, Units::Steps) - 2.1).abs() < 1e-12);
    }

    #[test]
    fn feet_steps_and_clock_hours() {
        let feet = Wording {
            units: Units::Feet,
            ..METRES
        };
        assert_eq!(say(&feet, None, 2.0, 0.0), "Obstacle, about 7 feet, ahead");
        assert_eq!(say(&feet, None, 0.5, 0.0), "Obstacle, under 3 feet, ahead");
        assert_eq!(say(&feet, None, 9.0, 0.0), "Obstacle, about 30 feet, ahead");
        let steps = Wording {
            units: Units::Steps,
            step_m: 0.7,
            ..METRES
        };
        assert_eq!(
            say(&steps, None, 2.1, 0.0),
            "Obstacle, about 3 steps, ahead"
        );
        assert_eq!(say(&steps, None, 0.3, 0.0), "Obstacle, under 1 step, ahead");
        let clock = Wording {
            directions: DirectionStyle::Clock,
            ..METRES
        };
        assert_eq!(
            say(&clock, None, 3.0, -20.0),
            "Obstacle, about 3 metres, 11 o'clock"
        );
        assert_eq!(clock_hour(0.0), 12);
        assert_eq!(clock_hour(44.0), 1);
        assert_eq!(clock_hour(-60.0), 10);
        assert_eq!(clock_hour(61.0), 2);
    }

    #[test]
    fn german() {
        let de = Wording {
            locale: DE,
            ..METRES
        };
        assert_eq!(
            say(&de, Some("Car"), 2.5, 0.0),
            "Auto, etwa 2,5 Meter, geradeaus"
        );
        assert_eq!(
            say(&de, None, 0.5, -30.0),
            "Hindernis, unter 1 Meter, links"
        );
        let clock = Wording {
            directions: DirectionStyle::Clock,
            ..de
        };
        assert_eq!(
            say(&clock, None, 3.0, 30.0),
            "Hindernis, etwa 3 Meter, auf 1 Uhr"
        );
        assert_eq!(Locale::by_tag("DE"), Some(DE));
        assert_eq!(Locale::by_tag("xx"), None);
    }

    #[test]
    fn phrase_buffer_truncates_at_a_character_boundary() {
        let mut p = Phrase::default();
        let long = "ü".repeat(60);
        let _ = p.write_str(&long);
        assert_eq!(p.as_str().chars().count(), 48);
        p.clear();
        METRES.write_phrase(&mut p, None, 2.0, 0.0);
        assert_eq!(p.as_str(), "Obstacle, about 2 metres, ahead");
        assert_eq!(
            serde_json::to_string(&p).unwrap(),
            "\"Obstacle, about 2 metres, ahead\""
        );
    }

    #[test]
    fn measured_lengths_to_a_tenth_in_the_users_units_and_language() {
        let measure = |w: &Wording, d: f64, sigma: f64| {
            let mut s = String::new();
            w.write_measurement(&mut s, d, sigma).map(|()| s)
        };
        let (m, ft, st) = (Units::Metres, Units::Feet, Units::Steps);
        let cases = [
            (m, EN, 2.43, 0.1, "2.4 metres, give or take 10 centimetres"),
            (
                m,
                EN,
                0.46,
                0.004,
                "46 centimetres, give or take 1 centimetre",
            ),
            (m, EN, 1.02, 1.3, "1 metre, give or take 1.3 metres"),
            (m, EN, 3.0, 0.0, "3 metres, give or take 1 centimetre"),
            (ft, EN, 2.4, 0.1, "7.9 feet, give or take 4 inches"),
            (ft, EN, 2.4, 0.5, "7.9 feet, give or take 1.6 feet"),
            (st, EN, 2.38, 0.07, "3.4 steps, give or take 0.1 steps"),
            (st, EN, 0.7, 0.0, "1 step, give or take 0.1 steps"),
            (m, DE, 2.43, 0.1, "2,4 Meter, plus minus 10 Zentimeter"),
            (ft, DE, 2.4, 0.1, "7,9 Fuß, plus minus 4 Zoll"),
            (st, DE, 2.38, 0.7, "3,4 Schritte, plus minus 1 Schritt"),
        ];
        for (units, locale, d, sigma, want) in cases {
            let w = Wording {
                units,
                locale,
                ..METRES
            };
            assert_eq!(measure(&w, d, sigma).as_deref(), Ok(want), "{d} ± {sigma}");
        }
        for (d, sigma) in [
            (f64::NAN, 0.1),
            (2.0, f64::INFINITY),
            (-1.0, 0.1),
            (2.0, -0.1),
        ] {
            assert!(measure(&METRES, d, sigma).is_err(), "{d} ± {sigma}");
        }
        let mut baseline = String::new();
        let feet = Wording {
            units: ft,
            ..METRES
        };
        feet.write_length(&mut baseline, 0.07).unwrap();
        assert_eq!(baseline, "3 inches");
    }

    #[test]
    fn nothing_insane_is_ever_said() {
        for d in [f64::NAN, f64::INFINITY, -1.0, 1e300] {
            let s = say(&METRES, None, d, f64::NAN);
            assert!(!s.contains("NaN") && !s.contains("inf"), "{s}");
        }
    }
}
