//! The page's own messages, by key, in every locale of [`crate::phrase::LOCALES`]: starting and
//! stopping, every failure and recovery of a walk, the channel, "Path clear.", "what's ahead?"
//! and its answers. The warnings themselves are worded by [`crate::phrase`]. The page reads
//! these as `web/js/messages.js`, which `tests/page_tables.rs` generates (`REGENERATE=1`) and
//! fails on when stale, and looks each text up by its key in the user's language.
//!
//! A text may hold `{n}`, a number the page puts in.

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
];

/// The text of `key` in the locale tagged `tag`, if both exist.
#[must_use]
pub fn text(key: &str, tag: &str) -> Option<&'static str> {
    let message = MESSAGES.iter().find(|m| m.key == key)?;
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

    #[test]
    fn every_key_once_and_every_locale_has_every_text() {
        for (i, m) in MESSAGES.iter().enumerate() {
            assert!(
                MESSAGES[i + 1..].iter().all(|o| o.key != m.key),
                "{} twice",
                m.key
            );
            for locale in LOCALES {
                let text = text(m.key, locale.tag).unwrap_or_default();
                assert!(!text.trim().is_empty(), "{} in {}", m.key, locale.tag);
                assert_eq!(
                    text.contains("{n}"),
                    m.en.contains("{n}"),
                    "{} in {}: the same placeholders",
                    m.key,
                    locale.tag
                );
            }
            assert_ne!(m.en, m.de, "{}: not translated", m.key);
        }
        assert_eq!(text("starting", "fr"), None);
        assert_eq!(text("nothing", "en"), None);
    }
}
