//! The page's own labels, by key (`ui.…`), in every locale: the headings, buttons, form labels
//! and choices of `index.html`, and the button labels the page changes as a walk, a
//! calibration or an AR session starts and ends. `index.html` names each by its key
//! (`data-say`, or `data-say-label` for an `aria-label`), and `web/js/page-words.js` puts the
//! user's language in place; the English in `index.html` is what shows before it runs.
//!
//! A label may hold `{range}`, the range of the setting its element names in `data-say-range`
//! ("2 to 30", in the locale's words).

use super::{m, Message};

/// Every label of the page.
pub const LABELS: &[Message] = &[
    m(
        "ui.title",
        "Sightline: spoken obstacle warnings",
        "Sightline: gesprochene Hinderniswarnungen",
    ),
    // The first-run choice.
    m(
        "ui.firstRunHeading",
        "How should Sightline tell you about obstacles?",
        "Wie soll Sightline Ihnen Hindernisse melden?",
    ),
    m(
        "ui.firstRunChoose",
        "Choose one of the three. You can change it later under Settings, at the bottom of the page.",
        "Wählen Sie eine der drei Möglichkeiten. Sie können das später unter „Einstellungen“ ändern, unten auf der Seite.",
    ),
    m("ui.choiceVoice", "App voice", "Stimme der App"),
    m(
        "ui.choiceVoiceNote",
        "Sightline speaks warnings in its own voice. Best if you do not use a screen reader.",
        "Sightline spricht die Warnungen mit eigener Stimme. Am besten, wenn Sie keinen Bildschirmleser nutzen.",
    ),
    m("ui.choiceReader", "My screen reader", "Mein Bildschirmleser"),
    m(
        "ui.choiceReaderNote",
        "For VoiceOver or TalkBack: your screen reader says the warnings and Sightline's own voice stays silent, so two voices never talk at once.",
        "Für VoiceOver oder TalkBack: Ihr Bildschirmleser sagt die Warnungen, und die Stimme von Sightline schweigt, damit nie zwei Stimmen zugleich sprechen.",
    ),
    m("ui.choiceTones", "Tones and vibration", "Töne und Vibration"),
    m(
        "ui.choiceTonesNote",
        "Beeps that quicken as something gets closer, a sharp high tone when it is very close, and vibration where the phone has it. Sightline speaks only when something fails or when you ask.",
        "Pieptöne, die schneller werden, je näher etwas kommt, ein scharfer hoher Ton, wenn es sehr nah ist, und Vibration, wo das Telefon sie hat. Sightline spricht nur, wenn etwas ausfällt oder wenn Sie fragen.",
    ),
    // A walk's controls and status.
    m(
        "ui.hint",
        "Hold the phone upright at chest height with the camera facing ahead. Sightline tells you how far obstacles are. Tap Start to begin, and again to stop.",
        "Halten Sie das Telefon aufrecht in Brusthöhe, die Kamera nach vorn. Sightline sagt Ihnen, wie weit Hindernisse entfernt sind. Tippen Sie auf Start, um zu beginnen, und noch einmal, um aufzuhören.",
    ),
    m("ui.start", "Start", "Start"),
    m("ui.stop", "Stop", "Stopp"),
    m("ui.controls", "While walking", "Beim Gehen"),
    m("ui.repeat", "Repeat", "Wiederholen"),
    m("ui.ahead", "What's ahead?", "Was ist vorn?"),
    m("ui.hush", "Quiet", "Ruhe"),
    m(
        "ui.keys",
        "Keys: S start or stop, R repeat, A what's ahead, Escape or Q quiet.",
        "Tasten: S Start oder Stopp, R Wiederholen, A was ist vorn, Escape oder Q Ruhe.",
    ),
    m("ui.statusHeading", "Status", "Status"),
    m(
        "ui.linkKeep",
        "Keep these settings on this phone",
        "Diese Einstellungen auf diesem Telefon behalten",
    ),
    // Settings.
    m("ui.settings", "Settings", "Einstellungen"),
    m(
        "ui.outputLegend",
        "Warnings reach me through",
        "Warnungen erreichen mich über",
    ),
    m("ui.outputVoice", "the app's voice", "die Stimme der App"),
    m("ui.outputReader", "my screen reader", "meinen Bildschirmleser"),
    m(
        "ui.outputTones",
        "tones and vibration only",
        "nur Töne und Vibration",
    ),
    m(
        "ui.tonesWithSpeech",
        "Tones and vibration with speech",
        "Töne und Vibration zur Sprache",
    ),
    m(
        "ui.setRepeat",
        "Repeat an unchanged warning after (seconds, {range})",
        "Eine unveränderte Warnung wiederholen nach (Sekunden, {range})",
    ),
    m(
        "ui.setWarn",
        "Warn of obstacles nearer than (metres)",
        "Vor Hindernissen warnen, die näher sind als (Meter)",
    ),
    m(
        "ui.setClose",
        "Warn urgently nearer than (metres)",
        "Dringend warnen, wenn näher als (Meter)",
    ),
    m("ui.setDirections", "Directions", "Richtungen"),
    m(
        "ui.directionsSides",
        "left, ahead, right",
        "links, vorn, rechts",
    ),
    m(
        "ui.directionsClock",
        "clock face, 10 to 2 o'clock",
        "Zifferblatt, 10 bis 2 Uhr",
    ),
    m("ui.setUnits", "Units", "Einheiten"),
    m("ui.unitsMetres", "metres", "Meter"),
    m("ui.unitsFeet", "feet", "Fuß"),
    m("ui.unitsSteps", "steps", "Schritte"),
    m(
        "ui.setStep",
        "My step, for distances in steps (metres)",
        "Meine Schrittlänge, für Entfernungen in Schritten (Meter)",
    ),
    m("ui.setVerbosity", "Warnings say", "Warnungen sagen"),
    m(
        "ui.verbosityNumbers",
        "the distance in numbers",
        "die Entfernung in Zahlen",
    ),
    m("ui.verbosityBands", "near or very close", "nah oder sehr nah"),
    m("ui.verbosityTones", "nothing: tones only", "nichts: nur Töne"),
    m(
        "ui.setLanguage",
        "Language of the warnings",
        "Sprache der Warnungen",
    ),
    m(
        "ui.setRate",
        "Speech rate ({range}, slow to fast)",
        "Sprechtempo ({range}, langsam bis schnell)",
    ),
    m("ui.setVoice", "Voice", "Stimme"),
    m(
        "ui.voiceDefault",
        "the browser's default voice",
        "die Standardstimme des Browsers",
    ),
    m(
        "ui.haptics",
        "Vibration with the tones",
        "Vibration zu den Tönen",
    ),
    m(
        "ui.resetAll",
        "Reset all settings",
        "Alle Einstellungen zurücksetzen",
    ),
    // The calibration and the camera height.
    m("ui.calibration", "Calibrate the camera", "Die Kamera kalibrieren"),
    m(
        "ui.calibHint",
        "For accurate distances. Stand a card or a sheet of paper upright against a darker background, facing the camera, measure the distance from the camera to it, and enter it below. Then tap Begin: Sightline says whether it sees the object, and takes five shots by itself while you hold the phone still.",
        "Für genaue Entfernungen. Stellen Sie eine Karte oder ein Blatt Papier aufrecht vor einen dunkleren Hintergrund, der Kamera zugewandt, messen Sie die Entfernung von der Kamera bis dorthin und geben Sie sie unten ein. Tippen Sie dann auf „Kalibrierung beginnen“: Sightline sagt, ob es das Objekt sieht, und macht selbst fünf Aufnahmen, während Sie das Telefon still halten.",
    ),
    m("ui.calibObject", "Reference object", "Bezugsobjekt"),
    m(
        "ui.objectCard",
        "bank or ID card, 85.6 millimetres wide",
        "Bank- oder Ausweiskarte, 85,6 Millimeter breit",
    ),
    m(
        "ui.objectA4",
        "A4 sheet, 297 millimetres long",
        "A4-Blatt, 297 Millimeter lang",
    ),
    m(
        "ui.objectLetter",
        "US letter sheet, 279.4 millimetres long",
        "US-Letter-Blatt, 279,4 Millimeter lang",
    ),
    m(
        "ui.objectCustom",
        "another rectangle: I enter its longer side",
        "ein anderes Rechteck: Ich gebe seine längere Seite ein",
    ),
    m(
        "ui.calibCustom",
        "Longer side of my rectangle (millimetres)",
        "Längere Seite meines Rechtecks (Millimeter)",
    ),
    m(
        "ui.calibDistance",
        "Distance from the camera to the object (metres)",
        "Entfernung von der Kamera zum Objekt (Meter)",
    ),
    m("ui.calibBegin", "Begin calibration", "Kalibrierung beginnen"),
    m("ui.calibStop", "Stop calibration", "Kalibrierung beenden"),
    m(
        "ui.calibCheckDistance",
        "Check: the object's new distance (metres)",
        "Prüfung: die neue Entfernung des Objekts (Meter)",
    ),
    m(
        "ui.calibCheck",
        "Check the calibration",
        "Die Kalibrierung prüfen",
    ),
    m("ui.heightHeading", "Camera height", "Kamerahöhe"),
    m(
        "ui.heightEntered",
        "Height of the camera above the floor (metres)",
        "Höhe der Kamera über dem Boden (Meter)",
    ),
    m("ui.heightSave", "Save this height", "Diese Höhe speichern"),
    m(
        "ui.heightBody",
        "Or: my body height (metres)",
        "Oder: meine Körpergröße (Meter)",
    ),
    m("ui.heightHold", "I hold the phone at", "Ich halte das Telefon in"),
    m("ui.holdChest", "chest height", "Brusthöhe"),
    m("ui.holdEye", "eye height", "Augenhöhe"),
    m("ui.holdWaist", "waist height", "Hüfthöhe"),
    m(
        "ui.heightBodySave",
        "Work it out from my body height",
        "Aus meiner Körpergröße berechnen",
    ),
    m(
        "ui.heightMark",
        "Or: aim the centre of the view at a mark on the floor this far ahead of the phone (metres)",
        "Oder: Richten Sie die Bildmitte auf eine Markierung am Boden, so weit vor dem Telefon (Meter)",
    ),
    m(
        "ui.heightAim",
        "Record an aim: hold still for 2 seconds",
        "Eine Ausrichtung aufnehmen: 2 Sekunden still halten",
    ),
    m(
        "ui.heightAimsSave",
        "Work it out from my aims",
        "Aus meinen Ausrichtungen berechnen",
    ),
    // The other ways to measure a distance.
    m(
        "ui.methods",
        "More ways to measure a distance",
        "Weitere Wege, eine Entfernung zu messen",
    ),
    m("ui.arDistance", "AR distance", "AR-Entfernung"),
    m("ui.arEnd", "End AR distance", "AR-Entfernung beenden"),
    m(
        "ui.arChecking",
        "Checking whether this phone supports AR…",
        "Prüfe, ob dieses Telefon AR unterstützt …",
    ),
    m(
        "ui.stereoHeading",
        "Distance from two pictures",
        "Entfernung aus zwei Bildern",
    ),
    m(
        "ui.stereoHint",
        "Take two pictures of a brightly coloured object: the second with the phone moved straight to the right, facing the same way. Measure how far you moved it.",
        "Machen Sie zwei Bilder eines kräftig gefärbten Objekts: das zweite mit dem Telefon gerade nach rechts verschoben, in dieselbe Richtung gewandt. Messen Sie, wie weit Sie es verschoben haben.",
    ),
    m("ui.stereoLeft", "Left picture", "Linkes Bild"),
    m("ui.stereoRight", "Right picture", "Rechtes Bild"),
    m(
        "ui.stereoBaseline",
        "How far the phone moved between them (metres)",
        "Wie weit das Telefon dazwischen verschoben wurde (Meter)",
    ),
    m("ui.stereoColour", "Colour of the object", "Farbe des Objekts"),
    m(
        "ui.stereoMeasure",
        "Measure from the two pictures",
        "Aus den zwei Bildern messen",
    ),
    m(
        "ui.twoShotHeading",
        "Or take both pictures with this phone",
        "Oder beide Bilder mit diesem Telefon aufnehmen",
    ),
    m(
        "ui.twoShotHint",
        "Uses the distance and colour above. Hold the phone upright facing the object. After the first picture, slide the phone straight to the right by that distance without turning it: Sightline checks that it did not turn.",
        "Nutzt die Entfernung und die Farbe oben. Halten Sie das Telefon aufrecht, dem Objekt zugewandt. Schieben Sie es nach dem ersten Bild um diese Entfernung gerade nach rechts, ohne es zu drehen: Sightline prüft, dass es sich nicht gedreht hat.",
    ),
    m("ui.twoShotFirst", "Take the first picture", "Das erste Bild aufnehmen"),
    m(
        "ui.twoShotSecond",
        "Take the second picture",
        "Das zweite Bild aufnehmen",
    ),
];

/// Labels whose words are the same in every locale ("Start", "Status").
pub const SAME_IN_EVERY_LOCALE: &[&str] = &["ui.start", "ui.statusHeading"];
