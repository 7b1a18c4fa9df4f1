//! The page's own messages, by key, in every locale of [`crate::phrase::LOCALES`]: starting and
//! stopping, every failure and recovery of a walk, the channel, "Path clear.", "what's ahead?"
//! and its answers; the stereo pair, the two-shot pictures, the AR anchor, the known-width
//! calibration and the camera height; what an error is, by its name. The page's labels are in
//! [`labels`]. The warnings themselves, and measured lengths, are worded by [`crate::phrase`].
//! The page reads
//! these as `web/js/messages.js`, which `tests/page_tables.rs` generates (`REGENERATE=1`) and
//! fails on when stale, and looks each text up by its key in the user's language.
//!
//! A text may hold `{name}` placeholders the page fills in: `{n}` a number; `{colour}` a colour's
//! word (a `colour…` message); `{distance}`, `{baseline}`, `{sigma}` a length in the core's words
//! ([`crate::phrase::Wording::write_measurement`]); `{the}`, `{The}`, `{No}` a calibration
//! object's forms (`card…`, `sheet…`, `rectangle…`); numbers with the locale's `decimalPoint`;
//! `{error}` an error's text. Both languages of a message hold the same placeholders.

mod labels;

pub use labels::{LABELS, SAME_IN_EVERY_LOCALE};

/// One message in every language.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Message {
    /// Its key ("starting").
    pub key: &'static str,
    /// English.
    pub en: &'static str,
    /// German.
    pub de: &'static str,
}

/// Shorthand for the table below.
const fn m(key: &'static str, en: &'static str, de: &'static str) -> Message {
    Message { key, en, de }
}

