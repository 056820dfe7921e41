"""Where skin is a little redder: cheeks, nose, ears and chin (the face's blood-flush zones).

A face of one flat albedo reads as plastic; real skin is redder where vessels lie close under it.
The weights are soft blobs placed from the mesh's landmarks and computed once from the rest
vertices (they move with the skin, as the blood under it does). A mesh without the landmarks
simply gets no flush.
"""

from __future__ import annotations

import numpy as np

# (landmark, offset from it in cm, radius in cm, strength)
BLOBS = (
    ("cheek_right", (1.1, -0.6, 1.0), 2.2, 0.55),
    ("cheek_left", (-1.1, -0.6, 1.0), 2.2, 0.55),
    ("nose_tip", (0.0, 0.2, -0.3), 1.3, 0.5),
    ("chin", (0.0, 0.6, 0.0), 1.6, 0.3),
    ("jaw_pivot_right", (-1.6, 0.7, 0.4), 2.0, 0.6),   # the ears sit just outside the jaw pivots
    ("jaw_pivot_left", (1.6, 0.7, 0.4), 2.0, 0.6),
)


def flush_weights(vertices: np.ndarray, landmarks: dict) -> np.ndarray:
    """(N,) float32 weights in 0..1 of the redder skin tone at each rest vertex."""
    v = np.asarray(vertices, dtype=np.float64)
    w = np.zeros(len(v))
    for name, offset, radius, strength in BLOBS:
        if name in landmarks:
            d2 = ((v - (np.asarray(landmarks[name], float) + offset)) ** 2).sum(axis=1)
            w = np.maximum(w, strength * np.exp(-d2 / (radius * radius)))
    return np.clip(w, 0.0, 1.0).astype(np.float32)
