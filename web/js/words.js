/**
 * Everything the page itself says (the feedback's own words are in `feedback.js`, the
 * calibration's in `calibrate.js`): plain words, what happened, and what still works.
 */
export const SAY = Object.freeze({
  starting: 'Starting Sightline.',
  running: 'Running. Hold the phone upright, camera facing ahead.',
  noCamera: 'No camera found. Playing the sample recording: its warnings are not about your surroundings.',
  sampleAsked: 'Playing the sample recording, as the link asks: its warnings are not about your surroundings.',
  denied: 'Camera permission refused. Sightline cannot warn of obstacles without the camera. Allow the camera for this page, then tap Start.',
  cameraFailed: 'The camera could not start, so Sightline cannot warn of obstacles. Close other apps that use the camera, then tap Start.',
  cameraStopped: 'The camera stopped: there are no warnings now. Sightline will say when it works again.',
  cameraBlack: 'The camera sees only black: there are no warnings now. Check that nothing covers it.',
  cameraBack: 'Camera working again: warnings are back.',
  motionDenied: 'Motion permission refused, so Sightline cannot measure distances and will not warn. Allow motion access for this site, then tap Start again.',
  noPose: "No orientation from the phone's motion sensors, so Sightline cannot measure distances and will not warn. It will say when they work again.",
  poseBack: 'Motion sensors working again: distances are back.',
  uncalibrated: 'Distances use a default camera setting; calibrate for accuracy.',
  stalled: 'Obstacle detection stopped. Restarting.',
  crashed: 'Obstacle detection stopped after an error. Restarting.',
  gaveUp: 'Obstacle detection failed and has stopped: there are no warnings now. Tap Start to try again.',
  slow: 'Obstacle detection is slow on this phone: warnings may come late.',
  tonesPaused: 'The phone paused the sound, so there are no tones now. Tap the screen to bring them back.',
  tonesBack: 'Tones working again.',
  stopped: 'Sightline stopped.',
  hidden: 'Sightline paused: no warnings while the screen is off or another app is in front.',
  visible: 'Sightline running again.',
  noWakeLock: 'This phone may turn the screen off, and that pauses Sightline: set a longer screen timeout.',
  sampleFailed: 'The sample recording could not be loaded, so there is nothing to play.',
  unclean: 'Sightline stopped unexpectedly during the last walk, and gave no warnings after that. Tap Start to begin again.',
  offlineReady: 'Ready to work offline.',
  updated: 'Sightline was updated to a new version.',
  detectorOut: 'The object detector could not run on this phone: warnings still come, but will not name objects or find far ones.',
  detectorSlow: 'The object detector is too slow on this phone to keep up: warnings still come, but seldom name objects.',
  noRoomForDetector: 'There is not enough storage on this phone to keep the object detector for offline use: without a network, warnings will not name objects.',
});

/** What is said when the channel is chosen. */
export const CHANNEL_SAY = Object.freeze({
  voice: "Warnings will be spoken in the app's voice.",
  reader: 'Warnings will go to your screen reader.',
  tones: 'Warnings will come as tones and vibration.',
});