/// Every message of the page.
pub const MESSAGES: &[Message] = &[
    // A walk: its start, its state, what stops it and what brings it back.
    m("starting", "Starting Sightline.", "Sightline startet."),
    m("startingState", "Starting…", "Startet …"),
    m(
        "detectorTime",
        "Object detector: {n} ms a frame.",
        "Objekterkennung: {n} ms pro Bild.",
    ),
    m(
        "running",
        "Running. Hold the phone upright, camera facing ahead.",
        "Läuft. Halten Sie das Telefon aufrecht, die Kamera nach vorn.",
    ),
    m(
        "noCamera",
        "No camera found. Playing the sample recording: its warnings are not about your surroundings.",
        "Keine Kamera gefunden. Die Beispielaufnahme läuft: Ihre Warnungen betreffen nicht Ihre Umgebung.",
    ),
    m(
        "sampleAsked",
        "Playing the sample recording, as the link asks: its warnings are not about your surroundings.",
        "Die Beispielaufnahme läuft, wie der Link es verlangt: Ihre Warnungen betreffen nicht Ihre Umgebung.",
    ),
    m(
        "denied",
        "Camera permission refused. Sightline cannot warn of obstacles without the camera. Allow the camera for this page, then tap Start.",
        "Kamerazugriff verweigert. Ohne Kamera kann Sightline nicht vor Hindernissen warnen. Erlauben Sie die Kamera für diese Seite und tippen Sie dann auf Start.",
    ),
    m(
        "cameraFailed",
        "The camera could not start, so Sightline cannot warn of obstacles. Close other apps that use the camera, then tap Start.",
        "Die Kamera konnte nicht starten, daher kann Sightline nicht vor Hindernissen warnen. Schließen Sie andere Apps, die die Kamera nutzen, und tippen Sie dann auf Start.",
    ),
    m(
        "cameraStopped",
        "The camera stopped: there are no warnings now. Sightline will say when it works again.",
        "Die Kamera hat aufgehört: Jetzt gibt es keine Warnungen. Sightline sagt, wenn sie wieder geht.",
    ),
    m(
        "cameraBlack",
        "The camera sees only black: there are no warnings now. Check that nothing covers it.",
        "Die Kamera sieht nur Schwarz: Jetzt gibt es keine Warnungen. Prüfen Sie, ob etwas sie verdeckt.",
    ),
    m(
        "cameraBack",
        "Camera working again: warnings are back.",
        "Die Kamera geht wieder: Die Warnungen sind zurück.",
    ),
    m(
        "motionDenied",
        "Motion permission refused, so Sightline cannot measure distances and will not warn. Allow motion access for this site, then tap Start again.",
        "Bewegungszugriff verweigert, daher kann Sightline keine Entfernungen messen und warnt nicht. Erlauben Sie den Bewegungszugriff für diese Seite und tippen Sie dann erneut auf Start.",
    ),
    m(
        "noPose",
        "No orientation from the phone's motion sensors, so Sightline cannot measure distances and will not warn. It will say when they work again.",
        "Die Bewegungssensoren des Telefons liefern keine Lage, daher kann Sightline keine Entfernungen messen und warnt nicht. Es sagt, wenn sie wieder gehen.",
    ),
    m(
        "poseBack",
        "Motion sensors working again: distances are back.",
        "Die Bewegungssensoren gehen wieder: Die Entfernungen sind zurück.",
    ),
    m(
        "uncalibrated",
        "Distances use a default camera setting; calibrate for accuracy.",
        "Die Entfernungen nutzen eine Standard-Kameraeinstellung; kalibrieren Sie für mehr Genauigkeit.",
    ),
    m(
        "stalled",
        "Obstacle detection stopped. Restarting.",
        "Die Hinderniserkennung hat aufgehört. Sie startet neu.",
    ),
    m(
        "crashed",
        "Obstacle detection stopped after an error. Restarting.",
        "Die Hinderniserkennung hat nach einem Fehler aufgehört. Sie startet neu.",
    ),
    m(
        "gaveUp",
        "Obstacle detection failed and has stopped: there are no warnings now. Tap Start to try again.",
        "Die Hinderniserkennung ist ausgefallen und hat aufgehört: Jetzt gibt es keine Warnungen. Tippen Sie auf Start, um es erneut zu versuchen.",
    ),
    m(
        "slow",
        "Obstacle detection is slow on this phone: warnings may come late.",
        "Die Hinderniserkennung ist auf diesem Telefon langsam: Warnungen können spät kommen.",
    ),
    m(
        "tonesPaused",
        "The phone paused the sound, so there are no tones now. Tap the screen to bring them back.",
        "Das Telefon hat den Ton angehalten, daher gibt es jetzt keine Töne. Tippen Sie auf den Bildschirm, um sie zurückzuholen.",
    ),
    m("tonesBack", "Tones working again.", "Die Töne gehen wieder."),
    m("stopped", "Sightline stopped.", "Sightline ist beendet."),
    m(
        "hidden",
        "Sightline paused: no warnings while the screen is off or another app is in front.",
        "Sightline pausiert: Keine Warnungen, solange der Bildschirm aus ist oder eine andere App im Vordergrund ist.",
    ),
    m("visible", "Sightline running again.", "Sightline läuft wieder."),
    m(
        "noWakeLock",
        "This phone may turn the screen off, and that pauses Sightline: set a longer screen timeout.",
        "Dieses Telefon schaltet den Bildschirm vielleicht aus, und das pausiert Sightline: Stellen Sie eine längere Bildschirmzeit ein.",
    ),
    m(
        "sampleFailed",
        "The sample recording could not be loaded, so there is nothing to play.",
        "Die Beispielaufnahme konnte nicht geladen werden, daher gibt es nichts abzuspielen.",
    ),
    m(
        "unclean",
        "Sightline stopped unexpectedly during the last walk, and gave no warnings after that. Tap Start to begin again.",
        "Sightline hat beim letzten Gang unerwartet aufgehört und danach nicht mehr gewarnt. Tippen Sie auf Start, um neu zu beginnen.",
    ),
    m("offlineReady", "Ready to work offline.", "Bereit für die Nutzung ohne Netz."),
    m(
        "updated",
        "Sightline was updated to a new version.",
        "Sightline wurde auf eine neue Version aktualisiert.",
    ),
    m(
        "detectorOut",
        "The object detector could not run on this phone: warnings still come, but will not name objects or find far ones.",
        "Die Objekterkennung läuft auf diesem Telefon nicht: Warnungen kommen weiter, nennen aber keine Objekte und finden keine fernen.",
    ),
    m(
        "detectorSlow",
        "The object detector is too slow on this phone to keep up: warnings still come, but seldom name objects.",
        "Die Objekterkennung ist auf diesem Telefon zu langsam: Warnungen kommen weiter, nennen aber selten Objekte.",
    ),
    m(
        "noRoomForDetector",
        "There is not enough storage on this phone to keep the object detector for offline use: without a network, warnings will not name objects.",
        "Auf diesem Telefon ist nicht genug Speicher, um die Objekterkennung ohne Netz bereitzuhalten: Ohne Netz nennen Warnungen keine Objekte.",
    ),
    // The channel, as chosen.
    m(
        "channelVoice",
        "Warnings will be spoken in the app's voice.",
        "Warnungen werden mit der Stimme der App gesprochen.",
    ),
    m(
        "channelReader",
        "Warnings will go to your screen reader.",
        "Warnungen gehen an Ihren Bildschirmleser.",
    ),
    m(
        "channelTones",
        "Warnings will come as tones and vibration.",
        "Warnungen kommen als Töne und Vibration.",
    ),
    // The feedback's own words.
    m("clear", "Path clear.", "Weg frei."),
    m(
        "pointAhead",
        "Point the camera ahead.",
        "Richten Sie die Kamera nach vorn.",
    ),
    m(
        "speechFailed",
        "The app's voice is not working. Warnings now come as tones and vibration, and as text for a screen reader.",
        "Die Stimme der App geht nicht. Warnungen kommen jetzt als Töne und Vibration und als Text für einen Bildschirmleser.",
    ),
    m(
        "nothingYet",
        "Nothing has been said yet.",
        "Es wurde noch nichts gesagt.",
    ),
    // "What's ahead?"
    m(
        "aheadNotRunning",
        "Sightline is not running. Tap Start to begin.",
        "Sightline läuft nicht. Tippen Sie auf Start, um zu beginnen.",
    ),
    m(
        "aheadNoView",
        "No recent view: obstacle detection is not running right now.",
        "Kein aktuelles Bild: Die Hinderniserkennung läuft gerade nicht.",
    ),
    m(
        "aheadNoPose",
        "Distances unavailable: no orientation from the motion sensors.",
        "Keine Entfernungen: Die Bewegungssensoren liefern keine Lage.",
    ),
    m(
        "aheadNothing",
        "Nothing detected in view.",
        "Nichts im Blickfeld erkannt.",
    ),
    m("aheadMore", "And {n} more.", "Und {n} weitere."),
    // The stereo pair (two photos).
    m(
        "stereoMissing",
        "Choose a left and a right picture first.",
        "Wählen Sie zuerst ein linkes und ein rechtes Bild.",
    ),
    m(
        "stereoBaseline",
        "Enter the distance between the two pictures, in metres, between 1 centimetre and 2 metres.",
        "Geben Sie den Abstand zwischen den beiden Bildern in Metern ein, zwischen 1 Zentimeter und 2 Metern.",
    ),
    m(
        "stereoSizes",
        "The two pictures are not the same size: take both with the same camera and settings.",
        "Die beiden Bilder sind nicht gleich groß: Nehmen Sie beide mit derselben Kamera und denselben Einstellungen auf.",
    ),
    m(
        "stereoUnreadable",
        "A picture could not be read. Choose a photo file.",
        "Ein Bild konnte nicht gelesen werden. Wählen Sie eine Fotodatei.",
    ),
    m(
        "stereoNotFound",
        "No {colour} object found in both pictures. Choose the object's colour, or take pictures where it stands out.",
        "Kein Objekt in {colour} in beiden Bildern gefunden. Wählen Sie die Farbe des Objekts, oder nehmen Sie Bilder auf, in denen es sich abhebt.",
    ),
    m(
        "stereoSwapped",
        "The object does not shift the right way: the pictures may be swapped, or the object is too far for this baseline.",
        "Das Objekt verschiebt sich nicht in die richtige Richtung: Die Bilder sind vielleicht vertauscht, oder das Objekt ist für diesen Abstand zu weit entfernt.",
    ),
    m("stereoMeasuring", "Measuring.", "Messung läuft."),
    m(
        "stereoDefaultCamera",
        "This uses a default camera setting; calibrate for accuracy.",
        "Dies nutzt eine Standard-Kameraeinstellung; kalibrieren Sie für mehr Genauigkeit.",
    ),
    m(
        "stereoDistance",
        "The {colour} object is {distance} away.",
        "Das Objekt in {colour} ist {distance} entfernt.",
    ),
    m(
        "stereoFailed",
        "The distance could not be measured ({error}).",
        "Die Entfernung konnte nicht gemessen werden ({error}).",
    ),
    m("colourRed", "red", "Rot"),
    m("colourYellow", "yellow", "Gelb"),
    m("colourGreen", "green", "Grün"),
    m("colourBlue", "blue", "Blau"),
    // Two pictures with one camera, slid sideways.
    m(
        "twoShotTakingFirst",
        "Taking the first picture. Hold still.",
        "Das erste Bild wird aufgenommen. Halten Sie still.",
    ),
    m(
        "twoShotFirst",
        "First picture taken. Slide the phone {baseline} straight to the right, keep it facing the same way, then tap Take the second picture.",
        "Erstes Bild aufgenommen. Schieben Sie das Telefon {baseline} gerade nach rechts, lassen Sie es in dieselbe Richtung zeigen, und tippen Sie dann auf „Take the second picture“.",
    ),
    m(
        "twoShotTakingSecond",
        "Taking the second picture. Hold still.",
        "Das zweite Bild wird aufgenommen. Halten Sie still.",
    ),
    m(
        "twoShotNeedFirst",
        "Take the first picture first.",
        "Nehmen Sie zuerst das erste Bild auf.",
    ),
    m(
        "twoShotPaused",
        "Obstacle warnings stopped while you take the pictures.",
        "Die Hinderniswarnungen sind angehalten, während Sie die Bilder aufnehmen.",
    ),
    m(
        "twoShotCamera",
        "The camera could not start, so no picture was taken.",
        "Die Kamera konnte nicht starten, daher wurde kein Bild aufgenommen.",
    ),
    m(
        "twoShotBaseline",
        "Enter how far you will slide the phone, in metres, between 1 centimetre and 2 metres.",
        "Geben Sie ein, wie weit Sie das Telefon verschieben, in Metern, zwischen 1 Zentimeter und 2 Metern.",
    ),
    m("twoShotSteady", "Second picture taken.", "Zweites Bild aufgenommen."),
    m(
        "twoShotTurned",
        "The phone turned. Keep it facing the same way, slide it sideways, and take the second picture again.",
        "Das Telefon hat sich gedreht. Lassen Sie es in dieselbe Richtung zeigen, schieben Sie es seitwärts, und nehmen Sie das zweite Bild noch einmal auf.",
    ),
    m(
        "twoShotNoOrientation",
        "Cannot tell whether the phone turned. Hold it still and try again.",
        "Es lässt sich nicht sagen, ob sich das Telefon gedreht hat. Halten Sie es still und versuchen Sie es noch einmal.",
    ),
    // The AR anchor.
    m(
        "xrUnsupported",
        "AR distance is not supported on this phone.",
        "AR-Entfernung wird auf diesem Telefon nicht unterstützt.",
    ),
    m(
        "xrOffered",
        "Tap AR distance, aim at the floor where the object stands, and tap the screen to place the anchor.",
        "Tippen Sie auf „AR distance“, zielen Sie auf den Boden, wo das Objekt steht, und tippen Sie auf den Bildschirm, um den Anker zu setzen.",
    ),
    m(
        "xrStarted",
        "AR distance started. Aim at the floor where the object stands, then tap the screen.",
        "AR-Entfernung gestartet. Zielen Sie auf den Boden, wo das Objekt steht, und tippen Sie dann auf den Bildschirm.",
    ),
    m(
        "xrNoSurface",
        "No surface found there yet. Move the phone slowly from side to side, then tap again.",
        "Dort wurde noch keine Fläche gefunden. Bewegen Sie das Telefon langsam hin und her, und tippen Sie dann noch einmal.",
    ),
    m("xrEnded", "AR distance ended.", "AR-Entfernung beendet."),
    m(
        "xrPaused",
        "Obstacle warnings stopped while AR distance runs.",
        "Die Hinderniswarnungen sind angehalten, solange die AR-Entfernung läuft.",
    ),
    m(
        "xrFailed",
        "AR distance could not start.",
        "AR-Entfernung konnte nicht starten.",
    ),
    m("xrPlaced", "Anchor placed, {distance}.", "Anker gesetzt, {distance}."),
    m("xrAnchor", "Anchor, {distance}.", "Anker, {distance}."),
    // Numbers the page writes itself.
    m("decimalPoint", ".", ","),
    m("range", "{lo} to {hi}", "{lo} bis {hi}"),
    m("metresExact", "{n} metres", "{n} Meter"),
    // The known-width calibration: the reference object, in the forms the sentences need.
    m("cardThe", "the card", "die Karte"),
    m("cardTheStart", "The card", "Die Karte"),
    m("cardNo", "No card", "Keine Karte"),
    m("sheetThe", "the sheet", "das Blatt"),
    m("sheetTheStart", "The sheet", "Das Blatt"),
    m("sheetNo", "No sheet", "Kein Blatt"),
    m("rectangleThe", "the rectangle", "das Rechteck"),
    m("rectangleTheStart", "The rectangle", "Das Rechteck"),
    m("rectangleNo", "No rectangle", "Kein Rechteck"),
    m(
        "calFound",
        "Found {the}. Hold still.",
        "Gefunden: {the}. Halten Sie still.",
    ),
    m(
        "calTooSmall",
        "{The} is too small in the view: move it closer, and enter the new distance.",
        "{The} ist im Bild zu klein: Gehen Sie näher heran, und geben Sie den neuen Abstand ein.",
    ),
    m(
        "calCutOff",
        "{The} is cut off at the edge: centre it in the view.",
        "{The} ist am Rand abgeschnitten: Rücken Sie das Objekt in die Bildmitte.",
    ),
    m(
        "calTilted",
        "{The} is tilted: hold it flat, facing the camera.",
        "{The} ist gekippt: Halten Sie das Objekt flach, zur Kamera gerichtet.",
    ),
    m(
        "calNotFound",
        "{No} found: stand it against a darker background, in front of the camera.",
        "{No} gefunden: Stellen Sie das Objekt vor einen dunkleren Hintergrund, vor der Kamera.",
    ),
    m(
        "calBegin",
        "Calibrating: hold the phone still, facing the object.",
        "Kalibrierung: Halten Sie das Telefon still, auf das Objekt gerichtet.",
    ),
    m("calStopped", "Calibration stopped.", "Kalibrierung beendet."),
    m(
        "calCameraFailed",
        "The camera could not start, so there is nothing to calibrate with.",
        "Die Kamera konnte nicht starten, daher kann nicht kalibriert werden.",
    ),
    m(
        "calBadDistance",
        "Enter the distance from the camera to the object, {range} metres, then tap Begin again.",
        "Geben Sie den Abstand von der Kamera zum Objekt ein, {range} Meter, und tippen Sie dann noch einmal auf „Begin calibration“.",
    ),
    m(
        "calBadCheckDistance",
        "Enter the object's new distance, {range} metres, then tap Check again.",
        "Geben Sie den neuen Abstand des Objekts ein, {range} Meter, und tippen Sie dann noch einmal auf „Check“.",
    ),
    m(
        "calBadCustom",
        "Enter the longer side of your rectangle in millimetres, 10 to 10000, then tap Begin again.",
        "Geben Sie die längere Seite Ihres Rechtecks in Millimetern ein, 10 bis 10000, und tippen Sie dann noch einmal auf „Begin calibration“.",
    ),
    m(
        "calNoCalibration",
        "There is no calibration to check yet: calibrate first.",
        "Es gibt noch keine Kalibrierung zum Prüfen: Kalibrieren Sie zuerst.",
    ),
    m(
        "calChecking",
        "Checking the calibration. Hold the phone still, facing the object.",
        "Die Kalibrierung wird geprüft. Halten Sie das Telefon still, auf das Objekt gerichtet.",
    ),
    m(
        "calFailed",
        "Calibration failed: {error}.",
        "Kalibrierung fehlgeschlagen: {error}.",
    ),
    m("calShot", "Shot {n} of {total}.", "Aufnahme {n} von {total}."),
    m(
        "calDone",
        "Calibrated from {shots} shots, within about {percent} percent.",
        "Aus {shots} Aufnahmen kalibriert, auf etwa {percent} Prozent genau.",
    ),
    m(
        "calSaved",
        "Saved: it applies when you next tap Start.",
        "Gespeichert: Sie gilt ab dem nächsten Tippen auf Start.",
    ),
    m(
        "calThisVisit",
        "Used for this visit only (this browser keeps no settings): it applies when you next tap Start.",
        "Nur für diesen Besuch (dieser Browser speichert keine Einstellungen): Sie gilt ab dem nächsten Tippen auf Start.",
    ),
    m(
        "calHowToCheck",
        "To check it, place the object at another distance, enter it under Check, and tap Check.",
        "Zum Prüfen stellen Sie das Objekt in einen anderen Abstand, geben ihn unter „Check“ ein und tippen auf „Check“.",
    ),
    m(
        "calChecked",
        "Checked: {measured} measured, {expected} expected.",
        "Geprüft: {measured} gemessen, {expected} erwartet.",
    ),
    m(
        "calCheckGood",
        "Within {n} percent: the calibration is good.",
        "Innerhalb von {n} Prozent: Die Kalibrierung ist gut.",
    ),
    m(
        "calCheckBad",
        "More than {n} percent off: check the distances and calibrate again.",
        "Mehr als {n} Prozent daneben: Prüfen Sie die Abstände und kalibrieren Sie neu.",
    ),
    // The camera height.
    m(
        "heightSaved",
        "Camera height saved: {height}{how}, give or take {sigma}. It applies when you next tap Start.",
        "Kamerahöhe gespeichert: {height}{how}, plus minus {sigma}. Sie gilt ab dem nächsten Tippen auf Start.",
    ),
    m(
        "heightThisVisit",
        "Camera height set for this visit: {height}{how}, give or take {sigma}. It applies when you next tap Start.",
        "Kamerahöhe für diesen Besuch gesetzt: {height}{how}, plus minus {sigma}. Sie gilt ab dem nächsten Tippen auf Start.",
    ),
    m(
        "heightFromBody",
        ", from your body height at {hold}",
        ", aus Ihrer Körpergröße, Telefon auf {hold}",
    ),
    m("holdChest", "chest height", "Brusthöhe"),
    m("holdEye", "eye height", "Augenhöhe"),
    m("holdWaist", "waist height", "Hüfthöhe"),
    m("heightFromAim", ", from 1 floor aim", ", aus 1 Bodenmarke"),
    m("heightFromAims", ", from {n} floor aims", ", aus {n} Bodenmarken"),
    m(
        "heightNotSaved",
        "Camera height not saved: {error}.",
        "Kamerahöhe nicht gespeichert: {error}.",
    ),
    m(
        "heightBad",
        "Enter the camera height, {range} metres, then tap Save again.",
        "Geben Sie die Kamerahöhe ein, {range} Meter, und tippen Sie dann noch einmal auf Speichern.",
    ),
    m(
        "heightBodyBad",
        "Enter your body height, {range} metres, then tap again.",
        "Geben Sie Ihre Körpergröße ein, {range} Meter, und tippen Sie dann noch einmal.",
    ),
    m(
        "heightMarkBad",
        "Enter the floor mark's distance, {range} metres, then tap again.",
        "Geben Sie den Abstand der Bodenmarke ein, {range} Meter, und tippen Sie dann noch einmal.",
    ),
    m(
        "heightSaving",
        "Saving the camera height.",
        "Die Kamerahöhe wird gespeichert.",
    ),
    m(
        "heightWorking",
        "Working out the camera height.",
        "Die Kamerahöhe wird berechnet.",
    ),
    m(
        "aimHold",
        "Hold the centre of the view on the mark, and keep still.",
        "Halten Sie die Bildmitte auf die Marke, und halten Sie still.",
    ),
    m(
        "aimDenied",
        "Motion permission refused, so no aim can be recorded.",
        "Zugriff auf die Bewegungssensoren verweigert, daher kann keine Marke angezielt werden.",
    ),
    m(
        "aimTooFew",
        "Aim not recorded: only {n} readings came from the motion sensors.",
        "Marke nicht aufgezeichnet: Nur {n} Messwerte kamen von den Bewegungssensoren.",
    ),
    m(
        "aimRecorded",
        "Aim {n} recorded. Aim at another mark, or tap Work it out from my aims.",
        "Marke {n} aufgezeichnet. Zielen Sie auf eine weitere Marke, oder tippen Sie auf „Work it out from my aims“.",
    ),
    m(
        "aimNone",
        "Record an aim at a floor mark first.",
        "Zielen Sie zuerst auf eine Bodenmarke.",
    ),    // Settings: each one's name (the schema's keys, `src/settings.rs`), what is wrong with a
    // value, and what became of it.
    m("setting.height", "camera height", "Kamerahöhe"),
    m("setting.hfov", "field of view", "Bildwinkel"),
    m("setting.focal", "focal length", "Brennweite"),
    m("setting.warn", "warning distance", "Warnabstand"),
    m("setting.close", "close-warning distance", "Nahwarnabstand"),
    m("setting.repeat", "repeat interval", "Wiederholungsabstand"),
    m("setting.output", "way warnings reach you", "Weg der Warnungen"),
    m("setting.tones", "tones with speech", "Töne zur Sprache"),
    m("setting.verbosity", "verbosity", "Ausführlichkeit"),
    m("setting.rate", "speech rate", "Sprechtempo"),
    m("setting.voice", "voice", "Stimme"),
    m("setting.haptics", "vibration", "Vibration"),
    m("setting.language", "language", "Sprache"),
    m("setting.directions", "direction style", "Richtungsangabe"),
    m("setting.units", "units", "Einheiten"),
    m("setting.step", "step length", "Schrittlänge"),
    m("setting.source", "source", "Quelle"),
    m("setting.calibration", "camera calibration", "Kamerakalibrierung"),
    m("setting.camera_height", "camera height record", "gespeicherte Kamerahöhe"),
    m(
        "settingNotNumber",
        "{name}: \"{value}\" is not a number from {min} to {max}",
        "{name}: „{value}“ ist keine Zahl von {min} bis {max}",
    ),
    m(
        "settingNotChoice",
        "{name}: \"{value}\" is not one of {choices}",
        "{name}: „{value}“ ist keiner der Werte {choices}",
    ),
    m(
        "settingVoiceLong",
        "{name}: a voice name longer than {n} characters",
        "{name}: ein Stimmenname mit mehr als {n} Zeichen",
    ),
    m("settingBadRecord", "{name}: not a valid record", "{name}: kein gültiger Eintrag"),
    m(
        "settingCloseBeyond",
        "the close-warning distance, {close} m, is beyond the warning distance: using {warn} m",
        "der Nahwarnabstand, {close} m, liegt über dem Warnabstand: verwendet wird {warn} m",
    ),
    m(
        "settingBothFocal",
        "both a field of view and a focal length were given: using the focal length",
        "Bildwinkel und Brennweite wurden beide angegeben: verwendet wird die Brennweite",
    ),
    m("settingIgnored", "Setting ignored: {problem}.", "Einstellung ignoriert: {problem}."),
    m("ready", "Ready.", "Bereit."),
    m("tapStart", "Tap Start.", "Tippen Sie auf Start."),
    m(
        "someIgnored",
        "Some settings were ignored: {problems}.",
        "Einige Einstellungen wurden ignoriert: {problems}.",
    ),
    m(
        "storedInvalid",
        "The stored {name} was not valid ({value}), so it was reset to its default ({default}).",
        "Die gespeicherte Einstellung „{name}“ war ungültig ({value}) und wurde auf ihren Standardwert ({default}) zurückgesetzt.",
    ),
    m(
        "storedDamaged",
        "The stored {name} was damaged, so it was reset to its default ({default}).",
        "Die gespeicherte Einstellung „{name}“ war beschädigt und wurde auf ihren Standardwert ({default}) zurückgesetzt.",
    ),
    m(
        "storedBeyondWarn",
        "The stored {name} was beyond the warning distance, so it was reset to its default ({default}).",
        "Die gespeicherte Einstellung „{name}“ lag über dem Warnabstand und wurde auf ihren Standardwert ({default}) zurückgesetzt.",
    ),
    m("defaultNone", "none", "keiner"),
    m("defaultBrowser", "the browser's default", "der des Browsers"),
    m(
        "storeUnreadable",
        "The stored settings could not be read, so every setting was reset to its default.",
        "Die gespeicherten Einstellungen konnten nicht gelesen werden, daher wurde jede Einstellung auf ihren Standardwert zurückgesetzt.",
    ),
    m(
        "storeNewer",
        "The stored settings come from a newer version of Sightline, so every setting was reset to its default.",
        "Die gespeicherten Einstellungen stammen aus einer neueren Version von Sightline, daher wurde jede Einstellung auf ihren Standardwert zurückgesetzt.",
    ),
    m(
        "storeReset",
        "Every setting was reset to its default, and the calibration was removed.",
        "Jede Einstellung wurde auf ihren Standardwert zurückgesetzt, und die Kalibrierung wurde entfernt.",
    ),
    m(
        "storeResetVisit",
        "Every setting was reset to its default for this visit (this browser keeps no settings).",
        "Jede Einstellung wurde für diesen Besuch auf ihren Standardwert zurückgesetzt (dieser Browser speichert keine Einstellungen).",
    ),
    m(
        "distancesAtStart",
        " Distances change when you next tap Start.",
        " Entfernungen ändern sich, wenn Sie das nächste Mal auf Start tippen.",
    ),
    m("notSaved", "Not saved: {problems}.", "Nicht gespeichert: {problems}."),
    m("savedSetting", "Saved{later}{problems}.", "Gespeichert{later}{problems}."),
    m(
        "visitOnlySetting",
        "Applied to this visit only (this browser keeps no settings){later}{problems}.",
        "Nur für diesen Besuch übernommen (dieser Browser speichert keine Einstellungen){later}{problems}.",
    ),
    m(
        "appliesAtStart",
        ": applies when you next tap Start",
        ": gilt, wenn Sie das nächste Mal auf Start tippen",
    ),
    m(
        "linkVisitOnly",
        "This link's settings apply to this visit only: {changes}.",
        "Die Einstellungen dieses Links gelten nur für diesen Besuch: {changes}.",
    ),
    m("linkKept", "Kept on this phone: {changes}.", "Auf diesem Telefon behalten: {changes}."),
    m(
        "linkNotKept",
        "Not kept: this browser keeps no settings. They apply to this visit only.",
        "Nicht behalten: Dieser Browser speichert keine Einstellungen. Sie gelten nur für diesen Besuch.",
    ),
    // What went wrong, by the `name` of the error the engine, the tools or the browser threw
    // (`error.<name>`; `error.other` for a name without its words). The core's own English
    // sentence for it goes to the console only.
    m(
        "error.FrameSizeMismatch",
        "the camera's picture did not have the size the engine expected",
        "das Kamerabild hatte nicht die Größe, die die Engine erwartet",
    ),
    m(
        "error.InvalidConfig",
        "a setting the engine cannot use",
        "eine Einstellung, die die Engine nicht verwenden kann",
    ),
    m(
        "error.InvalidTime",
        "a frame without a valid time",
        "ein Bild ohne gültige Zeit",
    ),
    m(
        "error.InvalidRecording",
        "a recording that cannot be read",
        "eine Aufnahme, die sich nicht lesen lässt",
    ),
    m(
        "error.InvalidInput",
        "a value the engine cannot use",
        "ein Wert, den die Engine nicht verwenden kann",
    ),
    m(
        "error.SerializeError",
        "an answer the engine could not pass on",
        "eine Antwort, die die Engine nicht weitergeben konnte",
    ),
    m(
        "error.CalibrationInvalidInput",
        "a distance or size it cannot use",
        "eine Entfernung oder Größe, die sie nicht verwenden kann",
    ),
    m(
        "error.CalibrationTooFewMeasurements",
        "too few usable shots",
        "zu wenige brauchbare Aufnahmen",
    ),
    m(
        "error.CalibrationDegenerate",
        "the shots do not fit together",
        "die Aufnahmen passen nicht zusammen",
    ),
    m(
        "error.CalibrationNoObject",
        "the object was not found",
        "das Objekt wurde nicht gefunden",
    ),
    m("error.other", "an unexpected error", "ein unerwarteter Fehler"),
    m(
        "restartingAfterError",
        "Restarting after an engine error ({error}).",
        "Neustart nach einem Fehler der Engine ({error}).",
    ),
    m(
        "xrStatus",
        "Anchor: {distance} ({horizontal} along the floor, {bearing}).",
        "Anker: {distance} ({horizontal} am Boden entlang, {bearing}).",
    ),
    m(
        "xrNoDistance",
        "No distance now ({error}).",
        "Gerade keine Entfernung ({error}).",
    ),
    m("bearingAhead", "straight ahead", "geradeaus"),
    m("bearingLeft", "{n}° left", "{n}° links"),
    m("bearingRight", "{n}° right", "{n}° rechts"),
];

