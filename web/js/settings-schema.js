// Generated from the core's settings schema (src/settings.rs) by
// `REGENERATE=1 cargo test --test page_tables`: edit the core, not this file.
export const SCHEMA = Object.freeze({
  "inputs": [
    [
      "object_distance_m",
      [
        0.05,
        50.0
      ]
    ],
    [
      "body_height_m",
      [
        0.5,
        2.6
      ]
    ],
    [
      "floor_mark_m",
      [
        0.3,
        10.0
      ]
    ]
  ],
  "records": [
    {
      "key": "calibration",
      "name": "camera calibration",
      "ranges": [
        [
          "focal_per_long_side",
          [
            0.2,
            5.0
          ]
        ],
        [
          "focal_rel_sigma",
          [
            0.0,
            0.5
          ]
        ],
        [
          "distance_m",
          [
            0.05,
            50.0
          ]
        ],
        [
          "shots",
          [
            1.0,
            100.0
          ]
        ]
      ]
    },
    {
      "key": "camera_height",
      "name": "camera height record",
      "ranges": [
        [
          "height_m",
          [
            0.2,
            2.5
          ]
        ],
        [
          "sigma_m",
          [
            0.0,
            1.0
          ]
        ]
      ]
    }
  ],
  "settings": [
    {
      "default": 1.4,
      "key": "height",
      "name": "camera height",
      "range": [
        0.2,
        2.5
      ],
      "type": "number",
      "unit": "m",
      "what": "camera height in metres"
    },
    {
      "default": null,
      "key": "hfov",
      "name": "field of view",
      "range": [
        20.0,
        150.0
      ],
      "type": "number",
      "unit": "deg",
      "what": "field of view in degrees"
    },
    {
      "default": null,
      "key": "focal",
      "name": "focal length",
      "range": [
        0.2,
        5.0
      ],
      "type": "number",
      "unit": "",
      "what": "focal length over the long side"
    },
    {
      "default": 2.5,
      "key": "warn",
      "name": "warning distance",
      "range": [
        0.5,
        8.0
      ],
      "type": "number",
      "unit": "m",
      "what": "warning distance in metres"
    },
    {
      "default": 1.0,
      "key": "close",
      "name": "close-warning distance",
      "range": [
        0.5,
        8.0
      ],
      "type": "number",
      "unit": "m",
      "what": "close distance in metres"
    },
    {
      "default": 4.0,
      "key": "repeat",
      "name": "repeat interval",
      "range": [
        2.0,
        30.0
      ],
      "type": "number",
      "unit": "s",
      "what": "repeat interval in seconds"
    },
    {
      "choices": [
        "voice",
        "reader",
        "tones"
      ],
      "default": "voice",
      "key": "output",
      "name": "way warnings reach you",
      "type": "choice"
    },
    {
      "choices": [
        "on",
        "off"
      ],
      "default": "on",
      "key": "tones",
      "name": "tones with speech",
      "type": "choice"
    },
    {
      "choices": [
        "numbers",
        "bands",
        "tones"
      ],
      "default": "numbers",
      "key": "verbosity",
      "name": "verbosity",
      "type": "choice"
    },
    {
      "default": 1.1,
      "key": "rate",
      "name": "speech rate",
      "range": [
        0.5,
        2.0
      ],
      "type": "number",
      "unit": "",
      "what": "speech rate"
    },
    {
      "default": "",
      "key": "voice",
      "max_chars": 200,
      "name": "voice",
      "type": "text"
    },
    {
      "choices": [
        "on",
        "off"
      ],
      "default": "on",
      "key": "haptics",
      "name": "vibration",
      "type": "choice"
    },
    {
      "choices": [
        "en",
        "de"
      ],
      "default": "en",
      "key": "language",
      "name": "language",
      "type": "choice"
    },
    {
      "choices": [
        "sides",
        "clock"
      ],
      "default": "sides",
      "key": "directions",
      "name": "direction style",
      "type": "choice"
    },
    {
      "choices": [
        "metres",
        "feet",
        "steps"
      ],
      "default": "metres",
      "key": "units",
      "name": "units",
      "type": "choice"
    },
    {
      "default": 0.7,
      "key": "step",
      "name": "step length",
      "range": [
        0.3,
        1.5
      ],
      "type": "number",
      "unit": "m",
      "what": "step length in metres"
    },
    {
      "choices": [
        "camera",
        "sample"
      ],
      "default": "camera",
      "key": "source",
      "name": "source",
      "type": "choice"
    }
  ],
  "working_long_side_px": 320
});
