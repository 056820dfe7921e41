"""docs/takes.md documents every record type, header key and command option of takes."""

from pathlib import Path

import pytest

from puppeteer.mapping.space import mapping_space
from puppeteer.takes import format as fmt
from puppeteer.takes.player import INTERPOLATIONS, MODES
from puppeteer.app.playback import TRANSPORT_KEYS

DOC = (Path(__file__).resolve().parent.parent / "docs" / "takes.md").read_text()


@pytest.mark.parametrize("kind", ["header", "event", "frame", "mark", "gap", "end"])
def test_every_record_type_is_documented(kind):
    assert f"`{kind}`" in DOC


@pytest.mark.parametrize("key", sorted(k for k in fmt.header(mapping_space(), 60) if k != "type"))
def test_every_header_key_is_documented(key):
    assert f"| `{key}` |" in DOC


@pytest.mark.parametrize("word", sorted(set(MODES) | set(INTERPOLATIONS)))
def test_playback_modes_are_documented(word):
    assert f"`{word}`" in DOC or f'"{word}"' in DOC


@pytest.mark.parametrize("option", ["--video", "--frames", "--csv", "--midi", "--fps", "--size", "--au-scale",
                                    "--head", "--mapping", "--offscreen", "midifile:"])
def test_options_are_documented(option):
    assert option in DOC


@pytest.mark.parametrize("key", sorted(TRANSPORT_KEYS))
def test_every_transport_key_is_documented(key):
    assert f"`{key}`" in DOC


def test_docs_hold_a_contact_sheet_and_a_clip_of_the_shared_openface_file():
    import imageio_ffmpeg
    import numpy as np
    from PIL import Image
    docs = Path(__file__).resolve().parent.parent / "docs"
    sheet = np.asarray(Image.open(docs / "openface-sheet.png").convert("RGB"), dtype=np.int16)
    assert sheet.shape[0] >= 360 and sheet.std() > 20            # frames of a face, not a blank image
    frames, seconds = imageio_ffmpeg.count_frames_and_secs(str(docs / "openface-clip.mp4"))
    assert frames >= 60 and seconds >= 2.0
    for name in ("openface-sheet.png", "openface-clip.mp4", "render_takes_docs.py"):
        assert name in DOC