/// Every message and every label of the page.
pub fn all() -> impl Iterator<Item = &'static Message> {
    MESSAGES.iter().chain(LABELS)
}

/// The text of `key` (a message or a label) in the locale tagged `tag`, if both exist.
#[must_use]
pub fn text(key: &str, tag: &str) -> Option<&'static str> {
    let message = all().find(|m| m.key == key)?;
    match tag {
        "en" => Some(message.en),
        "de" => Some(message.de),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::phrase::LOCALES;

    /// The `{name}` placeholders of a text, sorted.
    fn placeholders(text: &str) -> Vec<&str> {
        let mut names: Vec<&str> = text
            .split('{')
            .skip(1)
            .filter_map(|rest| rest.split_once('}').map(|(name, _)| name))
            .collect();
        names.sort_unstable();
        names
    }

    #[test]
    fn every_key_once_and_every_locale_has_every_text() {
        let every: Vec<&Message> = all().collect();
        for (i, m) in every.iter().enumerate() {
            assert!(
                every[i + 1..].iter().all(|o| o.key != m.key),
                "{} twice",
                m.key
            );
            for locale in LOCALES {
                let text = text(m.key, locale.tag).unwrap_or_default();
                assert!(!text.trim().is_empty(), "{} in {}", m.key, locale.tag);
                assert_eq!(
                    placeholders(text),
                    placeholders(m.en),
                    "{} in {}: the same placeholders",
                    m.key,
                    locale.tag
                );
            }
            let same = SAME_IN_EVERY_LOCALE.contains(&m.key);
            assert_eq!(m.en == m.de, same, "{}: translated unless listed", m.key);
        }
        assert_eq!(text("starting", "fr"), None);
        assert_eq!(text("nothing", "en"), None);
    }

    #[test]
    fn every_setting_and_record_of_the_schema_has_its_name() {
        let schema = crate::settings::schema();
        let keys = schema.settings.iter().map(|s| s.key);
        for key in keys.chain(schema.records.iter().map(|r| r.key)) {
            for locale in LOCALES {
                let name = text(&format!("setting.{key}"), locale.tag);
                assert!(
                    name.is_some_and(|n| !n.is_empty()),
                    "{key} in {}",
                    locale.tag
                );
            }
        }
    }

    #[test]
    fn the_cores_own_message_keys_have_their_texts() {
        use crate::methods::stereo::two_shot::TwoShotOutcome;
        for outcome in [
            TwoShotOutcome::Steady { rotation_deg: 0.0 },
            TwoShotOutcome::RotatedTooMuch { rotation_deg: 9.0 },
            TwoShotOutcome::NoOrientation,
        ] {
            for locale in LOCALES {
                assert!(
                    text(outcome.message_key(), locale.tag).is_some(),
                    "{outcome:?}"
                );
            }
        }
    }
}
