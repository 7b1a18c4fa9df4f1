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
      "range": [
        0.2,
        2.5
      ],
      "type": "number",
      "unit": "m"
    },
    {
      "default": null,
      "key": "hfov",
      "range": [
        20.0,
        150.0
      ],
      "type": "number",
      "unit": "deg"
    },
    {
      "default": null,
      "key": "focal",
      "range": [
        0.2,
        5.0
      ],
      "type": "number",
      "unit": ""
    },
    {
      "default": 2.5,
      "key": "warn",
      "range": [
        0.5,
        8.0
      ],
      "type": "number",
      "unit": "m"
    },
    {
      "default": 1.0,
      "key": "close",
      "range": [
        0.5,
        8.0
      ],
      "type": "number",
      "unit": "m"
    },
    {
      "default": 4.0,
      "key": "repeat",
      "range": [
        2.0,
        30.0
      ],
      "type": "number",
      "unit": "s"
    },
    {
      "choices": [
        "voice",
        "reader",
        "tones"
      ],
      "default": "voice",
      "key": "output",
      "type": "choice"
    },
    {
      "choices": [
        "on",
        "off"
      ],
      "default": "on",
      "key": "tones",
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
      "type": "choice"
    },
    {
      "default": 1.1,
      "key": "rate",
      "range": [
        0.5,
        2.0
      ],
      "type": "number",
      "unit": ""
    },
    {
      "default": "",
      "key": "voice",
      "max_chars": 200,
      "type": "text"
    },
    {
      "choices": [
        "on",
        "off"
      ],
      "default": "on",
      "key": "haptics",
      "type": "choice"
    },
    {
      "choices": [
        "en",
        "de"
      ],
      "default": "en",
      "key": "language",
      "type": "choice"
    },
    {
      "choices": [
        "sides",
        "clock"
      ],
      "default": "sides",
      "key": "directions",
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
      "type": "choice"
    },
    {
      "default": 0.7,
      "key": "step",
      "range": [
        0.3,
        1.5
      ],
      "type": "number",
      "unit": "m"
    },
    {
      "choices": [
        "camera",
        "sample"
      ],
      "default": "camera",
      "key": "source",
      "type": "choice"
    }
  ],
  "working_long_side_px": 320
});
